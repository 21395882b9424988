"""The Slurm path on a one-node local cluster: the table equals the local table of the sweep.

Starts the cluster with scripts/slurm/start-local-slurm.sh (and stops it afterwards if it was
not running before). Exits with code 77 (CTest: skipped) only when the Slurm binaries are absent.
"""

import os
import shutil
import sys
import unittest

import common

START = os.path.join(common.SCRIPTS_DIR, "slurm", "start-local-slurm.sh")
STOP = os.path.join(common.SCRIPTS_DIR, "slurm", "stop-local-slurm.sh")
SLURM_DIR = os.environ.get("AIC_SLURM_DIR", "/tmp/aic-local-slurm")
WALL_CLOCK_COLUMNS = {"wall_time", "steps_per_second"}
KP, KD = "controller.proportional_gain", "controller.derivative_gain"


def slurm_missing():
    needed = ["slurmctld", "slurmd", "sbatch", "squeue", "sinfo", "munged"]
    path = os.environ.get("PATH", "") + os.pathsep + "/usr/sbin"
    return [tool for tool in needed if shutil.which(tool, path=path) is None]


class SlurmArrayMatchesLocal(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.env = {"SLURM_CONF": os.path.join(SLURM_DIR, "slurm.conf"),
                   "AIC_SLURM_DIR": SLURM_DIR, "AIC_SIM": common.aic_sim()}
        ping = common.run(["scontrol", "ping"], env=cls.env, timeout=30) \
            if os.path.exists(cls.env["SLURM_CONF"]) else None
        cls.was_running = ping is not None and ping.returncode == 0 and "UP" in ping.stdout
        started = common.run([START], env=cls.env, timeout=120)
        if started.returncode != 0:
            raise RuntimeError(f"start-local-slurm.sh failed:\n{started.stdout}{started.stderr}")

    @classmethod
    def tearDownClass(cls):
        if not cls.was_running:
            common.run([STOP], env=cls.env, timeout=120)

    def test_array_with_chunks_gives_the_local_table(self):
        folder = common.scratch("slurm")
        sweep_file = common.write(os.path.join(folder, "grid.yaml"), f"""\
base: {common.TEST1}
set:
  simulation.duration: 0.3
parameters:
  {KP}: {{values: [10000.0, 15000.0], broadcast: 2}}
  {KD}: {{values: [1500.0, 2500.0], broadcast: 2}}
""")
        local_out, slurm_out = os.path.join(folder, "local"), os.path.join(folder, "slurm")
        local = common.run([common.AIC_SWEEP, "run", sweep_file, "-o", local_out, "-j", "2"],
                           env=self.env)
        self.assertEqual(local.returncode, 0, local.stderr)
        submitted = common.run([common.AIC_SWEEP, "slurm", sweep_file, "-o", slurm_out,
                                "--tasks", "2", "--limit", "2", "--time", "10", "--wait"],
                               env=self.env, timeout=240)
        self.assertEqual(submitted.returncode, 0, submitted.stdout + submitted.stderr)
        self.assertIn("submitted 4 runs as job array", submitted.stdout)

        script = common.read_text(os.path.join(slurm_out, "slurm", "array-1.sbatch"))
        self.assertIn("#SBATCH --array=0-1%2", script)
        self.assertIn("#SBATCH --time=10", script)
        logs = sorted(os.listdir(os.path.join(slurm_out, "slurm", "logs")))
        task_logs = [name for name in logs if name.startswith("array-1-")]
        self.assertEqual(len(task_logs), 2, logs)
        for name in task_logs:  # chunking: each of the two tasks ran two points
            text = common.read_text(os.path.join(slurm_out, "slurm", "logs", name))
            self.assertEqual(text.count(": completed"), 2, text)

        local_header, local_rows = common.read_table(os.path.join(local_out, "results.csv"))
        slurm_header, slurm_rows = common.read_table(os.path.join(slurm_out, "results.csv"))
        self.assertEqual(slurm_header, local_header)
        self.assertEqual(len(slurm_rows), 4)
        for local_row, slurm_row in zip(local_rows, slurm_rows):
            for column in local_header:
                if column not in WALL_CLOCK_COLUMNS:
                    self.assertEqual(slurm_row[column], local_row[column],
                                     f"run {local_row['run']}, column {column}")
        self.assertEqual([r["status"] for r in slurm_rows], ["completed"] * 4)

        # The collect job of the array wrote the same table on the cluster.
        collect_logs = [name for name in logs if name.startswith("collect-1-")]
        self.assertEqual(len(collect_logs), 1, logs)
        self.assertIn("4 completed", common.read_text(
            os.path.join(slurm_out, "slurm", "logs", collect_logs[0])))

        # Resubmitting a finished sweep submits nothing.
        again = common.run([common.AIC_SWEEP, "slurm", sweep_file, "-o", slurm_out, "--wait"],
                           env=self.env, timeout=120)
        self.assertEqual(again.returncode, 0, again.stderr)
        self.assertIn("nothing to submit", again.stderr)


if __name__ == "__main__":
    missing = slurm_missing()
    if missing:
        print(f"SKIPPED: Slurm is not installed (missing {', '.join(missing)}); "
              f"scripts/setup.sh installs slurm-wlm and munge")
        sys.exit(77)
    unittest.main()
