"""The baseline controllers of configs/baselines/ (Γ = 0 holds the estimates), the metrics of
their side-by-side table, and scripts/run-baselines.sh end to end."""

import os
import unittest

import common

BASELINES = os.path.join(common.SOURCE_DIR, "configs", "baselines")
RUN_BASELINES = os.path.join(common.SCRIPTS_DIR, "run-baselines.sh")


def paper(test):
    return common.TEST1 if test == "test1" else common.TEST2


class FrozenEstimates(unittest.TestCase):
    """With Γ_d = 0 and Γ_k = 0 (the schema's rule: a zero gain freezes its estimate) every
    logged estimate is θ̂(0) exactly: the paper's for the nominal baseline, the true θ of the
    arm for the known-model one. Everything else is the paper's scenario."""

    @classmethod
    def setUpClass(cls):
        cls.folder = common.scratch("baselines-frozen")

    def run_baseline(self, name):
        trace = os.path.join(self.folder, f"{name}.h5")
        done = common.run([common.aic_sim(), os.path.join(BASELINES, f"{name}.yaml"), "-o",
                           trace, "--quiet", "--set", "simulation.duration=0.3"])
        self.assertEqual(done.returncode, 0, done.stderr)
        return trace

    def resolved(self, scenario):
        from aic_tools import yamlio
        done = common.run([common.aic_sim(), scenario, "--print-config"])
        self.assertEqual(done.returncode, 0, done.stderr)
        return yamlio.loads(done.stdout, scenario)

    def test_estimates_are_held_at_their_initial_values(self):
        import h5py
        import numpy
        for test in ("test1", "test2"):
            reference = self.resolved(paper(test))
            for kind in ("nominal_fixed", "known_model"):
                name = f"{test}_{kind}"
                baseline = self.resolved(os.path.join(BASELINES, f"{name}.yaml"))
                controller = baseline["controller"]
                self.assertEqual(controller["adaptation"]["dynamic_gain"], [0.0] * 5, name)
                self.assertEqual(controller["adaptation"]["kinematic_gain"], [0.0] * 2, name)
                if kind == "nominal_fixed":
                    expected = reference["controller"]["initial_estimates"]
                else:
                    expected = {"kinematic": baseline["arm"]["kinematic_parameters"],
                                "dynamic": baseline["arm"]["dynamic_parameters"]}
                self.assertEqual(controller["initial_estimates"], expected, name)
                # Apart from the adaptation and the estimates it is the paper's scenario.
                for section in ("arm", "environment", "path", "simulation", "output", "verdict"):
                    self.assertEqual(baseline[section], reference[section], f"{name} {section}")
                for key, value in reference["controller"].items():
                    if key not in ("adaptation", "initial_estimates"):
                        self.assertEqual(controller[key], value, f"{name} controller.{key}")
                with h5py.File(self.run_baseline(name), "r") as f:
                    kinematic = f["/estimate/kinematic"][()]
                    dynamic = f["/estimate/dynamic"][()]
                self.assertEqual(kinematic.shape[0], 301)
                numpy.testing.assert_array_equal(
                    kinematic, numpy.tile(expected["kinematic"], (kinematic.shape[0], 1)))
                numpy.testing.assert_array_equal(
                    dynamic, numpy.tile(expected["dynamic"], (dynamic.shape[0], 1)))


class TableMetrics(unittest.TestCase):
    def write_trace(self, path, time, force, environment="ring", inside=None):
        import h5py
        import numpy
        ring = "  center: [0.0, 0.0]\n  radius: 1.0\n" if environment == "ring" else ""
        with h5py.File(path, "w") as f:
            f.attrs["status"] = "completed"
            f.attrs["verdict"] = "fail"
            f.attrs["format_version"] = 3
            f.attrs["scenario"] = f"environment:\n  type: {environment}\n{ring}"
            f["/time"] = time
            f["/contact/force"] = force
            f["/contact/inside"] = (inside if inside is not None
                                    else numpy.zeros(time.size)).astype(numpy.float64)
            f["/error/impedance"] = numpy.column_stack([time * 1e-3, numpy.zeros_like(time)])
            f["/control/torque"] = numpy.column_stack([numpy.sin(time) * 150.0, -time])
            f["/control/torque_command"] = numpy.column_stack([time * 1000.0, -time])
            f["/summary/rms_impedance_error_last_quarter"] = 0.00125
            f["/summary/rms_tracking_error_last_quarter"] = 0.0105
            f["/summary/saturation_fraction"] = 0.002

    def test_contact_counts_the_samples_from_2_s_on_and_peaks_are_per_joint(self):
        import numpy
        from aic_tools import metrics
        folder = common.scratch("baselines-metrics")
        time = numpy.linspace(0.0, 4.0, 9)  # 0, 0.5, ..., 4: t = 2 s is sample 4
        # Contact is the trace's /contact/inside (penetration δ > 0, written by aic-sim by the
        # rule of the C++ summary), whatever the force says: a force off the surface (the
        # bilateral law) or none inside it (the unilateral law's damper) does not change it.
        inside = numpy.array([0, 0, 0, 1, 1, 0, 0, 0, 1])
        force = numpy.zeros((9, 2))
        force[4, 0] = 0.0   # at exactly 2 s, inside: counted
        force[3, 1] = 5.0   # at 1.5 s, inside: before 2 s, not counted
        force[5, 0] = 3.0   # on the surface (δ = 0), a force: not counted
        force[6, 0] = -1.0  # short of it, a bilateral force: not counted
        force[8, 1] = 0.0   # at 4 s, inside with no force: counted
        trace = os.path.join(folder, "ring.h5")
        self.write_trace(trace, time, force, inside=inside)
        values = metrics.trace_metrics(trace)
        self.assertAlmostEqual(values["contact_after_2s"], 100.0 * 2 / 5)
        self.assertAlmostEqual(values["rms_xi_last_quarter_mm"], 1.25)
        self.assertAlmostEqual(values["rms_x_last_quarter_mm"], 10.5)
        self.assertAlmostEqual(values["saturation"], 0.2)
        self.assertEqual(values["peak_command"], [4000.0, 4.0])
        self.assertAlmostEqual(values["peak_torque"][0], 150.0 * numpy.sin(1.5), places=1)
        self.assertEqual(values["status"], "completed")
        self.assertEqual(values["verdict"], "fail")
        self.assertAlmostEqual(values["max_xi_transient_mm"], 2.0)  # at t = 2 s, included
        self.assertAlmostEqual(values["max_xi_after_2s_mm"], 4.0)
        tail = time >= 2.0
        self.assertAlmostEqual(values["rms_torque_after_2s"][1],
                               float(numpy.sqrt(numpy.mean(time[tail] ** 2))))
        free = os.path.join(folder, "free.h5")
        self.write_trace(free, time, numpy.zeros((9, 2)), environment="free")
        self.assertEqual(metrics.trace_metrics(free)["contact_after_2s"], "free space")
        table = metrics.markdown_table([("a", values)])
        self.assertIn("| a | 1.25 | 10.5 | 40 | 149.6, 4 | 4000, 4 | 0.2 | 2 | 4 | ", table)


class RunBaselines(unittest.TestCase):
    def test_script_writes_the_table_and_the_overlays(self):
        folder = common.scratch("baselines-run")
        out = os.path.join(folder, "out")
        done = common.run([RUN_BASELINES, out], env={"AIC_SIM": common.aic_sim(),
                                                     "PATH": common.decoy_python_path(folder)},
                          timeout=600)
        self.assertEqual(done.returncode, 0, done.stderr)
        table = common.read_text(os.path.join(out, "baselines.md"))
        rows = [line for line in table.splitlines() if line.startswith("| ") and
                not line.startswith("| controller")]
        self.assertEqual(len(rows), 6, table)
        # Each run's verdict, its config's (the paper tests'): the adaptive and the known-model
        # controllers pass, the nominal model fails (RMS ξ̃ 21.6 and 7.5 mm).
        self.assertEqual([row.rstrip().rsplit("|", 3)[1:3] for row in rows],
                         [[" completed ", " pass "], [" completed ", " fail "],
                          [" completed ", " pass "]] * 2, table)
        # What the README says adaptation buys: a smaller RMS ξ̃ over the last quarter than
        # the fixed nominal model, in both tests.
        for first in (0, 3):
            adaptive, nominal = (float(rows[first + i].split("|")[2]) for i in (0, 1))
            self.assertLess(adaptive, nominal / 5, table)
        figures = sorted(os.listdir(os.path.join(out, "figures")))
        self.assertEqual(len(figures), 12, figures)
        self.assertIn("test2_baselines_errors.png", figures)


if __name__ == "__main__":
    unittest.main()
