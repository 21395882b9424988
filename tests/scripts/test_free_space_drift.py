"""scripts/free-space-drift on shortened runs, and the shipped remedy
configs/digital/test1_1khz_impedance_stiffness.yaml: its rows equal the figures recomputed from
their traces, the stiffness holds x_fe where the paper's free-space impedance lets it drift, and
bad options are refused."""

import os
import unittest

import common

DRIFT = os.path.join(common.SCRIPTS_DIR, "free-space-drift")
DIGITAL = os.path.join(common.SOURCE_DIR, "configs", "digital")


def cells(line):
    return [c.strip() for c in line.strip().strip("|").split(" | ")]


class FreeSpaceDrift(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.folder = common.scratch("free-space-drift")
        cls.done = common.run([DRIFT, common.aic_sim(), cls.folder, "--seeds", "2",
                               "--sample-period", "0.001", "--duration", "2"],
                              env={"PATH": common.decoy_python_path(cls.folder)}, timeout=300)

    def test_rows_match_their_traces(self):
        import h5py
        import numpy
        self.assertEqual(self.done.returncode, 0, self.done.stderr)
        lines = [l for l in self.done.stdout.splitlines() if l.startswith("|")]
        # Per seed: a header, a rule and 2 configurations × 2 seeds; then the statistics.
        self.assertEqual(len(lines), 2 + 4 + 2 + 2, self.done.stdout)
        self.assertEqual(cells(lines[0])[3:7], ["‖x_fe‖ at 0.1 s (mm)", "‖x_fe‖ at 0.5 s (mm)",
                                                "‖x_fe‖ at 1 s (mm)", "‖x_fe‖ at 2 s (mm)"])
        rows = [cells(l) for l in lines[2:6]]
        ends = {}
        for row in rows:
            config = ("test1_1khz" if row[0].startswith("K_d = B_d = 0")
                      else "test1_1khz_impedance_stiffness")
            trace = os.path.join(self.folder, f"{config}_ts1ms_seed{row[2]}.h5")
            with h5py.File(trace, "r") as f:
                t = f["/time"][()]
                offset = numpy.linalg.norm(f["/task/impedance_offset"][()], axis=1)
                s = f["/summary"]
                x = float(s["rms_tracking_error_last_quarter"][()])
                xi = float(s["rms_impedance_error_last_quarter"][()])
                saturation = float(s["saturation_fraction"][()])
                verdict = f.attrs["verdict"]
                verdict = verdict.decode() if isinstance(verdict, bytes) else str(verdict)
                scenario = f.attrs["scenario"]
            self.assertAlmostEqual(t[-1], 2.0, places=9)
            self.assertIn("sample_period: 0.001", str(scenario))
            for column, when in zip(row[3:7], (0.1, 0.5, 1.0, 2.0)):
                i = int(numpy.argmin(numpy.abs(t - when)))
                self.assertAlmostEqual(t[i], when, places=9)
                self.assertEqual(column, format(1e3 * offset[i], ".3g"))
            self.assertEqual(row[7:12], [format(1e3 * x, ".3g"), format(1e3 * xi, ".3g"),
                                         format(100 * saturation, ".3g"), "completed", verdict])
            ends[(config, row[2])] = offset[-1]
        # The stiffness holds x_fe at micrometres; without it the noise has moved it far more.
        for seed in ("1", "2"):
            self.assertLess(ends[("test1_1khz_impedance_stiffness", seed)], 1e-4)
            self.assertGreater(ends[("test1_1khz", seed)],
                               20 * ends[("test1_1khz_impedance_stiffness", seed)])
        statistics = [cells(l) for l in lines[8:]]
        self.assertEqual([r[2] for r in statistics], ["2", "2"])
        self.assertEqual(self.done.stderr.splitlines()[-1], "free-space-drift: 4/4 runs done")

    def test_bad_options_are_refused(self):
        for option, value, message in (("--seeds", "0", "must be at least 1, got 0"),
                                       ("--sample-period", "0", "must be > 0, got 0"),
                                       ("--duration", "-1", "must be > 0, got -1")):
            done = common.run([DRIFT, common.aic_sim(), self.folder, option, value])
            self.assertEqual(done.returncode, 2, done.stderr)
            self.assertIn(message, done.stderr)
        # A period aic-sim refuses (not a whole multiple of the 0.1 ms step) stops the script
        # with aic-sim's reason.
        done = common.run([DRIFT, common.aic_sim(), self.folder, "--seeds", "1",
                           "--sample-period", "0.00015", "--duration", "0.1"])
        self.assertEqual(done.returncode, 1, done.stderr)
        self.assertIn("free-space-drift: aic-sim refused", done.stderr)
        self.assertIn("sample_period", done.stderr)


class ShippedRemedy(unittest.TestCase):
    """The remedy is test1_1khz.yaml with K_d and B_d (condition (12) met) and a verdict."""

    def resolved(self, scenario):
        from aic_tools import yamlio
        done = common.run([common.aic_sim(), scenario, "--print-config"])
        self.assertEqual(done.returncode, 0, done.stderr)
        return yamlio.loads(done.stdout, scenario)

    def test_only_the_impedance_and_the_verdict_differ(self):
        base = self.resolved(os.path.join(DIGITAL, "test1_1khz.yaml"))
        remedy = self.resolved(os.path.join(DIGITAL, "test1_1khz_impedance_stiffness.yaml"))
        impedance = remedy["controller"]["impedance"]
        self.assertEqual(impedance["stiffness"], [1000.0, 1000.0])
        self.assertEqual(impedance["damping"], [90.0, 90.0])
        for k, b, m in zip(impedance["stiffness"], impedance["damping"], impedance["inertia"]):
            self.assertGreaterEqual(b, (4 * k * m) ** 0.5)
        self.assertEqual(remedy["verdict"]["max_rms_tracking_error_last_quarter"], 0.005)
        self.assertEqual(remedy["verdict"]["max_saturation_fraction"], 0.05)
        del remedy["controller"]["impedance"]["stiffness"], remedy["controller"]["impedance"][
            "damping"]
        remedy.pop("verdict")
        base.pop("verdict", None)
        self.assertEqual(remedy, base)

    def test_a_bias_moves_x_fe_by_bias_over_stiffness(self):
        # With K_d = B_d = 0 a bias of 0.1 N makes Test 1 diverge (docs/digital-controller.md);
        # with K_d = 1000 N/m x_fe settles at b/K_d = 0.1 mm (poles at -22.5 rad/s: settled
        # to 1e-6 by 1 s).
        import h5py
        folder = common.scratch("free-space-bias")
        trace = os.path.join(folder, "bias.h5")
        done = common.run([common.aic_sim(),
                           os.path.join(DIGITAL, "test1_1khz_impedance_stiffness.yaml"), "-o",
                           trace, "--quiet", "--set", "simulation.duration=1.0",
                           "--set", "sensors.force_bias=[0.1,-0.1]"])
        self.assertEqual(done.returncode, 0, done.stderr)
        with h5py.File(trace, "r") as f:
            end = f["/task/impedance_offset"][-1]
        # The noise moves x_fe by at most 0.012 mm (ten seeds, scripts/free-space-drift).
        self.assertAlmostEqual(end[0], 1e-4, delta=2.5e-5)
        self.assertAlmostEqual(end[1], -1e-4, delta=2.5e-5)


if __name__ == "__main__":
    unittest.main()
