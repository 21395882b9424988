"""Sweeps meeting faults of the machine: a file-size limit, a full disk, a sweep killed with
SIGKILL. Each time results.csv stays whole, and resuming gives the table of an uninterrupted
sweep (wall-time columns aside).

Run one class: `test_sweep_faults.py CLASS`. FullDisk mounts a small tmpfs, which needs root;
without it (or where mounting is not permitted) it exits with code 77 (CTest: skipped) and says
why.
"""

import glob
import os
import resource
import shutil
import signal
import subprocess
import sys
import time
import unittest

import common

KD = "controller.derivative_gain"
WALL_TIME_COLUMNS = ("wall_time", "steps_per_second")


def sweep_file(folder, name, values, duration=None, key=KD, broadcast=True):
    fixed = f"set:\n  simulation.duration: {duration}\n" if duration is not None else ""
    spec = f"{{values: {values}{', broadcast: true' if broadcast else ''}}}"
    return common.write(os.path.join(folder, name), f"base: {common.TEST1}\n{fixed}"
                        f"parameters:\n  {key}: {spec}\n")


def sweep(sweep_path, out, *extra, limit=None, check=None):
    """Runs aic-sweep run; `limit` is a file-size limit (bytes) for the sweep and its runs."""
    def lower_limit():
        soft, hard = resource.getrlimit(resource.RLIMIT_FSIZE)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, hard))
    done = common.run([common.AIC_SWEEP, "run", sweep_path, "-o", out, *extra],
                      env={"AIC_SIM": common.aic_sim()},
                      preexec_fn=lower_limit if limit else None)
    if check is not None:
        assert done.returncode == check, (done.returncode, done.stderr)
    return done


def table_without_wall_time(out):
    header, rows = common.read_table(os.path.join(out, "results.csv"))
    keep = [c for c in header if c not in WALL_TIME_COLUMNS]
    return keep, [{c: row[c] for c in keep} for row in rows]


def leftovers(out):
    return glob.glob(os.path.join(glob.escape(out), "**", "*.tmp*"), recursive=True)


class FileSizeLimit(unittest.TestCase):
    """Under `ulimit -f` the run whose trace is too large fails with the reason, the others
    complete (a file-size limit is per file: the sweep goes on); without the limit the rerun
    completes it and the table is that of a sweep that never met the limit."""

    def test_too_large_trace_fails_with_reason_and_resume_completes_it(self):
        folder = common.scratch("fsize-sweep")
        spec = sweep_file(folder, "durations.yaml", "[0.2, 3.0, 0.3]",
                          key="simulation.duration", broadcast=False)
        reference = os.path.join(folder, "reference")
        sweep(spec, reference, "-j", "2", check=0)

        out = os.path.join(folder, "out")
        # A trace of these runs takes 325 kB (chunks are allocated whole), 830 kB for 3 s.
        limited = sweep(spec, out, "-j", "2", limit=600 * 1024)
        self.assertEqual(limited.returncode, 1, limited.stderr)
        _, rows = common.read_table(os.path.join(out, "results.csv"))
        self.assertEqual([r["status"] for r in rows], ["completed", "failed", "completed"])
        self.assertEqual(rows[1]["exit_code"], "1")
        self.assertRegex(rows[1]["status_message"],
                         r"^cannot write trace 'trace.h5': file too large \(.+\)$")
        self.assertNotIn("HDF5", limited.stderr)
        self.assertEqual(leftovers(out), [])
        self.assertFalse(os.path.exists(os.path.join(out, rows[1]["run_dir"], "trace.h5")))

        resumed = sweep(spec, out, "-j", "2")
        self.assertEqual(resumed.returncode, 0, resumed.stderr)
        self.assertIn("2 of 3 runs already have a result", resumed.stderr)
        self.assertEqual(table_without_wall_time(out), table_without_wall_time(reference))
        self.assertEqual(leftovers(out), [])

        # A trace damaged afterwards: the sweep's reader says so in the table, and HDF5 prints
        # nothing of its own.
        damaged = os.path.join(out, rows[2]["run_dir"], "trace.h5")
        os.truncate(damaged, os.path.getsize(damaged) // 2)
        collect = common.run([common.AIC_SWEEP, "collect", out])
        self.assertEqual(collect.returncode, 1, collect.stderr)
        self.assertNotIn("HDF5", collect.stderr + collect.stdout)
        _, rows = common.read_table(os.path.join(out, "results.csv"))
        self.assertEqual(rows[2]["status"], "failed")
        self.assertIn("cannot read the summary of trace.h5", rows[2]["status_message"])


def mount_tmpfs(where, size):
    """Mounts a tmpfs of `size` at `where`; returns None, or why it cannot."""
    os.makedirs(where, exist_ok=True)
    if os.geteuid() != 0:
        return "mounting a tmpfs needs root (CI runs as root)"
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size},mode=0755", "tmpfs",
                           where], capture_output=True, text=True)
    if done.returncode != 0:
        return f"mount -t tmpfs is not permitted here: {done.stderr.strip()}"
    return None


def unmount(where):
    subprocess.run(["umount", "-l", where], capture_output=True)


class FullDisk(unittest.TestCase):
    """On a full disk the run whose trace cannot be written is recorded as failed with the
    reason and the sweep stops (exit 3); results.csv is whole; when even results.csv cannot be
    written the previous one stays; after space is freed, resuming gives the table of an
    uninterrupted sweep."""

    def setUp(self):
        self.folder = common.scratch("full-disk-sweep")
        self.disk = os.path.join(self.folder, "disk")
        why_not = mount_tmpfs(self.disk, "850k")
        if why_not:
            self.skipTest(why_not)
        self.addCleanup(unmount, self.disk)

    def test_stops_on_full_disk_keeps_results_whole_and_resume_completes(self):
        # Four 1 s runs of about 335 kB each on 850 kB: two fit, the third fills the disk.
        spec = sweep_file(self.folder, "kd.yaml", "[1500.0, 2000.0, 2500.0, 3000.0]", 1.0)
        reference = os.path.join(self.folder, "reference")
        sweep(spec, reference, "-j", "1", check=0)

        out = os.path.join(self.disk, "out")
        # One run at a time (--no-lockstep): the runs before the one that fills the disk
        # complete, the ones after it do not start.
        full = sweep(spec, out, "-j", "1", "--no-lockstep")
        self.assertEqual(full.returncode, 3, full.stderr)
        self.assertIn("aic-sweep: stopped: the disk is full", full.stderr)
        self.assertIn("free space and run the same command again", full.stderr)
        self.assertNotIn("HDF5", full.stderr)
        _, rows = common.read_table(os.path.join(out, "results.csv"))
        statuses = [r["status"] for r in rows]
        failed = statuses.index("failed")
        self.assertGreaterEqual(failed, 1, statuses)
        self.assertEqual(statuses, ["completed"] * failed + ["failed"]
                         + ["not_run"] * (len(rows) - failed - 1))
        self.assertRegex(rows[failed]["status_message"],
                         r"^cannot write trace 'trace.h5': no space left on device \(.+\)$")
        self.assertEqual(leftovers(out), [])

        # Fill the last bytes: not even results.csv can be written; the previous one stays.
        results = os.path.join(out, "results.csv")
        before = common.read_text(results)
        filler = os.path.join(self.disk, "filler")
        try:
            with open(filler, "wb") as stream:
                while True:
                    stream.write(b"\0" * 4096)
                    stream.flush()
        except OSError:
            pass
        collect = common.run([common.AIC_SWEEP, "collect", out])
        self.assertEqual(collect.returncode, 3, collect.stderr)
        self.assertIn(f"cannot write {results}: no space left on device", collect.stderr)
        self.assertEqual(common.read_text(results), before)
        self.assertEqual(leftovers(out), [])

        if os.path.exists(filler):
            os.unlink(filler)
        subprocess.run(["mount", "-o", "remount,size=8m", self.disk], check=True)
        resumed = sweep(spec, out, "-j", "1", "--no-lockstep")
        self.assertEqual(resumed.returncode, 0, resumed.stderr)
        self.assertEqual(table_without_wall_time(out), table_without_wall_time(reference))
        self.assertEqual(leftovers(out), [])


def children_of(pid):
    """The pids whose parent is `pid` (from /proc)."""
    found = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as stream:
                fields = stream.read().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            found.append(int(entry))
    return found


def running(pid):
    """True while the process exists and is not a zombie waiting to be reaped."""
    try:
        with open(f"/proc/{pid}/stat") as stream:
            return stream.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def wait_gone(pids, timeout=120):
    deadline = time.monotonic() + timeout
    for pid in pids:
        while running(pid) and time.monotonic() < deadline:
            time.sleep(0.05)


class AbandonedTemporaries(unittest.TestCase):
    """Every writer names its temporary `PATH.tmp-<pid>.<tid>@<host>` (aic-batch, aic-sim and
    the sweep's own files alike): a sweep killed while one is open leaves it, and the resume must
    remove it, in that form and the older ones (`PATH.tmp-<pid>@<host>`, `PATH.tmp-<pid>.<tid>`,
    `PATH.tmp-<pid>`), while a live process's file, or another host's, is left alone."""

    def test_the_temporary_name_is_pid_thread_and_host(self):
        import threading
        from aic_tools import files
        self.assertEqual(files.temporary_path("/a/b.json"),
                         f"/a/b.json.tmp-{os.getpid()}.{threading.get_native_id()}@"
                         f"{files.host_name()}")
        self.assertNotIn("/", files.host_name())
        self.assertNotIn("@", files.host_name())
        self.assertEqual(files.temporary_owner("/a/b.json", "b.json.tmp-12.34@h", "h"), 12)
        self.assertEqual(files.temporary_owner("/a/b.json", "b.json.tmp-12@h", "h"), 12)
        self.assertEqual(files.temporary_owner("/a/b.json", "b.json.tmp-12.34", "h"), 12)
        self.assertEqual(files.temporary_owner("/a/b.json", "b.json.tmp-12", "h"), 12)
        for other in ("b.json.tmp-12.34@g", "b.json.tmp-12.x@h", "b.json.tmp-x", "b.json.tmp-",
                      "b.json.tmp-0", "c.json.tmp-12", "b.json.tmp-12.34.56@h"):
            self.assertIsNone(files.temporary_owner("/a/b.json", other, "h"), other)

    def test_a_dead_processs_temporary_is_removed_a_live_ones_kept(self):
        from aic_tools import files
        folder = common.scratch("abandoned")
        ended = subprocess.Popen(["true"])
        ended.wait()
        path = os.path.join(folder, "result.json")
        host = files.host_name()
        dead = [f"{path}.tmp-{ended.pid}.{ended.pid + 1}@{host}",
                f"{path}.tmp-{ended.pid}.{ended.pid + 1}",
                f"{path}.tmp-{ended.pid}@{host}",
                f"{path}.tmp-{ended.pid}"]
        live = [f"{path}.tmp-{os.getppid()}.{os.getppid()}@{host}",
                f"{path}.tmp-{os.getppid()}.{os.getppid()}", f"{path}.tmp-{os.getppid()}",
                f"{path}.tmp-{ended.pid}.{ended.pid}@another-{host}"]
        for name in dead + live:
            open(name, "w").close()
        removed = files.remove_abandoned_temporaries(path)
        self.assertEqual(sorted(removed), sorted(dead))
        self.assertEqual(sorted(glob.glob(glob.escape(path) + ".tmp-*")), sorted(live))

    def test_a_write_leaves_the_file_whole_and_no_temporary(self):
        from aic_tools import files
        folder = common.scratch("atomic")
        path = os.path.join(folder, "table.csv")
        files.atomic_write(path, "a,b\n")
        files.atomic_write(path, lambda stream: stream.write(b"c,d\n"), mode="wb")
        self.assertEqual(common.read_text(path), "c,d\n")
        self.assertEqual(os.listdir(folder), ["table.csv"])


class KilledSweep(unittest.TestCase):
    """A sweep killed with SIGKILL, resumed, gives the table of an uninterrupted sweep: killed
    alone (its aic-sim runs go on as orphans while the resumed sweep reruns them) or with its
    runs (their temporary files are left and removed on resume)."""

    @classmethod
    def setUpClass(cls):
        from test_sweep_local import interrupt_duration
        cls.folder = common.scratch("killed-sweep")
        # Runs of about 1 s of wall time with this build, each of another time step: points of
        # one lockstep family would run together and end together (docs/lockstep.md), and the
        # kill is meant to find runs under way after the first has ended.
        cls.spec = sweep_file(cls.folder, "steps.yaml", "[1.0e-4, 1.02e-4, 1.04e-4, 1.06e-4]",
                              round(max(0.5, interrupt_duration() / 3.0), 1),
                              key="simulation.time_step", broadcast=False)
        cls.reference = os.path.join(cls.folder, "reference")
        sweep(cls.spec, cls.reference, "-j", "2", check=0)

    def killed_then_resumed(self, name, with_runs):
        out = os.path.join(self.folder, name)
        process = subprocess.Popen([common.AIC_SWEEP, "run", self.spec, "-o", out, "-j", "2"],
                                   env=dict(os.environ, AIC_SIM=common.aic_sim()),
                                   stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                   stderr=subprocess.DEVNULL)
        deadline = time.monotonic() + 120
        first = os.path.join(out, "runs", "0000-*", "result.json")
        while not glob.glob(first) and time.monotonic() < deadline:
            time.sleep(0.02)
        self.assertTrue(glob.glob(first), "the first run did not finish in 120 s")
        time.sleep(0.2)  # the next runs are under way
        runs = children_of(process.pid)
        self.assertTrue(runs, "no aic-sim under way")
        if with_runs:
            # The runs first: an aic-batch whose sweep has died stops on its own (SIGTERM from
            # --stop-with-parent) and would close its traces before a later SIGKILL.
            for pid in runs:
                os.kill(pid, signal.SIGKILL)
        process.kill()
        process.wait()
        if with_runs:
            wait_gone(runs)
            self.assertTrue(leftovers(out), "a killed aic-sim leaves its temporary file")

        resumed = sweep(self.spec, out, "-j", "2")
        self.assertEqual(resumed.returncode, 0, resumed.stderr)
        wait_gone(runs)  # orphans of the killed sweep finish too
        self.assertEqual(table_without_wall_time(out), table_without_wall_time(self.reference))
        left = leftovers(out)
        self.assertEqual(left, [])

    def test_a_resume_with_nothing_to_run_removes_dead_processes_temporaries(self):
        out = os.path.join(self.folder, "done")
        shutil.copytree(self.reference, out)
        ended = subprocess.Popen(["true"])
        ended.wait()
        folder = os.path.dirname(glob.glob(os.path.join(out, "runs", "0001-*", "result.json"))[0])
        dead = [os.path.join(folder, f"{name}.tmp-{ended.pid}.{ended.pid}")
                for name in ("result.json", "log.txt")]
        for path in dead:
            open(path, "w").close()
        resumed = sweep(self.spec, out, "-j", "2")
        self.assertEqual(resumed.returncode, 0, resumed.stderr)
        self.assertIn("4 of 4 runs already have a result", resumed.stderr)
        self.assertEqual(leftovers(out), [])
        self.assertEqual(table_without_wall_time(out), table_without_wall_time(self.reference))

    def test_sweep_killed_alone_then_resumed(self):
        self.killed_then_resumed("alone", with_runs=False)

    def test_sweep_killed_with_its_runs_then_resumed(self):
        self.killed_then_resumed("with-runs", with_runs=True)


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "FullDisk":
        probe = common.scratch("tmpfs-probe")
        reason = mount_tmpfs(probe, "64k")
        if reason:
            print(f"SKIPPED: {reason}")
            sys.exit(77)
        unmount(probe)
    unittest.main()
