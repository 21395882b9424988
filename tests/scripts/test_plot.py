"""aic-plot: the paper's figures from short Test 1, Test 2 and wall runs, and plots of a sweep
table."""

import os
import unittest

import common

FIGURES = ("errors", "path", "kinematic_estimates", "dynamic_estimates", "contact_force",
           "torques", "lyapunov")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
WALL = os.path.join(common.SOURCE_DIR, "configs", "examples", "wall_setpoint.yaml")


def png_size(path):
    """(width, height) from the IHDR chunk of a PNG file."""
    with open(path, "rb") as stream:
        head = stream.read(24)
    if head[:8] != PNG_SIGNATURE:
        raise AssertionError(f"{path} is not a PNG file")
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


def simulate(folder, scenario, name, duration):
    trace = os.path.join(folder, name)
    done = common.run([common.aic_sim(), scenario, "-o", trace, "--quiet",
                       "--set", f"simulation.duration={duration}"])
    if done.returncode != 0:
        raise RuntimeError(f"aic-sim {scenario} failed: {done.stderr}")
    return trace


class TraceFigures(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = common.scratch("plot-trace")
        cls.env = {"PATH": common.decoy_python_path(cls.folder)}

    def check_figures(self, trace, out):
        done = common.run([common.AIC_PLOT, "trace", trace, "-o", out], env=self.env)
        self.assertEqual(done.returncode, 0, done.stderr)
        written = done.stdout.split()
        self.assertEqual([os.path.basename(p) for p in written], [f"{n}.png" for n in FIGURES])
        for name in FIGURES:
            width, height = png_size(os.path.join(out, f"{name}.png"))
            self.assertGreater(width, 400, name)
            self.assertGreater(height, 300, name)
        self.assertEqual([f for f in os.listdir(out) if ".tmp" in f], [])

    def test_test1_trace_gives_every_figure(self):
        trace = simulate(self.folder, common.TEST1, "test1.h5", 0.5)
        self.check_figures(trace, os.path.join(self.folder, "test1"))

    def test_test2_ring_trace_gives_every_figure(self):
        trace = simulate(self.folder, common.TEST2, "test2.h5", 0.5)
        self.check_figures(trace, os.path.join(self.folder, "test2"))

    def test_wall_setpoint_trace_gives_every_figure(self):
        trace = simulate(self.folder, WALL, "wall.h5", 0.5)
        self.check_figures(trace, os.path.join(self.folder, "wall"))

    def test_only_and_prefix(self):
        trace = simulate(self.folder, common.TEST1, "only.h5", 0.2)
        out = os.path.join(self.folder, "only")
        done = common.run([common.AIC_PLOT, "trace", trace, "-o", out, "--only", "path,errors",
                           "--prefix", "t1_"], env=self.env)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(sorted(os.listdir(out)), ["t1_errors.png", "t1_path.png"])

    def test_a_file_that_is_not_a_trace_is_refused(self):
        bogus = common.write(os.path.join(self.folder, "bogus.h5"), "not HDF5\n")
        done = common.run([common.AIC_PLOT, "trace", bogus, "-o", self.folder], env=self.env)
        self.assertEqual(done.returncode, 2)
        self.assertIn(f"aic-plot: error: {bogus}: cannot read as HDF5", done.stderr)
        done = common.run([common.AIC_PLOT, "trace", common.TEST1, "-o", self.folder,
                           "--only", "paths"], env=self.env)
        self.assertEqual(done.returncode, 2)
        self.assertIn("--only: unknown figure 'paths'", done.stderr)


class SweepTablePlots(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = common.scratch("plot-sweep")
        cls.out = os.path.join(cls.folder, "sweep")
        sweep_file = common.write(os.path.join(cls.folder, "grid.yaml"), f"""\
base: {common.TEST1}
set:
  simulation.duration: 0.2
parameters:
  controller.proportional_gain: {{values: [10000.0, 15000.0], broadcast: 2}}
  controller.derivative_gain: {{values: [1500.0, 2000.0, 2500.0], broadcast: 2}}
""")
        done = common.run([common.AIC_SWEEP, "run", sweep_file, "-o", cls.out, "-j", "2"],
                          env={"AIC_SIM": common.aic_sim()})
        if done.returncode != 0:
            raise RuntimeError(f"the sweep failed: {done.stderr}")
        cls.table = os.path.join(cls.out, "results.csv")

    def plot(self, *arguments):
        return common.run([common.AIC_PLOT, "sweep", self.table,
                           "--metric", "rms_tracking_error", *arguments])

    def test_line_plot_against_one_parameter(self):
        target = os.path.join(self.folder, "line.png")
        done = self.plot("--x", "controller.derivative_gain", "--log-metric", "-o", target)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertGreater(png_size(target)[0], 400)

    def test_heat_map_of_two_parameters(self):
        target = os.path.join(self.folder, "heat.png")
        done = self.plot("--x", "controller.proportional_gain", "--y",
                         "controller.derivative_gain", "-o", target)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertGreater(png_size(target)[0], 300)

    def test_points_for_a_zip_sweep(self):
        out = os.path.join(self.folder, "zip")
        sweep_file = common.write(os.path.join(self.folder, "zip.yaml"), f"""\
base: {common.TEST1}
set:
  simulation.duration: 0.2
combine: zip
parameters:
  controller.adaptation.kinematic_gain:
    random: {{distribution: log-uniform, low: 0.5, high: 5.0, samples: 3, seed: 11}}
    broadcast: true
  controller.adaptation.kinematic_filter_weight:
    random: {{distribution: uniform, low: 20.0, high: 80.0, samples: 3, seed: 12}}
    broadcast: true
""")
        done = common.run([common.AIC_SWEEP, "run", sweep_file, "-o", out, "-j", "2"],
                          env={"AIC_SIM": common.aic_sim()})
        self.assertEqual(done.returncode, 0, done.stderr)
        target = os.path.join(self.folder, "zip.png")
        done = common.run([common.AIC_PLOT, "sweep", os.path.join(out, "results.csv"),
                           "--metric", "kinematic_estimate_error_norm", "--x",
                           "controller.adaptation.kinematic_gain", "--log-x", "-o", target])
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertGreater(png_size(target)[0], 400)

    def test_errors_name_the_column(self):
        target = os.path.join(self.folder, "never.png")
        done = self.plot("--x", "controller.damping", "-o", target)
        self.assertEqual(done.returncode, 2)
        self.assertIn("--x controller.damping: no such column in", done.stderr)
        done = self.plot("--x", "controller.derivative_gain", "--where",
                         "controller.proportional_gain=12345", "-o", target)
        self.assertEqual(done.returncode, 2)
        self.assertIn("--where controller.proportional_gain=12345: no run has this value",
                      done.stderr)
        self.assertFalse(os.path.exists(target))


if __name__ == "__main__":
    unittest.main()
