"""scripts/payload-monte-carlo on shortened runs: the figure goes to the output folder unless
named (never to docs/ by default), aic-sweep's progress shows on stderr, the table on stdout."""

import hashlib
import os
import unittest

import common

PAYLOAD = os.path.join(common.SCRIPTS_DIR, "payload-monte-carlo")
DOCS_FIGURE = os.path.join(common.SOURCE_DIR, "docs", "figures", "payload_monte_carlo.png")


def digest(path):
    with open(path, "rb") as stream:
        return hashlib.sha256(stream.read()).hexdigest()


class PayloadMonteCarlo(unittest.TestCase):

    @classmethod
    def setUpClass(cls):
        cls.folder = common.scratch("payload-monte-carlo")
        cls.docs_before = (digest(DOCS_FIGURE), os.stat(DOCS_FIGURE).st_mtime_ns)
        cls.done = common.run([PAYLOAD, common.aic_sim(), "out/payload", "--duration", "0.05"],
                              env={"PATH": common.decoy_python_path(cls.folder)},
                              cwd=cls.folder, timeout=600)

    def test_default_figure_is_in_the_output_folder_and_docs_are_untouched(self):
        self.assertEqual(self.done.returncode, 0, self.done.stderr)
        figure = os.path.join("out", "payload", "payload_monte_carlo.png")
        self.assertTrue(self.done.stdout.startswith(f"figure: {figure}\n"), self.done.stdout)
        self.assertGreater(os.path.getsize(os.path.join(self.folder, figure)), 10000)
        self.assertEqual((digest(DOCS_FIGURE), os.stat(DOCS_FIGURE).st_mtime_ns),
                         self.docs_before)
        self.assertEqual(self.done.stdout.count("| m_p (kg) | runs |"), 2)

    def test_progress_of_both_sweeps_is_on_stderr(self):
        lines = self.done.stderr.splitlines()
        for name in ("test1_payload_monte_carlo", "test2_payload_monte_carlo"):
            start = lines.index(f"payload-monte-carlo: aic-sweep run "
                                f"{os.path.join(common.SOURCE_DIR, 'configs', 'sweeps', name)}"
                                f".yaml -o out/payload/{name}")
            self.assertEqual(lines[start + 1],
                             "aic-sweep: 0/100 done, 0 diverged, 0 failed, 0 running, 100 left")
            self.assertIn("aic-sweep: 100/100 done, 0 diverged, 0 failed, 0 running, 0 left",
                          lines[start:])
            # The short runs of this test fail the paper tests' verdicts (x̃, ξ̃ not settled).
            self.assertIn(f"aic-sweep: out/payload/{name}/results.csv: 100 completed; "
                          f"verdict: 0 pass, 100 fail", lines[start:])

    def test_table_rows_count_verdicts_tracking_saturation_and_contact(self):
        import statistics
        self.assertEqual(self.done.returncode, 0, self.done.stderr)
        tables = self.done.stdout.split("Test 2:")
        for text, name, surface in ((tables[0], "test1_payload_monte_carlo", False),
                                    (tables[1], "test2_payload_monte_carlo", True)):
            lines = [l for l in text.splitlines() if l.startswith("|")]
            header = [c.strip() for c in lines[0].strip().strip("|").split(" | ")]
            self.assertEqual(header[5:11], [
                "pass", "median RMS ξ̃ (mm)", "max RMS ξ̃ (mm)",
                "median RMS ξ̃, last quarter (mm)", "median RMS x̃, last quarter (mm)",
                "saturated, median (max)"])
            self.assertEqual(header[11:], ["in contact, median (min)"] if surface else [])
            _, runs = common.read_table(os.path.join(self.folder, "out", "payload", name,
                                                     "results.csv"))
            rows = [[c.strip() for c in l.strip().strip("|").split(" | ")] for l in lines[2:]]
            self.assertEqual(len(rows), 10)
            self.assertEqual(sum(int(r[1]) for r in rows), 100)
            self.assertEqual(sum(int(r[5]) for r in rows),
                             sum(r["verdict"] == "pass" for r in runs))
            for row in rows:
                low, high = (float(v) for v in row[0].split("-"))
                inside = [r for r in runs if low <= float(r["arm.physical.payload.mass"]) < high
                          or (high == 5.0 and float(r["arm.physical.payload.mass"]) == high)]
                done = [r for r in inside if r["status"] == "completed"]
                self.assertEqual(int(row[1]), len(inside))
                if not done:
                    continue
                x = statistics.median(1e3 * float(r["rms_tracking_error_last_quarter"])
                                      for r in done)
                self.assertEqual(row[9], format(x, ".3g"))
                saturation = [100 * float(r["saturation_fraction"]) for r in done]
                self.assertEqual(row[10], f"{statistics.median(saturation):.3g} % "
                                          f"({max(saturation):.3g} %)")
                if surface:
                    contact = [100 * float(r["contact_fraction"]) for r in done]
                    self.assertEqual(row[11], f"{statistics.median(contact):.3g} % "
                                              f"({min(contact):.3g} %)")

    def test_a_named_figure_is_written_there_its_folder_made(self):
        named = os.path.join(self.folder, "figures", "new", "payload.png")
        again = common.run([PAYLOAD, common.aic_sim(), "out/payload", named, "--duration",
                            "0.05"], cwd=self.folder, timeout=600)
        self.assertEqual(again.returncode, 0, again.stderr)
        self.assertTrue(again.stdout.startswith(f"figure: {named}\n"), again.stdout)
        self.assertGreater(os.path.getsize(named), 10000)
        # The sweeps were done: the second command runs none of them again.
        self.assertIn("aic-sweep: 100 of 100 runs already have a result for the same scenario; "
                      "not running them again", again.stderr)


if __name__ == "__main__":
    unittest.main()
