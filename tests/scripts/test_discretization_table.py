"""scripts/discretization-table end to end on shortened runs: one row per test and controller,
each row's figures equal those read here from its trace, and the tracking table names a period
for every test and scheme."""

import os
import unittest

import common

TABLE = os.path.join(common.SCRIPTS_DIR, "discretization-table")


def cells(line):
    return [c.strip() for c in line.strip().strip("|").split(" | ")]


class DiscretizationTable(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.folder = common.scratch("discretization-table")
        cls.done = common.run([TABLE, common.aic_sim(), cls.folder, "--duration", "0.2"],
                              env={"PATH": common.decoy_python_path(cls.folder)}, timeout=600)

    def test_rows_and_figures_match_the_traces(self):
        import h5py
        import numpy
        self.assertEqual(self.done.returncode, 0, self.done.stderr)
        lines = [l for l in self.done.stdout.splitlines() if l.startswith("|")]
        # 3 tests × (continuous + 3 schemes × 2 periods), then 3 tests × 3 schemes.
        self.assertEqual(len(lines), 2 + 3 * 7 + 2 + 3 * 3, self.done.stdout)
        rows = [cells(l) for l in lines[2:2 + 21]]
        self.assertEqual([r[1] for r in rows[:7]],
                         ["continuous"] + [f"{s}, T_s = {t} ms" for t in ("0.1", "1")
                                           for s in ("zoh", "consistent", "euler")])
        theta_k = numpy.array([0.45, 0.45])
        for n, row in enumerate(rows):
            trace = os.path.join(self.folder, f"t{n // 7}_{n % 7}.h5")
            with h5py.File(trace, "r") as f:
                self.assertEqual(row[2], "completed", row)
                s = f["summary"]
                error = numpy.asarray(s["final_kinematic_estimate"]) - theta_k
                self.assertEqual(row[3], "[" + ", ".join(format(v, ".2g") for v in error) + "]")
                self.assertEqual(row[5], format(float(numpy.asarray(
                    s["rms_impedance_error_last_quarter"])), ".3g"))
                self.assertEqual(row[6], format(float(numpy.asarray(
                    s["rms_tracking_error_last_quarter"])), ".3g"))
                scenario = f.attrs["scenario"]
                scenario = scenario.decode() if isinstance(scenario, bytes) else str(scenario)
                if n % 7 > 0:
                    scheme = row[1].split(",")[0]
                    self.assertIn(f"kinematic_discretization: {scheme}", scenario)
        tracking = [cells(l) for l in lines[2 + 21 + 2:]]
        self.assertEqual([r[1] for r in tracking], ["zoh", "consistent", "euler"] * 3)


if __name__ == "__main__":
    unittest.main()
