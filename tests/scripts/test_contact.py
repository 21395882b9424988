"""Contact in the Python tables is the C++ summary's: penetration δ > 0 (aic_tools/contact.py),
checked at the edges of the ring and the wall, and against the summary's contact_fraction of
real runs (the bilateral ring, whose force is non-zero off the surface too, and the wall)."""

import os
import unittest

import numpy

import common
from aic_tools import contact


class Edges(unittest.TestCase):
    def test_ring_just_short_of_on_and_into_the_surface(self):
        ring = {"type": "ring", "center": [0.5, -0.4], "radius": 0.25}
        e = 1e-9
        x = numpy.array([[0.75 - e, -0.4], [0.75, -0.4], [0.75 + e, -0.4], [0.5, -0.4 - 0.3],
                         [0.5, -0.4], [0.5, -0.4 + 1e-13]])
        self.assertEqual(contact.inside(ring, x).tolist(),
                         [False, False, True, True, False, False])
        numpy.testing.assert_allclose(contact.penetration(ring, x[:4]), [-e, 0.0, e, 0.05],
                                      atol=1e-15)
        self.assertTrue(numpy.isnan(contact.penetration(ring, x[4:])).all())  # the centre

    def test_wall_normal_is_normalised_and_the_sign_is_into_the_wall(self):
        wall = {"type": "wall", "point": [0.6, 0.0], "normal": [2.0, 0.0]}
        e = 1e-9
        x = numpy.array([[0.6 - e, 1.0], [0.6, -1.0], [0.6 + e, 0.0], [0.7, 0.3]])
        self.assertEqual(contact.inside(wall, x).tolist(), [False, False, True, True])
        numpy.testing.assert_allclose(contact.penetration(wall, x), [-e, 0.0, e, 0.1],
                                      atol=1e-15)

    def test_free_space_is_never_in_contact_and_an_unknown_type_is_an_error(self):
        self.assertFalse(contact.inside({"type": "free"}, numpy.ones((3, 2))).any())
        with self.assertRaisesRegex(ValueError, "environment.type 'box'"):
            contact.inside({"type": "box"}, numpy.ones((1, 2)))


class SameAsTheSummary(unittest.TestCase):
    """With every step logged (decimation 1), the fraction of logged samples in contact, the
    final state left out, is the summary's contact_fraction (a sum of h over the steps whose
    start is in contact, over the steps)."""

    def fraction(self, scenario, *settings):
        import h5py
        folder = common.scratch("contact-summary")
        out = os.path.join(folder, "trace.h5")
        command = [common.aic_sim(), scenario, "-o", out, "-q", "--set", "output.decimation=1"]
        for setting in settings:
            command += ["--set", setting]
        done = common.run(command)
        self.assertEqual(done.returncode, 0, done.stderr)
        with h5py.File(out, "r") as trace:
            touching = contact.trace_inside(trace, out)
            force = numpy.linalg.norm(trace["/contact/force"][()], axis=1)
            summary = float(trace["/summary/contact_fraction"][()])
        return float(numpy.mean(touching[:-1])), summary, float(numpy.mean(force[:-1] > 0.0))

    def test_bilateral_ring(self):
        mine, summary, by_force = self.fraction(
            common.TEST2, "simulation.duration=3.0", "environment.law=bilateral",
            "environment.stiffness=200.0")  # the paper's 5000 N/m diverges with this law
        self.assertGreater(summary, 0.1)
        self.assertLess(summary, 0.9)
        self.assertAlmostEqual(mine, summary, places=12)
        self.assertGreater(by_force - summary, 0.1)  # a non-zero force says nothing here

    def test_wall(self):
        wall = os.path.join(common.SOURCE_DIR, "configs", "examples", "wall_setpoint.yaml")
        mine, summary, _ = self.fraction(wall)
        self.assertGreater(summary, 0.1)
        self.assertAlmostEqual(mine, summary, places=12)


if __name__ == "__main__":
    unittest.main()
