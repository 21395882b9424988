"""scripts/boundaries-table on shortened runs: every row is its search's boundary.json (the
bracket) and the statistics of the runs at both ends of it; bad options are refused."""

import csv
import json
import os
import statistics
import unittest

import common

TABLE = os.path.join(common.SCRIPTS_DIR, "boundaries-table")


def cells(line):
    return [c.strip() for c in line.strip().strip("|").split(" | ")]


def shown(key, value):
    if key == "controller.sample_period":
        return f"{1e3 * value:g} ms"
    if key == "controller.sample_delay":
        return f"{value} sample" + ("" if value == 1 else "s")
    return f"{value:g} kg"


class BoundariesTable(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.folder = common.scratch("boundaries-table")
        cls.done = common.run([TABLE, common.aic_sim(), cls.folder, "--duration", "1",
                               "--replicates", "2"],
                              env={"PATH": common.decoy_python_path(cls.folder)}, timeout=600)

    def check_end(self, cell, folder, result, value, surface):
        if value is None:
            self.assertEqual(cell, "—")
            return
        step = [s for s in result["steps"] if s["value"] == value]
        self.assertEqual(len(step), 1)
        with open(os.path.join(folder, step[0]["folder"], "results.csv"), newline="") as stream:
            rows = list(csv.DictReader(stream))
        self.assertEqual(len(rows), step[0]["runs"])
        passed = sum(r["verdict"] == "pass" for r in rows)
        self.assertEqual(passed, step[0]["passed"])

        def med(name, scale):
            done = [float(r[name]) for r in rows if r["status"] == "completed"]
            return format(scale * statistics.median(done), ".3g")
        expected = (f"{passed} of {len(rows)} pass; "
                    f"x̃ {med('rms_tracking_error_last_quarter', 1e3)} mm, "
                    f"ξ̃ {med('rms_impedance_error_last_quarter', 1e3)} mm, "
                    f"saturated {med('saturation_fraction', 100)} %")
        if surface:
            expected += f", in contact {med('contact_fraction', 100)} %"
        self.assertTrue(cell.startswith(expected), (cell, expected))

    def test_rows_are_the_brackets_of_their_searches(self):
        self.assertEqual(self.done.returncode, 0, self.done.stderr)
        lines = [l for l in self.done.stdout.splitlines() if l.startswith("| ") and
                 not l.startswith("| scenario")]
        names = ["t1-ideal-period", "t1-ideal-delay", "t1-realistic-period",
                 "t1-realistic-xi-period", "t1-stiffness-period", "t2-ideal-period",
                 "t2-realistic-period", "t1-payload", "t2-payload"]
        self.assertEqual(len(lines), len(names), self.done.stdout)
        for line, name in zip(lines, names):
            row = cells(line)
            folder = os.path.join(self.folder, name)
            with open(os.path.join(folder, "boundary.json")) as stream:
                result = json.load(stream)
            key = row[2].strip("`")
            self.assertEqual(key, result["key"])
            noisy = name.startswith(("t1-realistic", "t1-stiffness", "t2-realistic"))
            self.assertEqual(row[3], "2" if noisy else "1")
            last, first = result["last_passing"], result["first_failing"]
            self.assertEqual(row[4], shown(key, last) if last is not None
                             else f"none: fails at {shown(key, first)}")
            self.assertEqual(row[5], shown(key, first) if first is not None
                             else f"none up to {shown(key, last)}")
            surface = "in contact ≥ 90 %" in row[1]
            self.assertEqual(surface, name.startswith("t2"))
            self.check_end(row[6], folder, result, last, surface)
            self.check_end(row[7], folder, result, first, surface)
            self.assertEqual(row[8], str(len(result["steps"])))
            # Every run of every value tried lasted the shortened duration.
            for step in result["steps"]:
                with open(os.path.join(folder, step["folder"], "results.csv"), newline="") as s:
                    for r in csv.DictReader(s):
                        if r["status"] == "completed":
                            self.assertAlmostEqual(float(r["final_time"]), 1.0, places=9)
        self.assertEqual(self.done.stderr.splitlines()[-1], "boundaries-table: 9/9 searches done")

    def test_bad_options_are_refused(self):
        for option, value in (("--replicates", "0"), ("--duration", "0"), ("--only", "robust")):
            done = common.run([TABLE, common.aic_sim(), self.folder, option, value])
            self.assertEqual(done.returncode, 2, done.stderr)
            self.assertIn(option, done.stderr)


if __name__ == "__main__":
    unittest.main()
