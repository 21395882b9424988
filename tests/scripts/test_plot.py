"""aic-plot: the paper's figures from short Test 1, Test 2 and wall runs, and plots of a sweep
table."""

import os
import unittest

import common

FIGURES = ("errors", "path", "kinematic_estimates", "dynamic_estimates", "contact_force",
           "torques", "lyapunov")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
WALL = os.path.join(common.SOURCE_DIR, "configs", "examples", "wall_setpoint.yaml")
HORIZONTAL = os.path.join(common.SOURCE_DIR, "configs", "examples", "horizontal_arm_ring.yaml")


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


class CompareFigures(unittest.TestCase):
    """aic-plot compare: what is drawn (lines, labels, legend entries), then the command."""

    @classmethod
    def setUpClass(cls):
        cls.folder = common.scratch("plot-compare")
        cls.env = {"PATH": common.decoy_python_path(cls.folder)}
        cls.paper = simulate(cls.folder, common.TEST2, "paper.h5", 0.3)
        cls.soft = os.path.join(cls.folder, "soft.h5")
        done = common.run([common.aic_sim(), common.TEST2, "-o", cls.soft, "--quiet", "--set",
                           "simulation.duration=0.2", "--set",
                           "controller.proportional_gain=[5000, 5000]"])
        if done.returncode != 0:
            raise RuntimeError(done.stderr)
        cls.frozen = os.path.join(cls.folder, "frozen.h5")
        done = common.run([common.aic_sim(), common.TEST2, "-o", cls.frozen, "--quiet", "--set",
                           "simulation.duration=0.3", "--set",
                           "controller.adaptation.dynamic_gain=[1, 1, 1, 1, 1]"])
        if done.returncode != 0:
            raise RuntimeError(done.stderr)
        cls.horizontal = simulate(cls.folder, HORIZONTAL, "horizontal.h5", 0.1)

    def figures(self, paths, labels=None):
        from aic_tools import plot_compare
        drawn = plot_compare.figures(paths, labels)
        self.addCleanup(lambda: [plot_compare.pyplot.close(f) for f in drawn.values()])
        return drawn

    @staticmethod
    def legend(ax):
        legend = ax.get_legend()
        return [t.get_text() for t in legend.get_texts()] if legend else []

    def test_every_figure_has_one_line_per_trace_with_its_label_and_colour(self):
        import numpy
        paths = [self.paper, self.soft, self.frozen]
        labels = ["paper", "K_P = 5000", "small Γ_d"]
        drawn = self.figures(paths, labels)
        self.assertEqual(list(drawn), ["path", "errors", "kinematic_estimates",
                                       "dynamic_estimates", "contact_force", "torques"])
        import h5py
        with h5py.File(self.soft, "r") as f:
            soft_x = f["/task/position"][()]
            soft_xi2 = f["/error/impedance"][:, 1]
            soft_t = f["/time"][()]
        for name, figure in drawn.items():
            for ax in figure.axes:
                traced = [line for line in ax.get_lines() if line.get_label() in labels]
                self.assertEqual([line.get_label() for line in traced], labels,
                                 f"{name}: {ax.get_ylabel()}")
                colours = [line.get_color() for line in traced]
                self.assertEqual(len(set(colours)), 3, name)
            self.assertEqual([t for t in self.legend(figure.axes[0]) if t in labels], labels,
                             name)
        # The path holds the desired circle and the ring once, and each trace's own x.
        path_ax = drawn["path"].axes[0]
        names = [line.get_label() for line in path_ax.get_lines()]
        self.assertEqual(names.count("desired $x_d$"), 1)
        self.assertEqual(len([n for n in names if n.startswith("ring surface")]), 1)
        soft_line = [line for line in path_ax.get_lines() if line.get_label() == labels[1]][0]
        numpy.testing.assert_array_equal(soft_line.get_xdata(), soft_x[:, 0])
        numpy.testing.assert_array_equal(soft_line.get_ydata(), soft_x[:, 1])
        # ξ̃ and x̃: m rows, two columns; the shorter trace keeps its own time axis.
        errors = drawn["errors"].axes
        self.assertEqual(len(errors), 4)
        line = [ln for ln in errors[2].get_lines() if ln.get_label() == labels[1]][0]
        numpy.testing.assert_array_equal(line.get_xdata(), soft_t)
        numpy.testing.assert_array_equal(line.get_ydata(), soft_xi2)
        self.assertEqual([ax.get_title() for ax in errors[:2]],
                         ["impedance error", "tracking error"])
        # Estimates: one axis per parameter with the true value; torques: the limits.
        self.assertEqual(len(drawn["dynamic_estimates"].axes), 5)
        self.assertIn("true $\\theta_{d1}$ = 2.351",
                      self.legend(drawn["dynamic_estimates"].axes[0]))
        self.assertEqual(len(drawn["kinematic_estimates"].axes), 2)
        self.assertIn("$\\pm T_1$ = 150.0", self.legend(drawn["torques"].axes[0]))

    def test_default_labels_are_the_file_names(self):
        drawn = self.figures([self.paper, self.soft])
        self.assertEqual(self.legend(drawn["contact_force"].axes[0]), ["paper", "soft"])

    def test_command_writes_the_figures_and_refuses_other_arms_and_wrong_label_counts(self):
        out = os.path.join(self.folder, "cmp")
        done = common.run([common.AIC_PLOT, "compare", self.paper, self.soft, "--label", "a",
                           "--label", "b", "-o", out, "--prefix", "t2_"], env=self.env)
        self.assertEqual(done.returncode, 0, done.stderr)
        names = ("path", "errors", "kinematic_estimates", "dynamic_estimates", "contact_force",
                 "torques")
        self.assertEqual([os.path.basename(p) for p in done.stdout.split()],
                         [f"t2_{n}.png" for n in names])
        for name in names:
            self.assertGreater(png_size(os.path.join(out, f"t2_{name}.png"))[0], 400)
        done = common.run([common.AIC_PLOT, "compare", self.paper, self.horizontal, "-o", out],
                          env=self.env)
        self.assertEqual(done.returncode, 2)
        self.assertIn(f"compare: {self.horizontal} is of another arm than {self.paper} "
                      f"(arm.model planar2r_horizontal", done.stderr)
        done = common.run([common.AIC_PLOT, "compare", self.paper, self.soft, "--label", "a",
                           "-o", out], env=self.env)
        self.assertEqual(done.returncode, 2)
        self.assertIn("compare: 1 --label for 2 traces", done.stderr)
        done = common.run([common.AIC_PLOT, "compare", self.paper, "-o", out, "--only", "lyap"],
                          env=self.env)
        self.assertEqual(done.returncode, 2)
        self.assertIn("--only: unknown figure 'lyap'", done.stderr)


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
        self.assertNotIn("did you mean", done.stderr)  # nothing is near enough
        done = self.plot("--x", "controller.derivative_gian", "-o", target)
        self.assertEqual(done.returncode, 2)
        self.assertIn("--x controller.derivative_gian: no such column in ", done.stderr)
        self.assertIn("(did you mean controller.derivative_gain?); columns: ", done.stderr)
        done = self.plot("--x", "controller.derivative_gain", "--where",
                         "controller.proportional_gain=12345", "-o", target)
        self.assertEqual(done.returncode, 2)
        self.assertIn("--where controller.proportional_gain=12345: no run has this value",
                      done.stderr)
        self.assertFalse(os.path.exists(target))


if __name__ == "__main__":
    unittest.main()
