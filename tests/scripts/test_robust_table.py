"""scripts/robust-table end to end on shortened runs: one row per rate and adaptation, and each
row's figures equal those recomputed here from its trace."""

import os
import unittest

import common

ROBUST_TABLE = os.path.join(common.SCRIPTS_DIR, "robust-table")


def cells(line):
    return [c.strip() for c in line.strip().strip("|").split(" | ")]


class RobustTable(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.folder = common.scratch("robust-table")
        cls.done = common.run([ROBUST_TABLE, common.aic_sim(), cls.folder, "--duration", "0.4"],
                              env={"PATH": common.decoy_python_path(cls.folder)}, timeout=600)

    def test_rows_and_figures_match_the_traces(self):
        import h5py
        import numpy
        self.assertEqual(self.done.returncode, 0, self.done.stderr)
        lines = [l for l in self.done.stdout.splitlines() if l.startswith("|")]
        self.assertEqual(len(lines), 2 + 2 * 5, self.done.stdout)
        rows = [cells(l) for l in lines[2:]]
        self.assertEqual([r[0] for r in rows], ["1 kHz"] * 5 + ["4 kHz"] * 5)
        for n, row in enumerate(rows):
            rate = row[0].replace(" ", "")
            trace = os.path.join(self.folder, f"{rate}_{n % 5}.h5")
            with h5py.File(trace, "r") as f:
                self.assertEqual(row[2], "completed", row)
                rms = float(numpy.asarray(f["/summary/rms_impedance_error_last_quarter"]))
                self.assertEqual(row[4], format(1e3 * rms, ".3g"))
                x = float(numpy.asarray(f["/summary/rms_tracking_error_last_quarter"]))
                self.assertEqual(row[5], format(1e3 * x, ".3g"))
                saturation = float(numpy.asarray(f["/summary/saturation_fraction"]))
                self.assertEqual(row[6], format(100 * saturation, ".3g"))
                contact = float(numpy.asarray(f["/summary/contact_fraction"]))
                self.assertEqual(row[7], format(100 * contact, ".3g"))
                verdict = f.attrs["verdict"]
                verdict = verdict.decode() if isinstance(verdict, bytes) else str(verdict)
                self.assertIn(verdict, ("pass", "fail"))
                self.assertEqual(row[3], verdict)
                # Judged by Test 2's criteria.
                self.assertIn("min_contact_fraction: 0.9", str(f.attrs["scenario"]))
                t = numpy.asarray(f["/estimate/time"])
                theta = numpy.asarray(f["/estimate/dynamic"])
                q2 = numpy.asarray(f["/joint/position"])[:, 1]
                self.assertAlmostEqual(t[-1], 0.4, places=9)
            self.assertEqual(row[9], format(numpy.abs(theta).max(), ".4g"))
            second = t >= 0.2
            first_of_half = numpy.nonzero(second)[0][0]
            drift = numpy.abs(theta[-1] - theta[first_of_half]).max()
            self.assertEqual(row[10], format(drift, ".3g"))
            # M(q; θ̂d) of Section 5, positive definite by its eigenvalues.
            definite = []
            for th, angle in zip(theta[second], q2[second]):
                c = numpy.cos(angle)
                m = numpy.array([[th[0] + 2 * th[1] * c, th[2] + th[1] * c],
                                 [th[2] + th[1] * c, th[2]]])
                definite.append(numpy.linalg.eigvalsh(m).min() > 0)
            self.assertEqual(row[11], format(numpy.mean(definite), ".3f"))
            self.assertEqual(row[12], "[" + ", ".join(format(v, ".3g") for v in theta[-1]) + "]")
        # Progress on stderr: the runs done before each run, and all of them at the end.
        labels = [f"{rate}, {label}" for rate in ("1 kHz", "4 kHz") for label in (
            "paper's laws (17), (18)", "projection", "σ-modification, σ_d = 0.05",
            "dead zone, d_0 = 0.03", "no adaptation (Γ = 0)")]
        self.assertEqual(self.done.stderr.splitlines(),
                         [f"robust-table: {i}/10 runs done; running {label}"
                          for i, label in enumerate(labels)] + ["robust-table: 10/10 runs done"])
        # The options act: the projection row keeps θ̂d in its box, no adaptation holds θ̂d(0).
        self.assertLessEqual(float(rows[1][9]), 60.0)
        self.assertEqual(rows[4][10], "0")
        self.assertEqual(rows[4][12], "[2, 0.15, 0.15, 30, 1]")


if __name__ == "__main__":
    unittest.main()
