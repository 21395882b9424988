"""Local sweeps with the real aic-sim: a 2x2 grid, resuming, a diverging point, Ctrl-C."""

import glob
import json
import math
import os
import re
import signal
import subprocess
import time
import unittest

import common
from aic_tools import yamlio

KP, KD = "controller.proportional_gain", "controller.derivative_gain"


def grid_sweep(folder, kd_values=(1500.0, 2500.0), duration=0.5):
    return common.write(os.path.join(folder, "grid.yaml"), f"""\
base: {common.TEST1}
set:
  simulation.duration: {duration}
parameters:
  {KP}: {{values: [10000.0, 15000.0], broadcast: 2}}
  {KD}: {{values: {yamlio.flow(list(kd_values))}, broadcast: true}}
""")


def mtimes(out):
    return {os.path.relpath(p, out): os.stat(p).st_mtime_ns
            for p in glob.glob(os.path.join(out, "runs", "*", "trace.h5"))}


def leftovers(out):
    return [p for p in glob.glob(os.path.join(out, "**", "*.tmp*"), recursive=True)]


def assert_collect_reads_the_same_table(test, out):
    """The table of `run` takes the metrics from the runs' result.json; `collect` reads them from
    the traces: both give the same file, byte for byte (every digit, NaN cells, integer counts,
    column order)."""
    path = os.path.join(out, "results.csv")
    with open(path, encoding="utf-8") as stream:
        from_results = stream.read()
    collect = common.run([common.AIC_SWEEP, "collect", out, "-q"])
    with open(path, encoding="utf-8") as stream:
        from_traces = stream.read()
    test.assertEqual(from_traces, from_results)
    return collect


def assert_final_runs_are_not_rerun(test, sweep_file, out):
    """A table from the traces like the sweep's, then a rerun that repeats no run: completed,
    diverged and singular are final outcomes (the exit code stays 1: not every run completed)."""
    test.assertEqual(assert_collect_reads_the_same_table(test, out).returncode, 1)
    before = mtimes(out)
    again = common.run([common.AIC_SWEEP, "run", sweep_file, "-o", out],
                       env={"AIC_SIM": common.aic_sim()})
    test.assertEqual(again.returncode, 1, again.stderr)
    test.assertEqual(mtimes(out), before)
    return again


class LocalGridAndResume(unittest.TestCase):
    """A 2x2 K_P x K_D sweep of Test 1 gives four completed rows; a rerun runs nothing."""

    @classmethod
    def setUpClass(cls):
        cls.folder = common.scratch("grid")
        cls.out = os.path.join(cls.folder, "out")
        cls.env = {"AIC_SIM": common.aic_sim(), "PATH": common.decoy_python_path(cls.folder)}

    def sweep(self, sweep_file, *extra):
        return common.run([common.AIC_SWEEP, "run", sweep_file, "-o", self.out, "-j", "2",
                           *extra], env=self.env)

    def test_grid_rows_then_resume_and_growth(self):
        sweep_file = grid_sweep(self.folder)
        first = self.sweep(sweep_file)
        self.assertEqual(first.returncode, 0, first.stderr)
        header, rows = common.read_table(os.path.join(self.out, "results.csv"))
        self.assertEqual(header[:4], ["run", "run_dir", KP, KD])
        for column in ("status", "exit_code", "rms_tracking_error",
                       "rms_impedance_error_last_quarter", "final_kinematic_estimate[0]",
                       "final_kinematic_estimate[1]", "wall_time"):
            self.assertIn(column, header)
        self.assertEqual([(float(r[KP]), float(r[KD])) for r in rows],
                         [(1e4, 1500.0), (1e4, 2500.0), (1.5e4, 1500.0), (1.5e4, 2500.0)])
        self.assertEqual([r["status"] for r in rows], ["completed"] * 4)
        self.assertEqual([r["exit_code"] for r in rows], ["0"] * 4)

        import h5py
        for row in rows:
            folder = os.path.join(self.out, row["run_dir"])
            self.assertRegex(os.path.basename(folder), r"^\d{4}-[0-9a-f]{10}$")
            scenario = yamlio.load_file(os.path.join(folder, "scenario.yaml"))
            self.assertEqual(scenario["controller"]["proportional_gain"], [float(row[KP])] * 2)
            self.assertEqual(scenario["controller"]["derivative_gain"], [float(row[KD])] * 2)
            self.assertEqual(scenario["simulation"]["duration"], 0.5)
            with h5py.File(os.path.join(folder, "trace.h5"), "r") as trace:
                self.assertEqual(trace.attrs["status"], "completed")
                stored = trace["summary/rms_tracking_error"][()]
                estimate = trace["summary/final_kinematic_estimate"][()]
            self.assertEqual(float(row["rms_tracking_error"]), float(stored))
            self.assertEqual(float(row["final_kinematic_estimate[1]"]), float(estimate[1]))
            self.assertTrue(math.isfinite(float(row["rms_tracking_error"])))
            self.assertTrue(os.path.getsize(os.path.join(folder, "log.txt")) > 0)
            # Test 1 is in free space: no force range (NaN in the trace), an empty cell here;
            # the step count is an integer (0.5 s at h = 1e-4 s).
            self.assertEqual(row["min_contact_force"], "")
            self.assertEqual(row["max_contact_force"], "")
            self.assertEqual(row["steps"], "5000")
            with open(os.path.join(folder, "result.json"), encoding="utf-8") as stream:
                summary = json.load(stream)["summary"]
            self.assertEqual(summary["rms_tracking_error"], float(stored))
            self.assertEqual(summary["final_kinematic_estimate"], list(estimate))
            self.assertIsNone(summary["min_contact_force"])  # NaN in the trace
        # A stiffer K_D lowers the tracking error of this short run at both K_P.
        self.assertNotEqual(rows[0]["rms_tracking_error"], rows[1]["rms_tracking_error"])
        self.assertEqual(assert_collect_reads_the_same_table(self, self.out).returncode, 0)

        before = mtimes(self.out)
        time.sleep(0.05)
        again = self.sweep(sweep_file)
        self.assertEqual(again.returncode, 0, again.stderr)
        self.assertIn("4 of 4 runs already have a result for the same scenario", again.stderr)
        self.assertEqual(mtimes(self.out), before, "resume must not rerun completed runs")
        self.assertEqual(common.read_table(os.path.join(self.out, "results.csv"))[1], rows)

        # A result recorded by a build of another source revision is run again, alone.
        recorded = glob.glob(os.path.join(self.out, "runs", "0001-*", "result.json"))[0]
        with open(recorded, encoding="utf-8") as stream:
            result = json.load(stream)
        self.assertTrue(result["source_revision"])
        result["source_revision"] = "0123456789ab"
        with open(recorded, "w", encoding="utf-8") as stream:
            json.dump(result, stream)
        rebuilt = self.sweep(sweep_file)
        self.assertEqual(rebuilt.returncode, 0, rebuilt.stderr)
        self.assertIn("3 of 4 runs already have a result for the same scenario", rebuilt.stderr)
        self.assertIn("1 runs have a result of another build", rebuilt.stderr)
        with open(recorded, encoding="utf-8") as stream:
            self.assertNotEqual(json.load(stream)["source_revision"], "0123456789ab")
        rerun = mtimes(self.out)
        self.assertEqual(sum(rerun[k] != before[k] for k in before), 1)
        before = rerun

        # Growing the grid runs only the new points, although the old ones change index.
        grown = self.sweep(grid_sweep(self.folder, kd_values=(1500.0, 2000.0, 2500.0)))
        self.assertEqual(grown.returncode, 0, grown.stderr)
        _, grown_rows = common.read_table(os.path.join(self.out, "results.csv"))
        self.assertEqual(len(grown_rows), 6)
        after = mtimes(self.out)
        kept = {r["run_dir"]: r for r in grown_rows if float(r[KD]) != 2000.0}
        old_by_values = {(r[KP], r[KD]): r for r in rows}
        for row in kept.values():
            old = old_by_values[(row[KP], row[KD])]
            self.assertEqual(row["rms_tracking_error"], old["rms_tracking_error"])
            self.assertEqual(after[os.path.join(row["run_dir"], "trace.h5")],
                             before[os.path.join(old["run_dir"], "trace.h5")])
        self.assertEqual(len(after), 6)
        self.assertEqual(leftovers(self.out), [])

    def test_dry_run_lists_runs_and_writes_nothing(self):
        out = os.path.join(self.folder, "dry")
        done = common.run([common.AIC_SWEEP, "run", grid_sweep(self.folder), "-o", out,
                           "--dry-run"], env=self.env)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertIn("4 runs (product of controller.proportional_gain, "
                      "controller.derivative_gain)", done.stdout)
        self.assertIn(f"   3  {KP}=[15000.0, 15000.0]  {KD}=[2500.0, 2500.0]", done.stdout)
        self.assertIn("all 4 runs accepted by aic-sim", done.stdout)
        self.assertFalse(os.path.exists(out))

    def test_dry_run_checks_every_point_with_aic_sim(self):
        # A swept value the base accepts in form but aic-sim rejects (K_D must be > 0).
        out = os.path.join(self.folder, "dry-bad")
        done = common.run([common.AIC_SWEEP, "run", grid_sweep(self.folder, (1500.0, -1.0)),
                           "-o", out, "--dry-run"], env=self.env)
        self.assertEqual(done.returncode, 2, done.stdout + done.stderr)
        lines = done.stdout.splitlines()
        row = lines.index(f"   1  {KP}=[10000.0, 10000.0]  {KD}=[-1.0, -1.0]")
        self.assertEqual(lines[row + 1], "      rejected: aic-sim: invalid scenario:")
        self.assertEqual(lines[row + 2], f"        --set {KD}=[-1.0, -1.0]: {KD}[0]: must be > 0, "
                                         f"got -1")
        self.assertIn("2 of 4 runs rejected by aic-sim (they would be config errors)",
                      done.stdout)
        self.assertFalse(os.path.exists(out))

    def test_unknown_scenario_key_is_an_error_before_any_run(self):
        bad = common.write(os.path.join(self.folder, "bad.yaml"),
                           f"base: {common.TEST1}\nparameters:\n  controller.proportional_gian:"
                           f" [1.0]\n")
        out = os.path.join(self.folder, "bad-out")
        done = common.run([common.AIC_SWEEP, "run", bad, "-o", out], env=self.env)
        self.assertEqual(done.returncode, 2)
        self.assertIn("parameters.controller.proportional_gian: not a key of the scenario "
                      "(did you mean 'controller.proportional_gain'?); aic-sim --print-schema "
                      "lists every key", done.stderr)
        self.assertFalse(os.path.exists(os.path.join(out, "results.csv")))


class KeysTheBaseLeavesOut(unittest.TestCase):
    """A key of the scenario schema that the base leaves out (T_s of the continuous Test 1) is
    swept and set like any other; aic-sim's loader judges each point. A key the schema does not
    have, or a whole section, is refused before anything runs."""

    @classmethod
    def setUpClass(cls):
        cls.folder = common.scratch("schema-keys")
        cls.env = {"AIC_SIM": common.aic_sim()}

    def sweep(self, *arguments, out="out"):
        return common.run([common.AIC_SWEEP, "run", "--base", common.TEST1,
                           "--set", "simulation.duration=0.05", *arguments,
                           "-o", os.path.join(self.folder, out)], env=self.env)

    def test_absent_schema_key_is_swept_and_runs(self):
        done = self.sweep("--param", "controller.sample_period=[0.001, 0.002]")
        self.assertEqual(done.returncode, 0, done.stderr)
        _, rows = common.read_table(os.path.join(self.folder, "out", "results.csv"))
        self.assertEqual([(r["controller.sample_period"], r["status"]) for r in rows],
                         [("0.001", "completed"), ("0.002", "completed")])
        for row in rows:
            scenario = yamlio.load_file(os.path.join(self.folder, "out", row["run_dir"],
                                                     "scenario.yaml"))
            self.assertEqual(scenario["controller"]["sample_period"],
                             float(row["controller.sample_period"]))

    def test_absent_schema_key_is_set_beside_a_swept_one(self):
        done = self.sweep("--set", "controller.sample_period=0.001",
                          "--param", "controller.sample_delay=[0, 1]", "--dry-run")
        self.assertEqual(done.returncode, 0, done.stdout + done.stderr)
        self.assertIn("all 2 runs accepted by aic-sim", done.stdout)

    def test_key_outside_the_schema_is_refused_with_the_nearest(self):
        done = self.sweep("--param", "controller.sample_perod=[0.001]", "--dry-run")
        self.assertEqual(done.returncode, 2)
        self.assertIn("parameters.controller.sample_perod: not a key of the scenario (did you "
                      "mean 'controller.sample_period'?); aic-sim --print-schema lists every "
                      "key", done.stderr)

    def test_section_is_refused_whether_or_not_the_base_has_it(self):
        for section in ("controller.robust_adaptation", "controller.impedance"):
            done = self.sweep("--param", f"{section}=[1.0]", "--dry-run")
            self.assertEqual(done.returncode, 2)
            self.assertIn(f"parameters.{section}: is a whole section of the scenario, not a "
                          f"value", done.stderr)

    def test_broadcast_true_of_an_absent_key_asks_for_the_length(self):
        done = self.sweep("--param", "controller.robust_adaptation.dead_zone="
                          "{values: [0.1], broadcast: true}", "--dry-run")
        self.assertEqual(done.returncode, 2)
        self.assertIn("parameters.controller.robust_adaptation.dead_zone.broadcast: true takes "
                      "the length of the key's value in the base scenario, but", done.stderr)
        self.assertIn("leaves it out: give the length (broadcast: N)", done.stderr)

    def test_physical_section_on_a_base_parameter_arm_gets_the_loader_message(self):
        done = self.sweep("--param", "arm.physical.payload.mass=[0.1, 0.2]", "--dry-run")
        self.assertEqual(done.returncode, 2, done.stdout + done.stderr)
        lines = done.stdout.splitlines()
        first = lines.index("   0  arm.physical.payload.mass=0.1")
        self.assertEqual(lines[first + 1], "      rejected: aic-sim: invalid scenario:")
        point = lines[first + 2:lines.index("   1  arm.physical.payload.mass=0.2")]
        self.assertIn(f"        {common.TEST1}:5:25: arm.kinematic_parameters: not allowed "
                      f"together with arm.physical (give the base parameters or the physical "
                      f"description, not both)", point)
        self.assertIn("2 of 2 runs rejected by aic-sim (they would be config errors)",
                      done.stdout)


class RejectedPoint(unittest.TestCase):
    """A point whose scenario aic-sim rejects (K_D must be > 0) is recorded by aic-batch as a
    config_error, in the result.json shape of every other point (its source revision
    included, no summary); the others run; a rerun records it again only for another build."""

    def test_rejected_point_is_recorded_by_aic_batch_and_not_again(self):
        folder = common.scratch("rejected")
        out = os.path.join(folder, "out")
        sweep_file = grid_sweep(folder, kd_values=(1500.0, -1.0), duration=0.2)
        done = common.run([common.AIC_SWEEP, "run", sweep_file, "-o", out, "-j", "2"],
                          env={"AIC_SIM": common.aic_sim()})
        self.assertEqual(done.returncode, 1, done.stderr)
        self.assertIn("aic-sim rejects the scenario of 2 runs (config_error)", done.stderr)
        _, rows = common.read_table(os.path.join(out, "results.csv"))
        self.assertEqual([r["status"] for r in rows], ["completed", "config_error"] * 2)
        self.assertEqual([r["exit_code"] for r in rows], ["0", "2"] * 2)
        self.assertRegex(rows[1]["status_message"],
                         rf"^--set {KD}=\[-1.0, -1.0\]: {KD}\[[01]\]: must be > 0, got -1$")
        self.assertEqual(rows[1]["rms_tracking_error"], "")

        def result(row):
            with open(os.path.join(out, row["run_dir"], "result.json"), encoding="utf-8") as f:
                return json.load(f)
        completed, rejected = result(rows[0]), result(rows[1])
        # No trace, so neither a summary nor a verdict (the completed run has Test 1's).
        self.assertEqual(set(rejected), set(completed) - {"summary", "verdict", "criteria"})
        self.assertEqual(rejected["source_revision"], completed["source_revision"])
        self.assertTrue(rejected["source_revision"])
        log = common.read_text(os.path.join(out, rows[1]["run_dir"], "log.txt"))
        self.assertIn("run by aic-batch", log)
        self.assertIn("must be > 0, got -1", log)
        self.assertEqual(leftovers(out), [])

        recorded = os.path.join(out, rows[1]["run_dir"], "result.json")
        before = os.stat(recorded).st_mtime_ns
        assert_final_runs_are_not_rerun(self, sweep_file, out)
        self.assertEqual(os.stat(recorded).st_mtime_ns, before)
        # A config_error of another build is recorded again, by this one.
        rejected["source_revision"] = "0123456789ab"
        with open(recorded, "w", encoding="utf-8") as stream:
            json.dump(rejected, stream)
        again = common.run([common.AIC_SWEEP, "run", sweep_file, "-o", out, "-q"],
                           env={"AIC_SIM": common.aic_sim()})
        self.assertEqual(again.returncode, 1, again.stderr)
        self.assertEqual(result(rows[1])["source_revision"], completed["source_revision"])


class SingularPoint(unittest.TestCase):
    """A point whose exact-acceleration loop becomes singular (a huge Γ_d1) is recorded as
    singular, counted apart in the progress line, and final: a rerun does not repeat it."""

    def test_singular_run_is_recorded_counted_and_final(self):
        folder = common.scratch("singular")
        out = os.path.join(folder, "out")
        ideal = os.path.join(common.SOURCE_DIR, "configs", "paper", "test1_ideal.yaml")
        sweep_file = common.write(os.path.join(folder, "singular.yaml"), f"""\
base: {ideal}
set:
  simulation.duration: 1.0
  output.content: summary
parameters:
  controller.adaptation.dynamic_gain:
    values: [[2.0, 0.00007, 0.008, 2.0, 0.015], [1000000.0, 0.007, 0.8, 200.0, 1.5]]
""")
        done = common.run([common.AIC_SWEEP, "run", sweep_file, "-o", out, "-j", "2"],
                          env={"AIC_SIM": common.aic_sim()})
        self.assertEqual(done.returncode, 1, done.stderr)  # finished, not every run completed
        _, rows = common.read_table(os.path.join(out, "results.csv"))
        self.assertEqual([r["status"] for r in rows], ["completed", "singular"])
        self.assertEqual(rows[1]["exit_code"], "1")
        self.assertIn("of the exact-acceleration loop is singular at t = 0.0029",
                      rows[1]["status_message"])
        self.assertIn("aic-sweep: 2/2 done, 0 diverged, 1 singular, 0 failed, 0 running, 0 left",
                      done.stderr)
        again = assert_final_runs_are_not_rerun(self, sweep_file, out)
        self.assertIn("aic-sweep: 2/2 done, 0 diverged, 1 singular, 0 failed, 0 running, 0 left",
                      again.stderr.splitlines())


class DivergingPoint(unittest.TestCase):
    """An absurd gain without torque saturation diverges; the sweep records it and goes on."""

    def test_diverged_run_is_recorded_and_others_complete(self):
        folder = common.scratch("diverge")
        out = os.path.join(folder, "out")
        sweep_file = common.write(os.path.join(folder, "diverge.yaml"), f"""\
base: {common.TEST1}
set:
  simulation.duration: 0.5
  arm.saturate_torque: false
parameters:
  {KP}: {{values: [10000.0, 1.0e12, 15000.0], broadcast: 2}}
""")
        done = common.run([common.AIC_SWEEP, "run", sweep_file, "-o", out, "-j", "2"],
                          env={"AIC_SIM": common.aic_sim()})
        self.assertEqual(done.returncode, 1, done.stderr)  # finished, not every run completed
        _, rows = common.read_table(os.path.join(out, "results.csv"))
        self.assertEqual([r["status"] for r in rows], ["completed", "diverged", "completed"])
        self.assertEqual([r["exit_code"] for r in rows], ["0", "1", "0"])
        self.assertNotEqual(rows[1]["status_message"], "")
        # The run is named with the swept value that made it diverge.
        self.assertRegex(done.stderr, r"aic-sweep: run 0001-[0-9a-f]{10} "
                                      rf"\({re.escape(KP)}=1000000000000\.0\): diverged: ")
        # The progress line counts the diverged run apart from failures.
        self.assertIn("aic-sweep: 3/3 done, 1 diverged, 0 failed, 0 running, 0 left",
                      done.stderr)
        # Diverged is a final outcome: a rerun does not repeat it, and its progress line counts
        # the runs it did not repeat by their outcome.
        again = assert_final_runs_are_not_rerun(self, sweep_file, out)
        self.assertEqual(again.stderr.splitlines(), [
            "aic-sweep: 3 of 3 runs already have a result for the same scenario; not running "
            "them again",
            "aic-sweep: 3/3 done, 1 diverged, 0 failed, 0 running, 0 left",
            f"aic-sweep: {out}/results.csv: 2 completed, 1 diverged; verdict: 1 pass, 2 fail"])


class Interrupt(unittest.TestCase):
    """Ctrl-C stops the runs, writes a complete table, leaves no temporary files; a rerun
    finishes the sweep without repeating the finished run."""

    def test_sigint_then_resume(self):
        # One run at a time (--no-lockstep): the first run finishes before the second starts.
        # test_sigint_while_a_lockstep_group_runs_then_resume is the grouped schedule.
        folder = common.scratch("interrupt")
        out = os.path.join(folder, "out")
        duration = interrupt_duration()
        sweep_file = common.write(os.path.join(folder, "long.yaml"), f"""\
base: {common.TEST1}
set:
  simulation.duration: {duration}
  output.decimation: 1000
parameters:
  {KD}: {{values: [1500.0, 2000.0, 2500.0], broadcast: 2}}
""")
        env = dict(os.environ, AIC_SIM=common.aic_sim())
        process = subprocess.Popen([common.AIC_SWEEP, "run", sweep_file, "-o", out, "-j", "1",
                                    "--no-lockstep"],
                                   env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                   stderr=subprocess.PIPE, text=True)
        first_result = os.path.join(out, "runs", "0000-*", "result.json")
        deadline = time.monotonic() + 120
        while not glob.glob(first_result) and time.monotonic() < deadline:
            time.sleep(0.05)
        self.assertTrue(glob.glob(first_result), "the first run did not finish in 120 s")
        time.sleep(0.3)  # the second run is under way
        process.send_signal(signal.SIGINT)
        _, stderr = process.communicate(timeout=60)
        self.assertEqual(process.returncode, 130, stderr)
        self.assertIn("interrupted; run the same command again", stderr)
        _, rows = common.read_table(os.path.join(out, "results.csv"))
        self.assertEqual(len(rows), 3)
        self.assertEqual(rows[0]["status"], "completed")
        self.assertEqual(rows[1]["status"], "interrupted")
        self.assertEqual(rows[2]["status"], "not_run")
        self.assertEqual(leftovers(out), [])
        before = mtimes(out)
        finished = os.path.join(rows[0]["run_dir"], "trace.h5")

        again = common.run([common.AIC_SWEEP, "run", sweep_file, "-o", out, "-j", "2"],
                           env={"AIC_SIM": common.aic_sim()})
        self.assertEqual(again.returncode, 0, again.stderr)
        _, rows = common.read_table(os.path.join(out, "results.csv"))
        self.assertEqual([r["status"] for r in rows], ["completed"] * 3)
        self.assertEqual(mtimes(out)[finished], before[finished])

    def test_sigint_while_a_lockstep_group_runs_then_resume(self):
        """Nine runs of one family on one thread: the first lockstep group (as many as the
        engine's lanes: 2, 4 or 8) starts and ends together. Ctrl-C while it runs: every run of the
        group is interrupted at the same step, the others are not_run, the table is complete;
        the same command then finishes the sweep."""
        folder = common.scratch("interrupt-lockstep")
        out = os.path.join(folder, "out")
        # About 0.6 s a run alone: the group takes that once or more for each of its runs.
        duration = round(interrupt_duration() / 5, 1)
        sweep_file = common.write(os.path.join(folder, "family.yaml"), f"""\
base: {common.TEST1}
set:
  simulation.duration: {duration}
  output.decimation: 1000
parameters:
  {KD}: {{values: [1500.0, 1600.0, 1700.0, 1800.0, 1900.0, 2000.0, 2100.0, 2200.0, 2300.0],
          broadcast: 2}}
""")
        command = [common.AIC_SWEEP, "run", sweep_file, "-o", out, "-j", "1"]
        env = dict(os.environ, AIC_SIM=common.aic_sim())
        process = subprocess.Popen(command, env=env, stdin=subprocess.DEVNULL,
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        logs = os.path.join(out, "runs", "*", "log.txt")  # a group's as it starts
        deadline = time.monotonic() + 120
        while not glob.glob(logs) and time.monotonic() < deadline:
            time.sleep(0.02)
        self.assertTrue(glob.glob(logs), "no run started in 120 s")
        time.sleep(0.3)  # the group is under way
        process.send_signal(signal.SIGINT)
        _, stderr = process.communicate(timeout=60)
        self.assertEqual(process.returncode, 130, stderr)
        self.assertIn("interrupted; run the same command again", stderr)
        _, rows = common.read_table(os.path.join(out, "results.csv"))
        self.assertEqual(len(rows), 9)
        started = [os.path.exists(os.path.join(out, r["run_dir"], "log.txt")) for r in rows]
        group = started.count(True)
        self.assertEqual(started, [True] * group + [False] * (9 - group))
        self.assertGreaterEqual(group, 2, "the runs did not start as a group")
        self.assertLess(group, 9, "no run was left for after the group")
        statuses = [r["status"] for r in rows]
        self.assertEqual(statuses, ["interrupted"] * group + ["not_run"] * (9 - group))
        # Stepped together, stopped together: "interrupted at t = ..." is one time for all.
        self.assertEqual(len({r["status_message"] for r in rows[:group]}), 1, rows[:group])
        self.assertRegex(rows[0]["status_message"], r"^interrupted at t = ")
        self.assertEqual(leftovers(out), [])

        again = common.run(command, env={"AIC_SIM": common.aic_sim()})
        self.assertEqual(again.returncode, 0, again.stderr)
        _, rows = common.read_table(os.path.join(out, "results.csv"))
        self.assertEqual([r["status"] for r in rows], ["completed"] * 9)
        self.assertEqual(leftovers(out), [])


def interrupt_duration():
    """A simulated duration that takes about 3 s of wall time with this aic-sim build (a
    sanitizer build is many times slower than a release build)."""
    if os.environ.get("AIC_TEST_INTERRUPT_DURATION"):
        return float(os.environ["AIC_TEST_INTERRUPT_DURATION"])
    folder = common.scratch("calibrate")
    started = time.monotonic()
    done = common.run([common.aic_sim(), common.TEST1, "-o", os.path.join(folder, "c.h5"),
                       "--quiet", "--set", "simulation.duration=10.0",
                       "--set", "output.decimation=1000"])
    elapsed = time.monotonic() - started
    if done.returncode != 0:
        raise RuntimeError(f"aic-sim failed on Test 1: {done.stderr}")
    return round(min(5000.0, max(2.0, 3.0 * 10.0 / elapsed)), 1)


if __name__ == "__main__":
    unittest.main()
