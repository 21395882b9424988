"""scripts/mujoco-table end to end on shortened runs: a spring and a MuJoCo row for each scenario
and one row per swept value, each row's figures equal to those recomputed here from its trace."""

import os
import unittest

import common

MUJOCO_TABLE = os.path.join(common.SCRIPTS_DIR, "mujoco-table")


def cells(line):
    return [c.strip() for c in line.strip().strip("|").split(" | ")]


class MujocoTable(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.folder = common.scratch("mujoco-table")
        cls.done = common.run([MUJOCO_TABLE, common.aic_sim(), cls.folder, "--duration", "0.3"],
                              env={"PATH": common.decoy_python_path(cls.folder)}, timeout=600)

    def test_rows_and_figures_match_the_traces(self):
        import h5py
        import numpy
        self.assertEqual(self.done.returncode, 0, self.done.stderr)
        tables = self.done.stdout.split("\n\n")
        self.assertEqual(len(tables), 2, self.done.stdout)
        rows = [cells(l) for l in tables[0].splitlines()[2:]]
        self.assertEqual([r[1] for r in rows], ["spring (closed form)", "MuJoCo"] * 3)
        for n, row in enumerate(rows):
            plant = "spring" if n % 2 == 0 else "mujoco"
            with h5py.File(os.path.join(self.folder, f"{plant}_{n // 2}.h5"), "r") as f:
                self.assertEqual(row[2], "completed", row)
                t = numpy.asarray(f["/time"])
                self.assertAlmostEqual(t[-1], 0.3, places=9)
                force = numpy.linalg.norm(numpy.asarray(f["/contact/force"]), axis=1)
                quarter = t >= 0.75 * t[-1]
                self.assertEqual(row[4], format(numpy.mean(force[quarter]), ".3g"))
                xi = float(numpy.asarray(f["/summary/rms_impedance_error_last_quarter"]))
                self.assertEqual(row[6], format(1e3 * xi, ".3g"))
                # Only a MuJoCo trace logs MuJoCo's contacts.
                self.assertEqual("/contact/points" in f, plant == "mujoco")
        sweep = [cells(l) for l in tables[1].strip().splitlines()[2:]]
        self.assertEqual([r[0] for r in sweep],
                         [f"solimp d = {d}" for d in (0.01, 0.05, 0.2, 0.5, 0.9)]
                         + [f"{n} capsules" for n in (60, 180, 360)])


if __name__ == "__main__":
    unittest.main()
