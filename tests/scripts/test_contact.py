"""Contact in the Python tables is the C++ summary's: the trace's /contact/inside (penetration
δ > 0, written by aic-sim; aic_tools/contact.py reads it), checked against the summary's
contact_fraction of real runs (the bilateral ring, whose force is non-zero off the surface too,
and the wall); a trace of an older format is refused with the reason."""

import os
import unittest

import numpy

import common
from aic_tools import contact


class OlderTraces(unittest.TestCase):
    def test_a_trace_without_the_flag_is_an_error_naming_it_and_its_version(self):
        import h5py
        path = os.path.join(common.scratch("contact-v2"), "v2.h5")
        with h5py.File(path, "w") as trace:
            trace.attrs["format_version"] = 2
            trace["/time"] = numpy.zeros(3)
        with h5py.File(path, "r") as trace:
            with self.assertRaisesRegex(ValueError, r"v2\.h5: no /contact/inside dataset "
                                                    r"\(a trace of format version 2;"):
                contact.trace_inside(trace, path)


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
