"""aic-plot: the paper's figures from short Test 1, Test 2 and wall runs, and plots of a sweep
table."""

import glob
import os
import unittest

import numpy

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


class FigureFiles:
    """Runs `aic-plot trace` (with a decoy python3 first on PATH) and checks it writes every
    figure as a PNG of a sensible size, and no temporary file."""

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


class TraceFigures(FigureFiles, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = common.scratch("plot-trace")
        cls.env = {"PATH": common.decoy_python_path(cls.folder)}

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

    def bilateral(self):
        # The printed bilateral law blows up within 0.1 s: its θ̂d reach 1e190 and more.
        trace = os.path.join(self.folder, "bilateral.h5")
        if not os.path.exists(trace):
            done = common.run([common.aic_sim(), os.path.join(
                common.SOURCE_DIR, "configs", "paper", "test2_bilateral_ring.yaml"), "-o", trace,
                "--quiet", "--set", "simulation.duration=0.3"])
            self.assertEqual(done.returncode, 1, done.stderr)
        return trace

    def test_a_diverged_trace_is_cut_and_marked_and_the_axes_stay_readable(self):
        from aic_tools import plot_trace
        diverged = self.bilateral()
        cut = plot_trace.load(diverged)
        raw = plot_trace.Trace(diverged)
        self.assertLess(cut.time.size, raw.time.size)
        drawn = self.figures([self.paper, diverged], ["paper", "bilateral"])
        for name in ("errors", "dynamic_estimates", "torques", "contact_force"):
            figure = drawn[name]
            self.assertIn("1 diverged (cut at the mark)", figure._suptitle.get_text(), name)
            for ax in figure.axes:
                if ax.get_label() == "steady state":
                    continue
                low, high = ax.get_ylim()
                self.assertLess(max(abs(low), abs(high)), 1e6, f"{name}: {ax.get_ylabel()}")
                marks = [line for line in ax.get_lines() if list(line.get_xdata()) ==
                         [cut.diverged_at, cut.diverged_at]]
                self.assertEqual(len(marks), 1, f"{name}: {ax.get_ylabel()}")
                self.assertIn(f" bilateral diverged at t = {cut.diverged_at:.6g} s",
                              [t.get_text() for t in ax.texts])
        # No drawn sample of the diverged trace lies past its last sample kept.
        for ax in drawn["dynamic_estimates"].axes:
            for line in ax.get_lines():
                if line.get_label() == "bilateral":
                    self.assertLessEqual(max(line.get_xdata()), cut.diverged_at)

    def test_window_limits_and_insets_as_for_one_trace(self):
        from aic_tools import plot_compare
        drawn = plot_compare.figures([self.paper, self.frozen], ["paper", "frozen"],
                                     start=0.1, end=0.25, steady_from=0.2,
                                     limits={"errors": (-0.01, 0.01)})
        self.addCleanup(lambda: [plot_compare.pyplot.close(f) for f in drawn.values()])
        errors = drawn["errors"]
        main = [ax for ax in errors.axes if ax.get_label() != "steady state"]
        insets = [child for ax in main for child in ax.child_axes
                  if child.get_label() == "steady state"]
        self.assertEqual(len(insets), len(main))  # one inset per panel
        for ax in main:
            self.assertEqual(ax.get_ylim(), (-0.01, 0.01))
            for line in ax.get_lines():
                if line.get_label() in ("paper", "frozen"):
                    self.assertGreaterEqual(min(line.get_xdata()), 0.1 - 1e-12)
                    self.assertLessEqual(max(line.get_xdata()), 0.25 + 1e-12)
        for inset in insets:
            self.assertEqual(inset.get_title(), "from t = 0.2 s")
            self.assertEqual(inset.get_xlim()[0], 0.2)
            self.assertNotEqual(inset.get_ylim(), (-0.01, 0.01))  # the insets keep theirs
        estimates = drawn["dynamic_estimates"]
        self.assertEqual(sum(child.get_label() == "steady state" for ax in estimates.axes
                             for child in ax.child_axes), 5)
        # A window that holds no sample of a trace is an error naming it.
        from aic_tools.plot_trace import TraceError
        with self.assertRaisesRegex(TraceError, "soft.h5: no sample in the time window"):
            plot_compare.figures([self.paper, self.soft], start=0.25)

    def test_the_command_takes_the_window_limits_and_checks_them(self):
        out = os.path.join(self.folder, "windowed")
        done = common.run([common.AIC_PLOT, "compare", self.paper, self.frozen, "-o", out,
                           "--from", "0.05", "--to", "0.3", "--steady-from", "0.2", "--ylim",
                           "errors=-0.02,0.02", "--only", "errors"], env=self.env)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(done.stdout, os.path.join(out, "errors.png") + "\n")
        for bad, message in (("errors=0.02,-0.02", "LOW must be below HIGH"),
                             ("lyapunov=0,1", "unknown figure 'lyapunov'"),
                             ("errors=1", "expected FIGURE=LOW,HIGH")):
            done = common.run([common.AIC_PLOT, "compare", self.paper, self.frozen, "-o", out,
                               "--ylim", bad], env=self.env)
            self.assertEqual(done.returncode, 2, done.stderr)
            self.assertIn(message, done.stderr)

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

    def trace(self):
        return sorted(glob.glob(os.path.join(self.out, "runs", "*", "trace.h5")))[0]

    def test_output_folders_are_made_and_a_file_in_the_way_is_named(self):
        # Missing folders (two levels) are made, as aic-plot trace makes its folder; a plain
        # name writes into the working folder; a file where a folder should be is one line.
        target = os.path.join(self.folder, "missing", "deeper", "line.png")
        done = self.plot("--x", "controller.derivative_gain", "-o", target)
        self.assertEqual((done.returncode, done.stdout), (0, target + "\n"), done.stderr)
        self.assertGreater(png_size(target)[0], 400)
        here = os.path.join(self.folder, "here")
        os.makedirs(here, exist_ok=True)
        done = common.run([common.AIC_PLOT, "sweep", self.table, "--metric",
                           "rms_tracking_error", "--x", "controller.derivative_gain",
                           "-o", "plain.png"], cwd=here)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertGreater(png_size(os.path.join(here, "plain.png"))[0], 400)
        blocker = common.write(os.path.join(self.folder, "blocker"), "a file\n")
        for command in (["sweep", self.table, "--metric", "rms_tracking_error", "--x",
                         "controller.derivative_gain", "-o", os.path.join(blocker, "x.png")],
                        ["trace", self.trace(), "-o", blocker]):
            done = common.run([common.AIC_PLOT, *command])
            self.assertEqual(done.returncode, 2, done.stderr)
            self.assertEqual(done.stderr, f"aic-plot: error: {blocker}: cannot create the "
                                          f"output folder: a file of that name exists\n")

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
        # Test 1's verdict (its config's criteria) fails every 0.2 s run: x̃ has not settled.
        self.assertEqual(ax.get_title(), "rms_tracking_error (mm)\nverdict: 0 pass, 6 fail")
        self.assertEqual(len(ax.patches), 6)  # each failing cell outlined
        self.assertEqual([t.get_text() for t in ax.get_xticklabels()], ["1500", "2000", "2500"])
        line = self.figure(self.table, "rms_tracking_error", "controller.derivative_gain")
        self.assertEqual(line.axes[0].get_xlabel(),
                         "$K_{D}$ (N\u00b7s/m): controller.derivative_gain")
        self.assertEqual(line.axes[0].get_title(),
                         "rms_tracking_error (mm)\nverdict: 0 pass, 6 fail")
        # Every failing run ringed in red, none left out.
        rings = [ln for ln in line.axes[0].lines if ln.get_label() == "verdict: fail"]
        self.assertEqual(sum(len(ln.get_xdata()) for ln in line.axes[0].lines
                             if ln.get_marker() == "o" and ln.get_markerfacecolor() == "none"),
                         6)
        self.assertEqual(len(rings), 1)

    def test_lengths_are_drawn_in_mm_fractions_in_percent_and_seconds_in_ms(self):
        import numpy
        _, rows = common.read_table(self.table)
        heat = self.figure(self.table, "rms_tracking_error", "controller.derivative_gain",
                           "controller.proportional_gain")
        ax = heat.axes[0]
        # Each cell's label is its run's value in mm (3 significant digits), not in metres.
        labels = sorted(t.get_text() for t in ax.texts if t.get_text() and
                        t.get_text()[0].isdigit())
        self.assertEqual(labels, sorted(format(1e3 * float(r["rms_tracking_error"]), ".3g")
                                        for r in rows))
        self.assertEqual(heat.axes[1].get_ylabel(), "rms_tracking_error (mm)")
        line = self.figure(self.table, "saturation_fraction", "controller.derivative_gain")
        self.assertEqual(line.axes[0].get_ylabel(), "saturation_fraction (%)")
        drawn = numpy.concatenate([ln.get_ydata() for ln in line.axes[0].lines
                                   if ln.get_linestyle() == "-"])
        self.assertEqual(sorted(drawn), sorted(100 * float(r["saturation_fraction"])
                                               for r in rows))
        # A metric without a length or a fraction is drawn as stored.
        steps = self.figure(self.table, "steps", "controller.derivative_gain")
        self.assertEqual(steps.axes[0].get_ylabel(), "steps (1)")

    def test_a_heat_map_of_30_values_is_sized_to_read_with_the_period_in_ms(self):
        from aic_tools import plot_sweep
        out = os.path.join(self.folder, "thirty")
        done = common.run([common.AIC_SWEEP, "run", "--base", common.TEST1, "--set",
                           "output.content=summary", "--set", "simulation.duration=0.05",
                           "--param", "controller.sample_period={range: {start: 0.0001, "
                           "stop: 0.003, num: 30}}", "--param", "controller.sample_delay=[0]",
                           "-o", out, "-j", "2"], env={"AIC_SIM": common.aic_sim()})
        self.assertIn(done.returncode, (0, 1), done.stderr)
        table = os.path.join(out, "results.csv")
        target = os.path.join(self.folder, "thirty.png")
        plot_sweep.plot_table(table, target, "rms_tracking_error", "controller.sample_period",
                              "controller.sample_delay")
        width, height = png_size(target)
        self.assertLessEqual(width, 1440)
        self.assertGreaterEqual(height, 400)
        figure = self.figure(table, "rms_tracking_error", "controller.sample_period",
                             "controller.sample_delay")
        ax = figure.axes[0]
        self.assertEqual(ax.get_xlabel(), "$T_{s}$ (ms): controller.sample_period")
        ticks = [t.get_text() for t in ax.get_xticklabels()]
        self.assertEqual(ticks[0], "0.1")
        self.assertEqual(ticks[-1], "3")
        # Every completed cell labelled, in a font no smaller than 5 points.
        texts = [t for t in ax.texts if t.get_text() and t.get_text()[0].isdigit()]
        self.assertEqual(len(texts), 30)
        self.assertGreaterEqual(min(t.get_fontsize() for t in texts), 5.0)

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
        self.assertEqual(plot_sweep._not_completed(rows, "marked"),
                         "1 diverged, 2 singular, 1 failed (marked)")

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
                         "rms_tracking_error (mm)\n1 diverged, 1 failed (red triangles at the "
                         "top); verdict: 0 pass, 6 fail")
        # Drawn, not left out: one triangle per run that did not complete, at the axes' top.
        triangles = [ln for ln in line.axes[0].lines if ln.get_marker() == "v"]
        self.assertEqual(len(triangles), 1)
        self.assertEqual(list(triangles[0].get_ydata()), [1.0, 1.0])
        heat = self.figure(edited, "rms_tracking_error", "controller.derivative_gain",
                           "controller.proportional_gain")
        self.assertIn("1 diverged, 1 failed (grey cells)", heat.axes[0].get_title())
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
        cls.puma = simulate(cls.folder, os.path.join(common.SOURCE_DIR, "configs", "puma",
                                                     "test2_table_contact.yaml"), "puma.h5", 0.2)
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

    def test_the_arm_is_drawn_at_the_first_and_last_sample_from_base_to_tip(self):
        import h5py
        import numpy
        ax = self.figure(self.ring, "path").axes[0]
        arms = [line for line in ax.get_lines() if line.get_label().startswith("arm at t = ")]
        self.assertEqual([line.get_label() for line in arms],
                         ["arm at t = 0 s", "arm at t = 0.4 s"])
        with h5py.File(self.ring, "r") as f:
            origins = f["arm/joint_origins"][()]
            tip = f["task/position"][()]
            theta_k = [0.45, 0.45]  # the paper arm's true lengths
        for line, row in zip(arms, (0, -1)):
            points = numpy.column_stack([line.get_xdata(), line.get_ydata()])
            expected = numpy.vstack([origins[row].reshape(2, 2), tip[row]])
            numpy.testing.assert_array_equal(points, expected)
            # The shoulder at the base, each link its length long.
            numpy.testing.assert_array_equal(points[0], [0.0, 0.0])
            lengths = numpy.linalg.norm(numpy.diff(points, axis=0), axis=1)
            numpy.testing.assert_allclose(lengths, theta_k, rtol=1e-12)

    def test_a_spatial_arm_is_drawn_in_every_projection_and_the_3d_view(self):
        import h5py
        import numpy
        figure = self.figure(self.puma, "path")
        with h5py.File(self.puma, "r") as f:
            origins = f["arm/joint_origins"][()]
            tip = f["task/position"][()]
        expected = numpy.vstack([origins[0].reshape(3, 3), tip[0]])  # base to tip at t = 0
        panels = {ax.get_label(): ax for ax in figure.axes}
        for name, (i, j) in (("x1-x2", (0, 1)), ("x1-x3", (0, 2)), ("x2-x3", (1, 2))):
            arm = [line for line in panels[name].get_lines()
                   if line.get_label() == "arm at t = 0 s"]
            self.assertEqual(len(arm), 1, name)
            numpy.testing.assert_array_equal(
                numpy.column_stack([arm[0].get_xdata(), arm[0].get_ydata()]),
                expected[:, [i, j]], err_msg=name)
        view = [line for line in panels["3-D view"].get_lines()
                if line.get_label().startswith("arm at t = ")]
        self.assertEqual(len(view), 2)
        x, y, z = view[0].get_data_3d()
        numpy.testing.assert_array_equal(numpy.column_stack([x, y, z]), expected)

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


SPATIAL_SIZES = {"n": 3, "m": 3, "r": 2, "p": 9}


def spatial_scenario(environment, path_type="lissajous3"):
    """The stored scenario of a 3-D run: the keys the figures read (the rest of a resolved
    scenario is not needed to draw it)."""
    return (f"arm:\n  model: serial\n  torque_limits: [100.0, 100.0, 50.0]\n"
            f"path:\n  type: {path_type}\ncontroller:\n  potential: pd\n"
            f"environment:\n{environment}")


def spatial_path(time):
    """A Lissajous curve in space (docs/arms.md, path::Lissajous3) and an end effector that
    converges to it: three columns of different shape, so that a swap of two shows."""
    center = (0.45, -0.15, 0.43)
    amplitude, frequency, phase = (0.08, 0.08, 0.06), (3.0, 2.0, 2.5), (0.0, 0.5, 1.0)
    desired = numpy.column_stack([c + a * numpy.sin(w * time + psi) for c, a, w, psi in
                                  zip(center, amplitude, frequency, phase)])
    x = desired + numpy.outer(numpy.exp(-3.0 * time), [0.02, -0.01, 0.015])
    return x, desired


def write_spatial(folder, name, environment, path_type="lissajous3", time=None, **data):
    time = numpy.linspace(0.0, 2.0, 401) if time is None else time
    x, desired = spatial_path(time)
    columns = {"task/position": x, "task/desired": desired}
    columns.update({key.replace("__", "/"): value for key, value in data.items()})
    return common.write_trace(os.path.join(folder, name),
                              spatial_scenario(environment, path_type), time, SPATIAL_SIZES,
                              columns, dynamic_units="N m s^2/rad ×6, N m ×3")


PLANE_UP = ("  type: plane\n  point: [0.45, -0.15, 0.5]\n  normal: [0.0, 0.0, 1.0]\n"
            "  stiffness: 5000.0\n  law: unilateral\n")
SPHERE = ("  type: sphere\n  center: [0.46, -0.14, 0.44]\n  radius: 0.12\n  free_side: inside\n"
          "  stiffness: 5000.0\n  law: unilateral\n")


class SpatialTraceFigures(FigureFiles, unittest.TestCase):
    """The figures of a trace whose task is 3-D (m = 3: a spatial arm's tip position), from
    traces written here in aic-sim's layout (common.write_trace): the path as three
    projections and a 3-D view with the plane or sphere where it can be drawn, and every other
    figure with its three task columns."""

    @classmethod
    def setUpClass(cls):
        from aic_tools import plot_compare, plot_trace
        cls.pt, cls.pc = plot_trace, plot_compare
        cls.folder = common.scratch("plot-spatial")
        cls.env = {"PATH": common.decoy_python_path(cls.folder)}
        cls.plane = write_spatial(cls.folder, "plane.h5", PLANE_UP)
        cls.sphere = write_spatial(cls.folder, "sphere.h5", SPHERE)

    def figure(self, path, name):
        from matplotlib import pyplot
        figure = self.pt.make_figure(self.pt.load(path), name)
        self.addCleanup(pyplot.close, figure)
        return figure

    def data(self, path):
        import h5py
        with h5py.File(path, "r") as f:
            return {name: f[name][()] for name in ("time", "task/position", "task/desired",
                                                   "error/impedance", "error/tracking",
                                                   "contact/force")}

    @staticmethod
    def panels(figure):
        return {ax.get_label(): ax for ax in figure.axes}

    @staticmethod
    def line(ax, label):
        found = [line for line in ax.get_lines() if line.get_label() == label]
        if len(found) != 1:
            raise AssertionError(f"{ax.get_label()}: {len(found)} lines labelled {label!r} "
                                 f"(lines: {[line.get_label() for line in ax.get_lines()]})")
        return found[0]

    def assert_line(self, ax, label, xs, ys):
        line = self.line(ax, label)
        numpy.testing.assert_array_equal(numpy.asarray(line.get_xdata(), dtype=float), xs)
        numpy.testing.assert_array_equal(numpy.asarray(line.get_ydata(), dtype=float), ys)

    def test_aic_plot_writes_every_figure_of_a_3d_trace(self):
        for trace in (self.plane, self.sphere):
            self.check_figures(trace, os.path.join(self.folder, os.path.basename(trace)[:-3]))
        # The path figure holds four panels and a legend row: larger than the planar one.
        width, height = png_size(os.path.join(self.folder, "plane", "path.png"))
        self.assertGreater(width, 1000)
        self.assertGreater(height, 1000)

    def test_the_three_projections_and_the_3d_view_hold_x_and_x_d(self):
        data = self.data(self.plane)
        x, desired = data["task/position"], data["task/desired"]
        for i in range(3):  # columns that differ, or a swap could not show
            for j in range(i + 1, 3):
                self.assertFalse(numpy.allclose(x[:, i] - x[:, i].mean(),
                                                x[:, j] - x[:, j].mean(), atol=1e-3))
        figure = self.figure(self.plane, "path")
        panels = self.panels(figure)
        self.assertEqual(sorted(panels), ["3-D view", "legend", "x1-x2", "x1-x3", "x2-x3"])
        for i, j in ((0, 1), (0, 2), (1, 2)):
            ax = panels[f"x{i + 1}-x{j + 1}"]
            self.assert_line(ax, "end effector $x$", x[:, i], x[:, j])
            self.assert_line(ax, "desired $x_d$", desired[:, i], desired[:, j])
            self.assert_line(ax, "$x(0)$", [x[0, i]], [x[0, j]])
            self.assertEqual(ax.get_xlabel(), f"$x_{{{i + 1}}}$ (m)")
            self.assertEqual(ax.get_ylabel(), f"$x_{{{j + 1}}}$ (m)")
            self.assertEqual(ax.get_aspect(), 1.0)  # equal
            self.assertGreater(self.line(ax, "desired $x_d$").get_zorder(),
                               self.line(ax, "end effector $x$").get_zorder())
        view = panels["3-D view"]
        self.assertEqual(view.name, "3d")
        drawn = {line.get_label(): line.get_data_3d() for line in view.get_lines()}
        for label, values in (("end effector $x$", x), ("desired $x_d$", desired)):
            for k in range(3):
                numpy.testing.assert_array_equal(drawn[label][k], values[:, k])
        spans = [high - low for low, high in (view.get_xlim(), view.get_ylim(),
                                              view.get_zlim())]
        self.assertAlmostEqual(min(spans), max(spans), places=12)  # equal aspect
        aspect = view.get_box_aspect()
        self.assertEqual(aspect[0], aspect[1])
        self.assertEqual(aspect[1], aspect[2])
        for k, (low, high) in enumerate((view.get_xlim(), view.get_ylim(), view.get_zlim())):
            self.assertLessEqual(low, min(x[:, k].min(), desired[:, k].min()))
            self.assertGreaterEqual(high, max(x[:, k].max(), desired[:, k].max()))
        legend = panels["legend"].get_legend()
        self.assertEqual([t.get_text() for t in legend.get_texts()],
                         ["desired $x_d$", "end effector $x$", "$x(0)$",
                          "plane surface (edge-on)", "beyond the plane"])
        self.assertEqual(figure._suptitle.get_text(),
                         "serial at a plane (k_e = 5000 N/m), lissajous3 path, pd potential\n"
                         "plane.h5")

    def test_a_sphere_is_its_outline_circle_in_every_projection(self):
        center, radius = numpy.array([0.46, -0.14, 0.44]), 0.12
        figure = self.figure(self.sphere, "path")
        panels = self.panels(figure)
        label = "sphere outline ($\\rho_e$ = 0.12 m, free space inside)"
        for i, j in ((0, 1), (0, 2), (1, 2)):
            ax = panels[f"x{i + 1}-x{j + 1}"]
            outline = self.line(ax, label)
            a = numpy.asarray(outline.get_xdata()) - center[i]
            b = numpy.asarray(outline.get_ydata()) - center[j]
            numpy.testing.assert_allclose(numpy.hypot(a, b), radius, rtol=0, atol=1e-12)
            # The whole circle, about its own centre in this projection.
            self.assertAlmostEqual(a.max(), radius, places=12)
            self.assertAlmostEqual(a.min(), -radius, places=12)
            self.assertAlmostEqual(b.max(), radius, places=9)
            self.assertAlmostEqual(b.min(), -radius, places=9)
            self.assertEqual(ax.get_title(), f"projection on $x_{{{i + 1}}}$–$x_{{{j + 1}}}$")
        view = panels["3-D view"]
        self.assertEqual([c.get_label() for c in view.collections],
                         ["sphere surface ($\\rho_e$ = 0.12 m, free space inside)"])
        for k, (low, high) in enumerate((view.get_xlim(), view.get_ylim(), view.get_zlim())):
            self.assertLessEqual(low, center[k] - radius)  # the whole ball is in the view
            self.assertGreaterEqual(high, center[k] + radius)
        outside = write_spatial(self.folder, "ball.h5", SPHERE.replace("inside", "outside"))
        figure = self.figure(outside, "path")
        self.line(self.panels(figure)["x1-x3"],
                  "sphere outline ($\\rho_e$ = 0.12 m, free space outside)")
        self.assertIn("serial outside a sphere (k_e = 5000 N/m)", figure._suptitle.get_text())

    def plane_panels(self, name, normal, point=(0.45, -0.15, 0.5)):
        environment = (f"  type: plane\n  point: {list(point)}\n  normal: {list(normal)}\n"
                       f"  stiffness: 5000.0\n  law: unilateral\n")
        return self.panels(self.figure(write_spatial(self.folder, name, environment), "path"))

    def assert_trace_line(self, ax, pair, normal, point):
        """The plane's line in the projection on `pair`: on the plane, and across the data."""
        line = self.line(ax, "plane surface (edge-on)")
        i, j = pair
        a, b = numpy.asarray(line.get_xdata()), numpy.asarray(line.get_ydata())
        n = numpy.asarray(normal, dtype=float) / numpy.linalg.norm(normal)
        numpy.testing.assert_allclose(n[i] * (a - point[i]) + n[j] * (b - point[j]), 0.0,
                                      atol=1e-12)
        x = self.data(self.plane)["task/position"]
        tangent = numpy.array([-n[j], n[i]])
        along = numpy.column_stack([a, b]) @ tangent
        shown = x[:, [i, j]] @ tangent
        self.assertLessEqual(along.min(), shown.min())
        self.assertGreaterEqual(along.max(), shown.max())

    def test_a_plane_is_drawn_where_it_is_seen_edge_on_and_said_to_be_left_out_elsewhere(self):
        point = (0.45, -0.15, 0.5)
        # Horizontal: its trace x3 = 0.5 in x1-x3 and x2-x3; x1-x2 looks along its normal.
        panels = self.plane_panels("up.h5", (0.0, 0.0, 1.0))
        for pair in ((0, 2), (1, 2)):
            ax = panels[f"x{pair[0] + 1}-x{pair[1] + 1}"]
            self.assert_trace_line(ax, pair, (0.0, 0.0, 1.0), point)
            numpy.testing.assert_array_equal(self.line(ax, "plane surface (edge-on)")
                                             .get_ydata(), [0.5, 0.5])
            self.assertNotIn("not drawn", ax.get_title())
        ax = panels["x1-x2"]
        self.assertEqual([line.get_label() for line in ax.get_lines()],
                         ["desired $x_d$", "end effector $x$", "$x(0)$"])
        self.assertEqual(len(ax.patches), 0)
        self.assertEqual(ax.get_title(), "projection on $x_{1}$–$x_{2}$\n"
                                         "(plane not drawn: parallel to this view)")
        # Tilted about x1: seen edge-on only along x1, in x2-x3.
        panels = self.plane_panels("tilted.h5", (0.0, 1.0, 1.0))
        self.assert_trace_line(panels["x2-x3"], (1, 2), (0.0, 1.0, 1.0), point)
        for name in ("x1-x2", "x1-x3"):
            self.assertNotIn("plane surface (edge-on)",
                             [line.get_label() for line in panels[name].get_lines()])
            self.assertTrue(panels[name].get_title().endswith(
                "(plane not drawn: oblique to this view)"), name)
        # The edge-on tolerance on the normal's component along the axis left out: 1e-9.
        for component, edge_on in ((0.9e-9, True), (1e-9, True), (1.1e-9, False)):
            panels = self.plane_panels(f"edge-{component:g}.h5", (component, 0.0, 1.0))
            labels = [line.get_label() for line in panels["x2-x3"].get_lines()]
            self.assertEqual("plane surface (edge-on)" in labels, edge_on, component)
            self.assertEqual(panels["x2-x3"].get_title().endswith(
                "(plane not drawn: oblique to this view)"), not edge_on, component)
            # x1-x3 leaves out x2, along which the normal has no component: always edge-on.
            self.assert_trace_line(panels["x1-x3"], (0, 2), (component, 0.0, 1.0), point)

    def test_the_plane_in_the_3d_view_is_its_cut_through_the_box(self):
        low, high = numpy.zeros(3), numpy.ones(3)
        for normal, point, corners in (((0.0, 0.0, 1.0), (0.3, 0.3, 0.25), 4),
                                       ((1.0, 1.0, 1.0), (0.5, 0.5, 0.5), 6),
                                       ((1.0, 1.0, 0.0), (0.5, 0.5, 0.0), 4),
                                       ((1.0, 1.0, 1.0), (0.0, 0.0, 1.0 / 3.0), 3)):
            n = numpy.asarray(normal) / numpy.linalg.norm(normal)
            polygon = self.pt._plane_in_box(numpy.asarray(point), n, low, high)
            self.assertEqual(polygon.shape, (corners, 3), normal)
            numpy.testing.assert_allclose((polygon - point) @ n, 0.0, atol=1e-12)
            self.assertTrue(numpy.all((polygon >= -1e-12) & (polygon <= 1 + 1e-12)))
            # In order around it: the edges do not cross, so the polygon's area is the cut's.
            area = 0.5 * numpy.linalg.norm(sum(numpy.cross(polygon[k], polygon[k - 1])
                                               for k in range(corners)))
            expected = {4: 1.0, 6: 0.75 * 3 ** 0.5, 3: 3 ** 0.5 / 18}[corners]
            if normal == (1.0, 1.0, 0.0):
                expected = 2 ** 0.5
            self.assertAlmostEqual(area, expected, places=12, msg=str(normal))
        # Just off the box: no cut.
        self.assertIsNone(self.pt._plane_in_box(numpy.array([0.0, 0.0, 1.0 + 1e-9]),
                                                numpy.array([0.0, 0.0, 1.0]), low, high))
        view = self.panels(self.figure(self.plane, "path"))["3-D view"]
        patches = [c for c in view.collections if c.get_label() == "plane surface"]
        self.assertEqual(len(patches), 1)
        far = write_spatial(self.folder, "far.h5", PLANE_UP.replace("0.5]", "3.0]"))
        view = self.panels(self.figure(far, "path"))["3-D view"]
        self.assertEqual(len(view.collections), 0)
        self.assertEqual(view.get_title(),
                         "3-D view\n(plane not drawn: it does not cross this box)")

    def test_errors_and_contact_force_draw_all_three_task_columns(self):
        data = self.data(self.plane)
        t = data["time"]
        figure = self.figure(self.plane, "errors")
        axes = [ax for ax in figure.axes if ax.get_label() != "steady state"]
        self.assertEqual(len(axes), 6)
        for i in range(3):
            for column, (name, symbol) in enumerate((("error/impedance", r"\tilde{\xi}"),
                                                     ("error/tracking", r"\tilde{x}"))):
                ax = axes[2 * i + column]
                self.assertEqual(ax.get_ylabel(), f"${symbol}_{{{i + 1}}}$ (m)")
                numpy.testing.assert_array_equal(ax.get_lines()[0].get_xdata(), t)
                numpy.testing.assert_array_equal(ax.get_lines()[0].get_ydata(),
                                                 data[name][:, i])
        ax = self.figure(self.plane, "contact_force").axes[0]
        force = data["contact/force"]
        for i in range(3):
            self.assert_line(ax, f"$f_{{e{i + 1}}}$", t, force[:, i])
        self.assert_line(ax, "$\\|f_e\\|$", t, numpy.linalg.norm(force, axis=1))
        self.assertEqual(ax.get_ylabel(), "contact force $f_e$ (N)")

    def test_compare_overlays_3d_traces_in_each_projection(self):
        other = write_spatial(self.folder, "other.h5", PLANE_UP,
                              task__position=spatial_path(numpy.linspace(0.0, 2.0, 401))[0]
                              + 0.005)
        drawn = self.pc.figures([self.plane, other], ["first", "second"])
        self.addCleanup(lambda: [self.pc.pyplot.close(f) for f in drawn.values()])
        panels = self.panels(drawn["path"])
        first, second = self.data(self.plane), self.data(other)
        for i, j in ((0, 1), (0, 2), (1, 2)):
            ax = panels[f"x{i + 1}-x{j + 1}"]
            for label, data in (("first", first), ("second", second)):
                self.assert_line(ax, label, data["task/position"][:, i],
                                 data["task/position"][:, j])
            self.assert_line(ax, "desired $x_d$", first["task/desired"][:, i],
                             first["task/desired"][:, j])
        self.assertEqual(len(panels["3-D view"].get_lines()), 3)
        self.assertEqual(len(drawn["errors"].axes), 6)
        out = os.path.join(self.folder, "compare")
        done = common.run([common.AIC_PLOT, "compare", self.plane, other, "-o", out],
                          env=self.env)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertGreater(png_size(os.path.join(out, "path.png"))[0], 1000)

    def test_a_setpoint_is_one_mark_in_each_view(self):
        time = numpy.linspace(0.0, 1.0, 101)
        target = numpy.tile([0.5, -0.2, 0.45], (time.size, 1))
        path = write_spatial(self.folder, "setpoint.h5", SPHERE, "setpoint3", time,
                             task__desired=target)
        panels = self.panels(self.figure(path, "path"))
        for i, j in ((0, 1), (0, 2), (1, 2)):
            self.assert_line(panels[f"x{i + 1}-x{j + 1}"], "desired $x_d$ (setpoint)",
                             [target[0, i]], [target[0, j]])
        mark = [line for line in panels["3-D view"].get_lines()
                if line.get_label() == "desired $x_d$ (setpoint)"][0]
        numpy.testing.assert_array_equal(numpy.ravel(mark.get_data_3d()), target[0])

    def test_other_task_dimensions(self):
        # m = 4: the six projections, no 3-D view; m = 1: x1 against time.
        time = numpy.linspace(0.0, 1.0, 51)
        sizes = {"n": 4, "m": 4, "r": 2, "p": 4}
        four = common.write_trace(os.path.join(self.folder, "four.h5"),
                                  "environment:\n  type: free\n", time, sizes)
        figure = self.figure(four, "path")
        self.assertEqual(sorted(self.panels(figure)),
                         sorted(["legend"] + [f"x{i}-x{j}" for i in range(1, 5)
                                              for j in range(i + 1, 5)]))
        x = self.data(four)["task/position"]
        self.assert_line(self.panels(figure)["x2-x4"], "end effector $x$", x[:, 1], x[:, 3])
        errors = self.figure(four, "errors").axes
        self.assertEqual(len(errors), 8)
        self.assertEqual(errors[7].get_ylabel(), "$\\tilde{x}_{4}$ (m)")
        numpy.testing.assert_array_equal(errors[7].get_lines()[0].get_ydata(),
                                         self.data(four)["error/tracking"][:, 3])
        one = common.write_trace(os.path.join(self.folder, "one.h5"),
                                 "environment:\n  type: plane\n  point: [0.2]\n  normal: [1]\n",
                                 time, {"n": 1, "m": 1, "r": 1, "p": 2})
        ax = self.figure(one, "path").axes[0]
        data = self.data(one)
        self.assert_line(ax, "end effector $x$", data["time"], data["task/position"][:, 0])
        self.assert_line(ax, "plane surface", [0.0, 1.0], [0.2, 0.2])
        self.check_figures(four, os.path.join(self.folder, "four"))
        self.check_figures(one, os.path.join(self.folder, "one"))

    def test_a_planar_trace_may_give_its_surface_as_a_plane_or_sphere(self):
        time = numpy.linspace(0.0, 1.0, 51)
        sizes = {"n": 2, "m": 2, "r": 2, "p": 5}
        planar = common.write_trace(
            os.path.join(self.folder, "planar-sphere.h5"),
            "environment:\n  type: sphere\n  center: [0.5, -0.4]\n  radius: 0.25\n", time, sizes)
        ax = self.figure(planar, "path").axes[0]
        outline = self.line(ax, "sphere outline ($\\rho_e$ = 0.25 m)")
        numpy.testing.assert_allclose(numpy.hypot(outline.get_xdata() - 0.5,
                                                  outline.get_ydata() + 0.4), 0.25, atol=1e-12)

    def test_bad_environment_keys_are_errors_naming_the_key_and_the_trace(self):
        cases = (
            ("  type: sphere\n  center: [0.4, 0.1]\n  radius: 0.1\n",
             "scenario environment.center of a sphere is not a list of 3 numbers (the trace "
             "has 3 task columns): [0.4, 0.1]"),
            ("  type: sphere\n  center: [0.4, 0.1, 0.3]\n  radius: 0.0\n",
             "scenario environment.radius of a sphere is not a number > 0: 0.0"),
            ("  type: sphere\n  center: [0.4, 0.1, 0.3]\n  radius: 0.1\n  free_side: both\n",
             "scenario environment.free_side of a sphere is 'both' (expected inside or "
             "outside)"),
            ("  type: plane\n  point: [0.4, 0.1, 0.3]\n  normal: [0, 0, 0]\n",
             "scenario environment.normal of a plane is zero"),
            ("  type: plane\n  point: [0.4, 0.1, 0.3]\n",
             "scenario environment.normal of a plane is not a list of 3 numbers (the trace "
             "has 3 task columns): None"),
            ("  type: ring\n  center: [0.4, 0.1]\n  radius: 0.1\n",
             "scenario environment.type is ring, a planar surface, but the trace has 3 task "
             "columns (in space: plane or sphere)"),
            ("  type: cylinder\n", "scenario environment.type 'cylinder' cannot be drawn in 3 "
             "task coordinates (expected free, plane or sphere)"),
        )
        for index, (environment, message) in enumerate(cases):
            trace = write_spatial(self.folder, f"bad{index}.h5", environment)
            done = common.run([common.AIC_PLOT, "trace", trace, "-o",
                               os.path.join(self.folder, "bad"), "--only", "path"],
                              env=self.env)
            self.assertEqual(done.returncode, 2, environment)
            self.assertEqual(done.stderr, f"aic-plot: error: {trace}: {message}\n")
        # Just above zero, the radius is accepted.
        trace = write_spatial(self.folder, "tiny.h5", SPHERE.replace("0.12", "1.0e-9"))
        self.line(self.panels(self.figure(trace, "path"))["x1-x2"],
                  "sphere outline ($\\rho_e$ = 1e-09 m, free space inside)")


def numpy_all_finite(values):
    import numpy
    return bool(numpy.all(numpy.isfinite(values)))


if __name__ == "__main__":
    unittest.main()
