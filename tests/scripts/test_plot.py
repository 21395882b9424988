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
SERIAL_TEST2 = os.path.join(common.SOURCE_DIR, "configs", "serial", "test2_paper_arm_urdf.yaml")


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
        cls.serial = simulate(cls.folder, SERIAL_TEST2, "serial.h5", 0.3)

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

    def test_the_paper_arm_as_a_serial_chain_overlays_its_closed_form(self):
        # Another arm.model, the same n, m, r, p and units of θk and θd (the serial trace
        # writes its units by counts, 'N m s²/rad ×3, N m ×2').
        drawn = self.figures([self.paper, self.serial], ["planar2r", "serial"])
        estimates = drawn["dynamic_estimates"].axes
        self.assertEqual(len(estimates), 5)
        for ax in estimates:
            self.assertEqual([line.get_label() for line in ax.get_lines()
                              if line.get_label() in ("planar2r", "serial")],
                             ["planar2r", "serial"])
        self.assertIn("N m", estimates[4].get_ylabel())
        self.assertNotIn("×", estimates[4].get_ylabel())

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

    def figure(self, table, *arguments, **options):
        from matplotlib import pyplot
        from aic_tools import plot_sweep
        figure = plot_sweep.make_figure(table, *arguments, **options)
        self.addCleanup(pyplot.close, figure)
        return figure

    def test_axes_carry_the_schema_symbol_and_unit_and_the_title_names_the_metric(self):
        figure = self.figure(self.table, "rms_tracking_error", "controller.derivative_gain",
                             "controller.proportional_gain")
        ax = figure.axes[0]
        self.assertEqual(ax.get_xlabel(), "$K_{D}$ (N\u00b7s/m): controller.derivative_gain")
        self.assertEqual(ax.get_ylabel(), "$K_{P}$ (N/m): controller.proportional_gain")
        self.assertEqual(ax.get_title(), "rms_tracking_error (m)")
        self.assertEqual([t.get_text() for t in ax.get_xticklabels()], ["1500", "2000", "2500"])
        line = self.figure(self.table, "rms_tracking_error", "controller.derivative_gain")
        self.assertEqual(line.axes[0].get_xlabel(),
                         "$K_{D}$ (N\u00b7s/m): controller.derivative_gain")
        self.assertEqual(line.axes[0].get_title(), "rms_tracking_error (m)")

    def test_tick_values_are_rounded_but_kept_apart(self):
        from aic_tools import plot_sweep
        self.assertEqual(plot_sweep._ticks([3684.03, 5000.0, 0.000123456]),
                         ["3680", "5000", "0.000123"])
        self.assertEqual(plot_sweep._ticks([1.0001, 1.0002]), ["1.0001", "1.0002"])

    def test_log_colour_scale(self):
        from matplotlib.colors import LogNorm
        figure = self.figure(self.table, "rms_tracking_error", "controller.derivative_gain",
                             "controller.proportional_gain", log_metric=True)
        self.assertIsInstance(figure.axes[0].collections[0].norm, LogNorm)
        figure = self.figure(self.table, "rms_tracking_error", "controller.derivative_gain",
                             "controller.proportional_gain")
        self.assertNotIsInstance(figure.axes[0].collections[0].norm, LogNorm)

    def test_singular_runs_are_counted_apart_from_diverged_and_failed_ones(self):
        from aic_tools import plot_sweep
        rows = [{"status": s} for s in ("completed", "singular", "diverged", "failed", "singular")]
        self.assertEqual(plot_sweep._not_drawn(rows),
                         "1 diverged, 2 singular, 1 failed (not drawn)")

    def test_diverged_runs_are_counted_apart_from_failed_ones(self):
        header, rows = common.read_table(self.table)
        rows[1]["status"], rows[1]["rms_tracking_error"] = "diverged", ""
        rows[2]["status"], rows[2]["rms_tracking_error"] = "failed", ""
        edited = os.path.join(self.out, "edited.csv")  # beside results.csv: same run_dir paths
        with open(edited, "w", encoding="utf-8", newline="") as stream:
            import csv
            writer = csv.DictWriter(stream, fieldnames=header)
            writer.writeheader()
            writer.writerows(rows)
        line = self.figure(edited, "rms_tracking_error", "controller.derivative_gain")
        self.assertEqual(line.axes[0].get_title(),
                         "rms_tracking_error (m)\n1 diverged, 1 failed (not drawn)")
        heat = self.figure(edited, "rms_tracking_error", "controller.derivative_gain",
                           "controller.proportional_gain")
        self.assertIn("1 diverged, 1 failed (not drawn)", heat.axes[0].get_title())
        self.assertIn("diverged", [t.get_text() for t in heat.axes[0].texts])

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


class TraceFigureContents(unittest.TestCase):
    """What the trace figures draw, read from the figure objects before they are saved."""

    @classmethod
    def setUpClass(cls):
        from aic_tools import plot_trace
        cls.pt = plot_trace
        cls.folder = common.scratch("plot-contents")
        cls.ring = simulate(cls.folder, common.TEST2, "ring.h5", 0.4)
        # The printed bilateral law blows up within 0.1 s (docs: Test 2 variants).
        cls.diverged = os.path.join(cls.folder, "bilateral.h5")
        done = common.run([common.aic_sim(), os.path.join(common.SOURCE_DIR, "configs", "paper",
                                                          "test2_bilateral_ring.yaml"),
                           "-o", cls.diverged, "--quiet"])
        if done.returncode != 1:
            raise RuntimeError(f"the bilateral run did not diverge: {done.stderr}")

    def figure(self, path, name, **options):
        from matplotlib import pyplot
        figure = self.pt.make_figure(self.pt.load(path, **options), name)
        self.addCleanup(pyplot.close, figure)
        return figure

    @staticmethod
    def main_axes(figure):
        return [ax for ax in figure.axes if ax.get_label() != "steady state"]

    @staticmethod
    def insets(figure):
        return [child for ax in figure.axes for child in ax.child_axes
                if child.get_label() == "steady state"]

    def test_every_figure_draws_the_columns_of_its_datasets(self):
        """Each curve is its dataset's column, read here with h5py, on the axes and with the label
        that name it: a figure that plotted another column, another dataset or the columns in
        another order fails (the PNGs of TraceFigures would not show it)."""
        import h5py
        import numpy
        names = ("time", "error/impedance", "error/tracking", "task/position", "task/desired",
                 "estimate/kinematic", "estimate/dynamic", "contact/force",
                 "control/torque_command", "control/torque", "lyapunov/V")
        with h5py.File(self.ring, "r") as f:
            data = {name: numpy.asarray(f[name][()], dtype=float) for name in names}
        t = data["time"]
        for name in names[1:-1]:  # columns that differ, or a swap could not show
            columns = data[name].T
            for i in range(1, len(columns)):
                self.assertFalse(numpy.array_equal(columns[0], columns[i]), name)

        def assert_curve(ax, x, y, label, figure):
            for line in ax.get_lines():
                if ((label is None or line.get_label() == label)
                        and numpy.array_equal(numpy.asarray(line.get_xdata(), dtype=float), x)
                        and numpy.array_equal(numpy.asarray(line.get_ydata(), dtype=float), y)):
                    return
            self.fail(f"{figure}: no curve {label or '(unlabelled)'} drawing these data on its "
                      f"axes (curves: {[line.get_label() for line in ax.get_lines()]})")

        axes = self.main_axes(self.figure(self.ring, "errors"))
        for i in range(2):
            assert_curve(axes[2 * i], t, data["error/impedance"][:, i], None, "errors")
            assert_curve(axes[2 * i + 1], t, data["error/tracking"][:, i], None, "errors")
        ax = self.main_axes(self.figure(self.ring, "path"))[0]
        x, desired = data["task/position"], data["task/desired"]
        assert_curve(ax, x[:, 0], x[:, 1], "end effector $x$", "path")
        assert_curve(ax, desired[:, 0], desired[:, 1], "desired $x_d$", "path")
        ax = self.main_axes(self.figure(self.ring, "kinematic_estimates"))[0]
        for i in range(2):
            assert_curve(ax, t, data["estimate/kinematic"][:, i],
                         f"$\\hat{{\\theta}}_{{k{i + 1}}}$", "kinematic_estimates")
        axes = self.main_axes(self.figure(self.ring, "dynamic_estimates"))
        for i in range(5):
            assert_curve(axes[i], t, data["estimate/dynamic"][:, i],
                         f"$\\hat{{\\theta}}_{{d{i + 1}}}$", "dynamic_estimates")
        ax = self.main_axes(self.figure(self.ring, "contact_force"))[0]
        force = data["contact/force"]
        for i in range(2):
            assert_curve(ax, t, force[:, i], f"$f_{{e{i + 1}}}$", "contact_force")
        assert_curve(ax, t, numpy.linalg.norm(force, axis=1), "$\\|f_e\\|$", "contact_force")
        axes = self.main_axes(self.figure(self.ring, "torques"))
        for i in range(2):
            assert_curve(axes[i], t, data["control/torque_command"][:, i],
                         f"commanded $\\tau_{i + 1}$, eq. (16)", "torques")
            assert_curve(axes[i], t, data["control/torque"][:, i], f"applied $\\tau_{i + 1}$",
                         "torques")
        ax = self.main_axes(self.figure(self.ring, "lyapunov"))[0]
        assert_curve(ax, t, data["lyapunov/V"].reshape(-1), None, "lyapunov")

    def test_units_are_typeset(self):
        self.assertEqual(self.pt.typeset_units("N m s^2/rad"), "N\u00b7m\u00b7s$^{2}$/rad")
        self.assertEqual(self.pt.typeset_units("rad/s^2"), "rad/s$^{2}$")
        self.assertEqual(self.pt.typeset_units("J (mixed)"), "J (mixed)")
        figure = self.figure(self.ring, "dynamic_estimates")
        labels = [ax.get_ylabel() for ax in self.main_axes(figure)]
        self.assertIn("(N\u00b7m\u00b7s$^{2}$/rad)", labels[0])
        self.assertIn("(N\u00b7m)", labels[3])
        torques = self.figure(self.ring, "torques")
        self.assertTrue(self.main_axes(torques)[0].get_ylabel().endswith("(N\u00b7m)"))

    def test_title_names_the_scenario_not_only_the_file(self):
        figure = self.figure(self.ring, "errors")
        self.assertEqual(figure._suptitle.get_text(),
                         "planar2r on a ring (k_e = 5000 N/m), circle path, pd potential\n"
                         "ring.h5")
        figure = self.figure(self.ring, "errors", title="K_P = 15000")
        self.assertEqual(figure._suptitle.get_text(), "K_P = 15000\nring.h5")

    def test_time_window_and_axis_limits(self):
        figure = self.figure(self.ring, "errors", start=0.1, end=0.3,
                             limits={"errors": (-0.002, 0.002)})
        for ax in self.main_axes(figure):
            self.assertEqual(ax.get_ylim(), (-0.002, 0.002))
            low, high = ax.get_xlim()
            self.assertGreater(low, 0.08)
            self.assertLess(high, 0.32)
            for line in ax.get_lines():
                xs = line.get_xdata()
                if len(xs) > 2:
                    self.assertGreaterEqual(min(xs), 0.1)
                    self.assertLessEqual(max(xs), 0.3)
        with self.assertRaises(self.pt.TraceError):
            self.pt.load(self.ring, start=5.0)

    def test_steady_state_insets_zoom_on_the_last_quarter(self):
        figure = self.figure(self.ring, "errors")
        insets = self.insets(figure)
        self.assertEqual(len(insets), 4)  # ξ̃1, ξ̃2, x̃1, x̃2
        main = self.main_axes(figure)[0]
        low, high = insets[0].get_xlim()
        self.assertAlmostEqual(low, 0.3, places=2)
        self.assertAlmostEqual(high, 0.4, places=6)
        main_span = main.get_ylim()[1] - main.get_ylim()[0]
        inset_span = insets[0].get_ylim()[1] - insets[0].get_ylim()[0]
        self.assertLess(inset_span, 0.5 * main_span)
        # Every data point of the inset's line is inside its limits.
        ys = insets[0].get_lines()[0].get_ydata()
        self.assertGreaterEqual(min(ys), insets[0].get_ylim()[0])
        self.assertLessEqual(max(ys), insets[0].get_ylim()[1])
        figure = self.figure(self.ring, "dynamic_estimates", steady_from=0.2)
        self.assertEqual(len(self.insets(figure)), 5)
        self.assertAlmostEqual(self.insets(figure)[0].get_xlim()[0], 0.2, places=2)
        self.assertEqual(len(self.insets(self.figure(self.ring, "kinematic_estimates"))), 1)

    def test_ring_and_desired_path_are_drawn_over_the_trace(self):
        ax = self.figure(self.ring, "path").axes[0]
        by_label = {line.get_label(): line for line in ax.get_lines()}
        trace = by_label["end effector $x$"]
        self.assertGreater(by_label["desired $x_d$"].get_zorder(), trace.get_zorder())
        ring = [line for label, line in by_label.items() if label.startswith("ring surface")]
        self.assertEqual(len(ring), 1)
        self.assertGreater(ring[0].get_zorder(), trace.get_zorder())

    def test_diverged_run_leaves_out_the_blown_up_tail_and_marks_the_divergence(self):
        trace = self.pt.load(self.diverged)
        self.assertEqual(trace.status, "diverged")
        raw = self.pt.Trace(self.diverged)
        self.assertLess(trace.time.size, raw.time.size)
        self.assertEqual(trace.diverged_at, trace.time[-1])
        for name, values in trace.data.items():
            self.assertTrue(numpy_all_finite(values), name)
        figure = self.figure(self.diverged, "errors")
        for ax in self.main_axes(figure):
            marks = [line for line in ax.get_lines()
                     if list(line.get_xdata()) == [trace.diverged_at, trace.diverged_at]]
            self.assertEqual(len(marks), 1)
            texts = [t.get_text() for t in ax.texts]
            self.assertIn(f" diverged at t = {trace.diverged_at:.6g} s", texts)
        self.assertIn("(diverged)", figure._suptitle.get_text())
        # The θ̂d1 axis is set by the kept samples, not by the 1e51 of the last one.
        ax = self.main_axes(self.figure(self.diverged, "dynamic_estimates"))[0]
        self.assertLess(max(abs(v) for v in ax.get_ylim()), 1e4)


class SingularAndPhysicalTraceFigures(unittest.TestCase):
    """A run that ended singular is cut and marked like a diverged one; the true θd of an arm in
    physical form is read from its resolved scenario's record of the derivation."""

    @classmethod
    def setUpClass(cls):
        from aic_tools import plot_trace
        cls.pt = plot_trace
        cls.folder = common.scratch("plot-singular")
        # A huge Γ_d1 drives M − M̂ + M̂0 of the exact-acceleration loop singular at t = 0.0029 s.
        cls.singular = os.path.join(cls.folder, "singular.h5")
        done = common.run([common.aic_sim(), os.path.join(common.SOURCE_DIR, "configs", "paper",
                                                          "test1_ideal.yaml"),
                           "-o", cls.singular, "--quiet", "--set", "simulation.duration=1",
                           "--set",
                           "controller.adaptation.dynamic_gain=[1000000.0, 0.007, 0.8, 200.0, 1.5]"])
        if done.returncode != 1:
            raise RuntimeError(f"the run did not end singular: {done.stderr}")
        cls.physical = simulate(cls.folder, os.path.join(common.SOURCE_DIR, "configs", "paper",
                                                         "test1_physical_arm.yaml"),
                                "physical.h5", 0.2)

    def figure(self, path, name):
        from matplotlib import pyplot
        figure = self.pt.make_figure(self.pt.load(path), name)
        self.addCleanup(pyplot.close, figure)
        return figure

    def test_singular_run_is_marked_with_its_status(self):
        trace = self.pt.load(self.singular)
        self.assertEqual(trace.status, "singular")
        self.assertIsNotNone(trace.diverged_at)
        self.assertGreater(trace.diverged_at, 0.002)  # 0.0029 s, the first sample it stops at
        self.assertLess(trace.diverged_at, 0.004)
        figure = self.figure(self.singular, "errors")
        texts = [t.get_text() for ax in figure.axes for t in ax.texts]
        self.assertIn(f" singular at t = {trace.diverged_at:.6g} s", texts)
        self.assertIn("(singular)", figure._suptitle.get_text())

    def test_physical_arm_draws_its_derived_true_parameters(self):
        trace = self.pt.load(self.physical)
        self.assertIsNone(trace.scenario["arm"].get("dynamic_parameters"))
        derived = trace.setting("arm.dynamic_parameters")
        self.assertEqual(derived, trace.scenario["arm"]["physical"]["derived"]["dynamic_parameters"])
        self.assertAlmostEqual(derived[0], 2.35157, places=5)
        figure = self.figure(self.physical, "dynamic_estimates")
        labels = [line.get_label() for ax in figure.axes for line in ax.get_lines()]
        self.assertIn(f"true $\\theta_{{d1}}$ = {derived[0]}", labels)


def numpy_all_finite(values):
    import numpy
    return bool(numpy.all(numpy.isfinite(values)))


if __name__ == "__main__":
    unittest.main()
