"""The sweep definition: strict keys with their lines, values, ranges, seeded samples, zip."""

import os
import unittest

import common  # noqa: F401  (puts scripts/ on sys.path)
from aic_tools import spec, yamlio


def parse(text, base_dir=None):
    base_dir = base_dir or common.SOURCE_DIR
    return spec.parse(yamlio.loads(text, "s.yaml"), "s.yaml", base_dir)


BASE = "base: configs/paper/test1_unconstrained.yaml\n"


class SweepDefinition(unittest.TestCase):
    def error(self, text):
        with self.assertRaises(spec.SpecError) as caught:
            parse(text)
        return str(caught.exception)

    def test_unknown_top_level_key_is_named_with_its_line(self):
        message = self.error(BASE + "parameters:\n  a.b: [1]\nparamters:\n  c.d: [2]\n")
        self.assertEqual(message, "s.yaml:4: sweep: unknown key 'paramters' (expected one of: "
                         "base, set, combine, parameters, verdict, replicates)")

    def test_unknown_key_in_a_range_is_named_with_its_path(self):
        message = self.error(BASE + "parameters:\n  controller.derivative_gain:\n"
                             "    range: {start: 1, stop: 2, nm: 3}\n")
        self.assertEqual(message, "s.yaml:4: parameters.controller.derivative_gain.range: "
                         "unknown key 'nm' (expected one of: start, stop, num, step, scale)")

    def test_duplicate_key_is_an_error(self):
        with self.assertRaises(yamlio.YamlError) as caught:
            yamlio.loads("parameters:\n  a.b: [1]\n  a.b: [2]\n", "s.yaml")
        self.assertIn("s.yaml: line 3: duplicate key 'a.b' (first at line 2)",
                      str(caught.exception))

    def test_missing_base_file_is_named(self):
        message = self.error("base: no/such.yaml\nparameters:\n  a.b: [1]\n")
        self.assertIn("s.yaml:1: base: no such scenario file:", message)
        self.assertTrue(message.endswith(os.path.join("no", "such.yaml")))

    def test_product_runs_first_parameter_slowest(self):
        sweep = parse(BASE + "parameters:\n  a.x: [1, 2]\n  a.y: {values: [10, 20, 30]}\n")
        self.assertEqual([(p["a.x"], p["a.y"]) for p in sweep.points()],
                         [(1, 10), (1, 20), (1, 30), (2, 10), (2, 20), (2, 30)])

    def test_zip_pairs_values_and_needs_equal_lengths(self):
        sweep = parse(BASE + "combine: zip\nparameters:\n  a.x: [1, 2]\n  a.y: [10, 20]\n")
        self.assertEqual([(p["a.x"], p["a.y"]) for p in sweep.points()], [(1, 10), (2, 20)])
        message = self.error(BASE + "combine: zip\nparameters:\n  a.x: [1, 2]\n  a.y: [1]\n")
        self.assertIn("zip needs the same number of values for every parameter, got a.x: 2, "
                      "a.y: 1", message)

    def test_ranges_by_num_step_and_log_scale(self):
        sweep = parse(BASE + "parameters:\n"
                      "  a.lin: {range: {start: 1000.0, stop: 3000.0, num: 3}}\n"
                      "  a.step: {range: {start: 0, stop: 10, step: 5}}\n"
                      "  a.log: {range: {start: 1.0e2, stop: 1.0e4, num: 3, scale: log}}\n")
        values = {p.key: p.values for p in sweep.parameters}
        self.assertEqual(values["a.lin"], [1000.0, 2000.0, 3000.0])
        self.assertEqual(values["a.step"], [0, 5, 10])
        self.assertEqual(values["a.log"], [100.0, 1000.0, 10000.0])
        tidy = parse(BASE + "parameters:\n"
                     "  a.x: {range: {start: 500.0, stop: 50000.0, num: 5, scale: log}}\n"
                     "  a.y: {range: {start: 0.1, stop: 0.7, step: 0.2}}\n")
        self.assertEqual(tidy.parameters[0].values,
                         [500.0, 1581.13883008419, 5000.0, 15811.3883008419, 50000.0])
        self.assertEqual(tidy.parameters[1].values, [0.1, 0.3, 0.5, 0.7])
        self.assertIn("give exactly one of 'num' and 'step'",
                      self.error(BASE + "parameters:\n  a.x: {range: {start: 0, stop: 1}}\n"))
        self.assertIn("does not lead from 0 to 1",
                      self.error(BASE + "parameters:\n  a.x: {range: {start: 0, stop: 1, "
                                 "step: -1}}\n"))

    def test_yaml_1_2_numbers(self):
        sweep = parse(BASE + "parameters:\n  a.x: [1e12, 2.5E-3, 7]\n")
        self.assertEqual(sweep.parameters[0].values, [1e12, 2.5e-3, 7])

    def test_random_samples_are_reproducible_from_the_seed_and_in_bounds(self):
        text = (BASE + "parameters:\n  a.x:\n    random: {distribution: log-uniform, low: 0.1, "
                "high: 10.0, samples: 50, seed: 3}\n")
        first, second = parse(text).parameters[0].values, parse(text).parameters[0].values
        self.assertEqual(first, second)
        self.assertEqual(len(first), 50)
        self.assertTrue(all(0.1 <= v <= 10.0 for v in first))
        other = parse(text.replace("seed: 3", "seed: 4")).parameters[0].values
        self.assertNotEqual(first, other)
        self.assertIn("missing key 'seed'", self.error(
            BASE + "parameters:\n  a.x:\n    random: {distribution: uniform, low: 0, high: 1, "
            "samples: 2}\n"))
        self.assertIn("log-uniform needs low > 0", self.error(
            BASE + "parameters:\n  a.x:\n    random: {distribution: log-uniform, low: 0, "
            "high: 1, samples: 2, seed: 1}\n"))

    def test_vector_random_samples_per_component(self):
        sweep = parse(BASE + "parameters:\n  a.x:\n    random: {distribution: uniform, "
                      "low: [0, 10], high: [1, 20], samples: 5, seed: 1}\n")
        values = sweep.parameters[0].values
        self.assertTrue(all(0 <= a <= 1 and 10 <= b <= 20 for a, b in values))

    def test_broadcast_turns_a_scalar_into_a_vector(self):
        sweep = parse(BASE + "parameters:\n  a.x: {values: [5.0, 6.0], broadcast: 2}\n")
        parameter = sweep.parameters[0]
        self.assertEqual(parameter.scenario_value(5.0), [5.0, 5.0])
        self.assertEqual(parameter.values, [5.0, 6.0])
        self.assertIn("applies to scalar values only", self.error(
            BASE + "parameters:\n  a.x: {values: [[1, 2]], broadcast: 2}\n"))

    def test_fixed_and_swept_key_conflict(self):
        self.assertIn("'a.x' is both swept (parameters) and fixed (set)",
                      self.error(BASE + "set: {a.x: 1}\nparameters:\n  a.x: [1, 2]\n"))

    def test_flow_text_keeps_every_digit(self):
        for value in (0.1, 1e12, 1.0 / 3.0, 15000.0, 2, -0.0):
            self.assertEqual(yamlio.loads(yamlio.flow(value)), value)
        self.assertEqual(yamlio.flow([1e12, 1e12]), "[1000000000000.0, 1000000000000.0]")
        self.assertEqual(yamlio.flow("pd"), "pd")
        self.assertEqual(yamlio.flow("true"), '"true"')



class WhichAicSim(unittest.TestCase):
    """--aic-sim, else AIC_SIM, else the aic-sim beside aic-sweep (an install), else the
    checkout's build/apps/aic-sim/aic-sim (scripts/aic-sweep), else PATH."""

    def setUp(self):
        import sys
        from aic_tools import programs
        self.programs = programs
        self.folder = common.scratch("which-aic-sim")
        import shutil
        self.addCleanup(shutil.rmtree, self.folder, True)
        saved_argv, saved_env = list(sys.argv), os.environ.get("AIC_SIM")
        os.environ.pop("AIC_SIM", None)

        def restore():
            sys.argv[:] = saved_argv
            if saved_env is not None:
                os.environ["AIC_SIM"] = saved_env
        self.addCleanup(restore)

    def executable(self, *parts):
        path = os.path.join(self.folder, *parts)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        common.write(path, "#!/bin/sh\n")
        os.chmod(path, 0o755)
        return path

    def test_installed_script_runs_the_aic_sim_beside_it(self):
        import sys
        sys.argv[0] = self.executable("prefix", "bin", "aic-sweep")
        beside = self.executable("prefix", "bin", "aic-sim")
        self.assertEqual(self.programs.find_aic_sim(), beside)
        other = self.executable("elsewhere", "aic-sim")
        os.environ["AIC_SIM"] = other
        self.assertEqual(self.programs.find_aic_sim(), other)  # AIC_SIM wins
        self.assertEqual(self.programs.find_aic_sim(beside), beside)  # --aic-sim wins over it

    def test_checkout_script_runs_the_build_tree_aic_sim(self):
        import sys
        sys.argv[0] = self.executable("checkout", "scripts", "aic-sweep")
        self.assertIsNone(self.programs.bundled_aic_sim())
        built = self.executable("checkout", "build", "apps", "aic-sim", "aic-sim")
        self.assertEqual(self.programs.find_aic_sim(), built)

    def test_the_engine_is_the_aic_batch_of_the_aic_sims_build(self):
        from aic_tools.errors import SweepError
        installed = self.executable("prefix", "bin", "aic-sim")
        with self.assertRaises(SweepError) as raised:
            self.programs.find_engine(installed)
        self.assertIn(f"no aic-batch beside {installed} (looked for "
                      f"{os.path.join(self.folder, 'prefix', 'bin', 'aic-batch')} and ",
                      str(raised.exception))
        beside = self.executable("prefix", "bin", "aic-batch")
        self.assertEqual(self.programs.find_engine(installed), beside)
        built = self.executable("build", "apps", "aic-sim", "aic-sim")
        tree = self.executable("build", "apps", "aic-batch", "aic-batch")
        self.assertEqual(self.programs.find_engine(built), tree)


if __name__ == "__main__":
    unittest.main()
