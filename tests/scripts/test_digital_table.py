"""scripts/digital-table end to end on shortened runs: one row per test, controller and sensor
set, each row's status, verdict, RMS x̃ and ξ̃, saturation and ‖θ̂k − θk‖ equal to those read here
from its trace, every run judged by its test's criteria."""

import os
import unittest

import common

DIGITAL_TABLE = os.path.join(common.SCRIPTS_DIR, "digital-table")


def cells(line):
    return [c.strip() for c in line.strip().strip("|").split(" | ")]


class DigitalTable(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.folder = common.scratch("digital-table")
        cls.done = common.run([DIGITAL_TABLE, common.aic_sim(), cls.folder, "--duration", "0.3"],
                              env={"PATH": common.decoy_python_path(cls.folder)}, timeout=600,
                              cwd="/")

    def test_rows_match_their_traces(self):
        import h5py
        self.assertEqual(self.done.returncode, 0, self.done.stderr)
        lines = [l for l in self.done.stdout.splitlines() if l.startswith("|")]
        self.assertEqual(cells(lines[0])[4:9], [
            "verdict", "RMS x̃ last quarter (mm)", "RMS ξ̃ last quarter (mm)", "saturated (%)",
            "in contact after 2 s (%)"])
        rows = [cells(l) for l in lines[2:]]
        # Test 1: continuous + 5 periods × 4 sensor sets; Test 2: continuous + 5 × 3.
        self.assertEqual(len(rows), 21 + 16, self.done.stdout)
        counters = {"Test 1": 0, "Test 2": 0}
        for row in rows:
            name = row[0]
            trace = os.path.join(self.folder, f"{name.replace(' ', '')}_{counters[name]}.h5")
            counters[name] += 1
            with h5py.File(trace, "r") as f:
                s = f["/summary"]
                status = f.attrs["status"]
                status = status.decode() if isinstance(status, bytes) else str(status)
                verdict = f.attrs["verdict"]
                verdict = verdict.decode() if isinstance(verdict, bytes) else str(verdict)
                x = float(s["rms_tracking_error_last_quarter"][()])
                xi = float(s["rms_impedance_error_last_quarter"][()])
                saturation = float(s["saturation_fraction"][()])
                kin = float(s["kinematic_estimate_error_norm"][()])
                names = sorted(k for k in s.keys() if k.startswith("verdict_"))
                scenario = str(f.attrs["scenario"])
            if status == "completed":
                self.assertEqual(row[3], "completed")
                self.assertEqual(row[5], format(1e3 * x, ".3g"))
                self.assertEqual(row[6], format(1e3 * xi, ".3g"))
            else:
                self.assertTrue(row[3].startswith(status + " at "), row)
            self.assertIn(verdict, ("pass", "fail"))
            self.assertEqual(row[4], verdict)
            self.assertEqual(row[7], format(100 * saturation, ".3g"))
            self.assertEqual(row[9], format(kin, ".3g"))
            # Judged by the test's criteria whatever the config states.
            self.assertIn("max_saturation_fraction: 0.05", scenario)
            if name == "Test 1":
                self.assertIn("max_rms_tracking_error_last_quarter: 0.005", scenario)
                self.assertEqual(row[8], "—")
            else:
                self.assertIn("max_rms_impedance_error_last_quarter: 0.005", scenario)
                self.assertIn("min_contact_fraction: 0.9", scenario)
            self.assertTrue(names, trace)
            if row[2].startswith("realistic, K_d"):
                self.assertIn("stiffness: [1000.0, 1000.0]", scenario)
        self.assertEqual([r[2] for r in rows[1:5]], [
            "ideal", "realistic", "realistic + 1 sample delay",
            "realistic, K_d = 1000 N/m, B_d = 90 N s/m"])

    def test_a_bad_duration_is_refused(self):
        done = common.run([DIGITAL_TABLE, common.aic_sim(), self.folder, "--duration", "0"])
        self.assertEqual(done.returncode, 2, done.stderr)
        self.assertIn("must be > 0, got 0", done.stderr)


if __name__ == "__main__":
    unittest.main()
