"""The verdict in sweeps: replicates over seeds and their statistics (points.csv), the figure's
median and quartile band, and boundaries found by bisection (aic-sweep bisect)."""

import json
import math
import os
import unittest

import common
from aic_tools import bisect, spec, table

DIGITAL_TEST1 = os.path.join(common.SOURCE_DIR, "configs", "digital", "test1_1khz.yaml")


class ReplicateDefinition(unittest.TestCase):
    """`replicates` in a sweep file: a count or {count, key, start}, strictly checked."""

    def parse(self, text):
        path = os.path.join(common.scratch("replicates-definition"), "sweep.yaml")
        common.write(path, f"base: {common.TEST1}\n" + text)
        return spec.load(path)

    def test_a_count_gives_seeds_one_to_n_for_every_point_consecutively(self):
        sweep = self.parse("parameters:\n  simulation.duration: [1.0, 2.0]\nreplicates: 3\n")
        self.assertEqual([(p["simulation.duration"], p["sensors.seed"]) for p in sweep.points()],
                         [(1.0, 1), (1.0, 2), (1.0, 3), (2.0, 1), (2.0, 2), (2.0, 3)])

    def test_a_mapping_names_the_key_and_the_first_seed(self):
        sweep = self.parse("parameters:\n  simulation.duration: [1.0]\n"
                           "replicates: {count: 2, key: sensors.seed, start: 7}\n")
        self.assertEqual([p["sensors.seed"] for p in sweep.points()], [7, 8])

    def test_replicates_alone_are_a_sweep(self):
        self.assertEqual(len(self.parse("replicates: 4\n").points()), 4)

    def test_bad_replicates_are_errors_naming_the_key(self):
        for text, message in (
                ("replicates: 0\n", "replicates.count: must be at least 1, got 0"),
                ("replicates: {count: 2, seeds: 3}\n", "replicates: unknown key 'seeds'"),
                ("replicates: {count: 2, start: -1}\n", "replicates.start: must be >= 0"),
                ("replicates: two\n", "replicates: expected a count"),
                ("set:\n  sensors.seed: 3\nreplicates: 2\n",
                 "replicates.key 'sensors.seed' is also fixed (set)")):
            with self.assertRaises(spec.SpecError) as caught:
                self.parse(text)
            self.assertIn(message, str(caught.exception), text)

    def test_the_verdict_section_sets_every_run(self):
        sweep = self.parse("parameters:\n  simulation.duration: [1.0]\n"
                           "verdict:\n  max_saturation_fraction: 0.05\n")
        self.assertIn(("verdict.max_saturation_fraction", 0.05), sweep.fixed)
        # A mapping as a fixed value (no criteria for the base's runs) is recorded as YAML.
        import yaml
        cleared = self.parse("set:\n  verdict: {}\nreplicates: 2\n")
        self.assertEqual(yaml.safe_load(yaml.safe_dump(cleared.to_yaml_dict()))["set"],
                         {"verdict": {}})
        with self.assertRaises(spec.SpecError) as caught:
            self.parse("parameters:\n  simulation.duration: [1.0]\n"
                       "verdict:\n  controller.sample_period: 1\n")
        self.assertIn("is not a criterion", str(caught.exception))


class PointStatistics(unittest.TestCase):
    """points.csv: per point the median, quartiles, min and max of each metric over the runs that
    completed, and the fraction passing of the runs with a verdict."""

    def test_quantiles_interpolate_between_ranks(self):
        self.assertEqual(table._quantiles([3.0]), (3.0, 3.0, 3.0, 3.0, 3.0))
        self.assertEqual(table._quantiles([4.0, 1.0, 3.0, 2.0, 5.0]), (3.0, 2.0, 4.0, 1.0, 5.0))
        median, q1, q3, low, high = table._quantiles([1.0, 2.0, 3.0, 4.0])
        self.assertEqual((median, q1, q3, low, high), (2.5, 1.75, 3.25, 1.0, 4.0))

    def test_a_point_groups_its_seeds_and_counts_who_passes(self):
        plan = {"columns": ["controller.sample_period", "sensors.seed"],
                "replicate": "sensors.seed", "random": []}
        header = ["run", "run_dir", "controller.sample_period", "sensors.seed", "status",
                  "verdict", "exit_code", "status_message", "rms"]
        rows = [[0, "r0", 0.001, 1, "completed", "pass", 0, "", 1.0],
                [1, "r1", 0.001, 2, "completed", "fail", 0, "", 3.0],
                [2, "r2", 0.001, 3, "diverged", "fail", 1, "boom", 1e9],
                [3, "r3", 0.002, 1, "completed", "no criteria", 0, "", 5.0],
                [4, "r4", 0.002, 2, "completed", "no criteria", 0, "", math.nan]]
        out_header, out_rows = table.point_statistics(plan, header, rows)
        self.assertEqual(out_header[:7], ["point", "controller.sample_period", "runs",
                                          "completed", "judged", "passed", "pass_fraction"])
        first, second = (dict(zip(out_header, r)) for r in out_rows)
        self.assertEqual((first["runs"], first["completed"], first["judged"], first["passed"]),
                         (3, 2, 3, 1))
        self.assertAlmostEqual(first["pass_fraction"], 1 / 3)  # the diverged run fails
        # The diverged run's metric is left out of the statistics, never taken as a value.
        self.assertEqual((first["rms_median"], first["rms_min"], first["rms_max"]),
                         (2.0, 1.0, 3.0))
        # No criteria: no fraction passing, never a fake pass; a NaN is no value.
        self.assertIsNone(second["pass_fraction"])
        self.assertEqual((second["judged"], second["rms_median"]), (0, 5.0))


class ReplicatedHeatMap(unittest.TestCase):
    """A heat map of a sweep with replicates: each cell the median of its seeds, its fraction
    passing written in it and outlined in red when not every seed passes."""

    def test_cells_hold_the_median_and_the_fraction_passing(self):
        import csv
        folder = common.scratch("replicated-heat-map")
        with open(os.path.join(folder, "plan.json"), "w", encoding="utf-8") as stream:
            json.dump({"replicate": "sensors.seed", "random": []}, stream)
        path = os.path.join(folder, "results.csv")
        with open(path, "w", encoding="utf-8", newline="") as stream:
            writer = csv.writer(stream)
            writer.writerow(["run", "run_dir", "a", "b", "sensors.seed", "status", "verdict",
                             "exit_code", "status_message", "rms"])
            run = 0
            for a in (1, 2):
                for b in (10, 20):
                    for seed, value in ((1, 1.0), (2, 2.0), (3, 9.0)):
                        verdict = "fail" if (a, b, seed) == (2, 20, 3) else "pass"
                        writer.writerow([run, f"runs/{run}", a, b, seed, "completed", verdict, 0,
                                         "", value * a])
                        run += 1
        from aic_tools import plot_sweep
        ax = plot_sweep.make_figure(path, "rms", "a", "b").axes[0]
        texts = sorted(t.get_text() for t in ax.texts if "pass" in t.get_text())
        self.assertEqual(texts, ["2\n100 % pass", "2\n100 % pass", "4\n100 % pass",
                                 "4\n67 % pass"])
        self.assertEqual(len(ax.patches), 1)  # the one cell where a seed fails
        self.assertIn("median over sensors.seed", ax.get_title())


class ReplicatedSweep(unittest.TestCase):
    """Digital Test 1 with noisy sensors, two sample periods times four seeds: results.csv has a
    verdict per run, points.csv the statistics, and the figure a band instead of four lines."""

    @classmethod
    def setUpClass(cls):
        cls.folder = common.scratch("replicates")
        cls.out = os.path.join(cls.folder, "out")
        cls.done = common.run(
            [common.AIC_SWEEP, "run", "--base", DIGITAL_TEST1, "-o", cls.out, "-j", "2",
             "--set", "simulation.duration=0.5", "--set", "output.content=summary",
             "--param", "controller.sample_period=[0.0005, 0.001]", "--replicates", "4",
             "--verdict", "max_rms_tracking_error_last_quarter=0.005"],
            env={"AIC_SIM": common.aic_sim()})

    def test_points_hold_the_statistics_of_their_seeds(self):
        self.assertEqual(self.done.returncode, 0, self.done.stderr)
        header, rows = common.read_table(os.path.join(self.out, "results.csv"))
        self.assertEqual(header[header.index("status") + 1], "verdict")
        self.assertEqual(len(rows), 8)
        self.assertEqual([r["sensors.seed"] for r in rows], ["1", "2", "3", "4"] * 2)
        for row in rows:
            error = float(row["rms_tracking_error_last_quarter"])
            self.assertEqual(row["verdict"], "pass" if error <= 0.005 else "fail")
            self.assertEqual(row["verdict_pass"], "1.0" if error <= 0.005 else "0.0")
        passes = sum(r["verdict"] == "pass" for r in rows)
        self.assertIn(f"verdict: {passes} pass, {8 - passes} fail", self.done.stderr)
        _, points = common.read_table(os.path.join(self.out, "points.csv"))
        self.assertEqual([p["controller.sample_period"] for p in points], ["0.0005", "0.001"])
        for point in points:
            mine = [r for r in rows
                    if r["controller.sample_period"] == point["controller.sample_period"]]
            values = sorted(float(r["rms_tracking_error_last_quarter"]) for r in mine)
            self.assertEqual(point["runs"], "4")
            self.assertEqual(float(point["rms_tracking_error_last_quarter_min"]), values[0])
            self.assertEqual(float(point["rms_tracking_error_last_quarter_max"]), values[-1])
            self.assertAlmostEqual(float(point["rms_tracking_error_last_quarter_median"]),
                                   (values[1] + values[2]) / 2, delta=1e-15)
            passed = sum(r["verdict"] == "pass" for r in mine)
            self.assertEqual(float(point["pass_fraction"]), passed / 4)

    def test_the_figure_draws_a_median_line_with_a_quartile_band(self):
        from aic_tools import plot_sweep
        figure = plot_sweep.make_figure(os.path.join(self.out, "results.csv"),
                                        "rms_tracking_error_last_quarter",
                                        "controller.sample_period")
        ax = figure.axes[0]
        medians = [line for line in ax.lines if line.get_label().startswith("median of")]
        self.assertEqual(len(medians), 1)  # one line for the four seeds, not four
        self.assertEqual(len(medians[0].get_xdata()), 2)
        self.assertEqual(len(ax.collections), 1)  # the quartile band
        self.assertIn("verdict:", ax.get_title())
        # The bound every run is judged by, drawn across.
        bounds = [line for line in ax.lines if line.get_label().startswith("verdict: ")]
        self.assertEqual([line.get_label() for line in bounds],
                         ["verdict: rms_tracking_error_last_quarter ≤ 5 mm"])
        # Drawn in mm, as the metric is; the sample period on the x axis in ms.
        self.assertEqual(list(bounds[0].get_ydata()), [5.0, 5.0])
        self.assertEqual(ax.get_ylabel(), "rms_tracking_error_last_quarter (mm)")
        self.assertTrue(ax.get_xlabel().startswith("$T_{s}$ (ms)"), ax.get_xlabel())


class Bisection(unittest.TestCase):
    """aic-sweep bisect on short runs: an integer key (the delay in samples) and a real one."""

    def bisect(self, name, *arguments):
        out = os.path.join(common.scratch(name), "out")
        done = common.run([common.AIC_SWEEP, "bisect", "-o", out, "-j", "2", "--set",
                           "simulation.duration=1", "--set", "output.content=summary",
                           *arguments], env={"AIC_SIM": common.aic_sim()})
        with open(os.path.join(out, "boundary.json"), encoding="utf-8") as stream:
            return done, json.load(stream)

    def test_an_integer_key_is_bisected_over_integers_to_an_adjacent_bracket(self):
        done, result = self.bisect(
            "bisect-delay", "--base", DIGITAL_TEST1, "--key", "controller.sample_delay",
            "--low", "0", "--high", "8", "--replicates", "2",
            "--verdict", "max_rms_tracking_error_last_quarter=0.01")
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertTrue(result["found"])
        last, first = result["last_passing"], result["first_failing"]
        self.assertIsInstance(last, int)
        self.assertEqual(first, last + 1)
        by_value = {step["value"]: step for step in result["steps"]}
        self.assertTrue(by_value[last]["holds"])
        self.assertFalse(by_value[first]["holds"])
        self.assertTrue(all(isinstance(v, int) for v in by_value))
        self.assertTrue(all(step["runs"] == 2 for step in result["steps"]))
        self.assertIn(f"bracket [last passing {last}, first failing {first}]", done.stdout)

    def test_a_real_key_is_bisected_to_its_tolerance_around_the_known_answer(self):
        # The smallest saturation bound Test 1 passes is its saturation fraction itself.
        measured = os.path.join(common.scratch("bisect-measure"), "trace.h5")
        common.run([common.aic_sim(), common.TEST1, "-o", measured, "--set",
                    "simulation.duration=1", "--set", "output.content=summary"])
        import h5py
        with h5py.File(measured, "r") as trace:
            saturation = float(trace["summary/saturation_fraction"][()])
        done, result = self.bisect(
            "bisect-bound", "--base", common.TEST1, "--key", "verdict.max_saturation_fraction",
            "--find", "smallest", "--low", "0", "--high", "1", "--tolerance", "0.002")
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertGreaterEqual(result["last_passing"], saturation)
        self.assertLess(result["first_failing"], saturation)
        self.assertLessEqual(result["last_passing"] - result["first_failing"], 0.002)

    def test_no_boundary_in_the_range_is_said_and_is_not_a_success(self):
        done, result = self.bisect(
            "bisect-none", "--base", common.TEST1, "--key", "verdict.max_saturation_fraction",
            "--find", "smallest", "--low", "0.5", "--high", "1", "--tolerance", "0.01")
        self.assertEqual(done.returncode, 1, done.stderr)
        self.assertFalse(result["found"])
        self.assertIn("no boundary found: the verdict holds at --low 0.5 too", done.stdout)

    def test_no_lockstep_runs_each_point_alone(self):
        # Four runs of one family a value: by default they run as lockstep groups (two per
        # thread on two threads) and each run of a group records the group's wall time; with
        # --no-lockstep each runs alone and has its own.
        for flag, alone in (([], False), (["--no-lockstep"], True)):
            out = os.path.join(common.scratch("bisect-lockstep"), "out")
            done = common.run([common.AIC_SWEEP, "bisect", "-o", out, "-j", "2", "--set",
                               "simulation.duration=1", "--set", "output.content=summary",
                               "--base", common.TEST1, "--key",
                               "verdict.max_saturation_fraction", "--find", "smallest",
                               "--low", "0.5", "--high", "1", "--tolerance", "0.01", "--param",
                               "controller.derivative_gain={values: [1500.0, 2000.0, 2500.0, "
                               "3000.0], broadcast: 2}", *flag],
                              env={"AIC_SIM": common.aic_sim()})
            self.assertEqual(done.returncode, 1, done.stderr)  # holds at both ends
            with open(os.path.join(out, "boundary.json"), encoding="utf-8") as stream:
                steps = json.load(stream)["steps"]
            self.assertEqual([step["runs"] for step in steps], [4, 4])
            for step in steps:
                _, rows = common.read_table(os.path.join(out, step["folder"], "results.csv"))
                walls = {row["wall_time"] for row in rows}
                if alone:
                    self.assertEqual(len(walls), 4, (flag, rows))
                else:
                    self.assertLess(len(walls), 4, (flag, rows))

    def test_a_search_needs_a_tolerance_or_integers_and_an_ordered_range(self):
        with self.assertRaisesRegex(Exception, "needs --tolerance"):
            bisect.Search(0.1, 0.2)
        with self.assertRaisesRegex(Exception, "must be below"):
            bisect.Search(2, 1)
        with self.assertRaisesRegex(Exception, "not a multiple of --grid"):
            bisect.Search(0.00015, 0.001, grid=0.0001)
        search = bisect.Search(0.0001, 0.001, grid=0.0001)
        self.assertEqual((search.low, search.high), (1, 10))
        self.assertEqual(search.value(search.middle(1, 10)), 0.0005)
        self.assertIsNone(search.middle(4, 5))


if __name__ == "__main__":
    unittest.main()
