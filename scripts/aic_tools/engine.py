"""Running the runs of a plan: one aic-batch process (a pool of threads) of the same build as
the plan's aic-sim runs the points still to do, writing each run folder's log.txt, trace.h5 and
result.json. This module decides what is to do, hands it over, forwards Ctrl-C and shows the
progress.

aic-batch reads a points file (one run a line: FOLDER, HASH, BASE, then the run's `--set`
KEY=VALUE overrides, tab-separated) and prints `INDEX<TAB>STATUS<TAB>MESSAGE` as each run ends.
The sweep definition stays in spec.py and plan.py; the engine only runs.
"""

import os
import queue
import signal
import subprocess
import sys
import threading
import time

from . import files, folder, programs, yamlio

INTERRUPT_GRACE = 10.0  # s between forwarding Ctrl-C to aic-batch and killing it


class StopRequest:
    """Turns SIGINT and SIGTERM into a request the scheduler acts on."""

    def __init__(self):
        self.count = 0
        self.first = None
        self._previous = {}

    @property
    def requested(self):
        return self.count > 0

    def _handler(self, signum, frame):
        self.count += 1
        if self.first is None:
            self.first = time.monotonic()

    def __enter__(self):
        for signum in (signal.SIGINT, signal.SIGTERM):
            self._previous[signum] = signal.signal(signum, self._handler)
        return self

    def __exit__(self, *exc):
        for signum, handler in self._previous.items():
            signal.signal(signum, handler)
        return False


class Progress:
    """One status line on stderr: animated on a terminal, one line per change otherwise."""

    def __init__(self, total, skipped, quiet=False, stream=None):
        self.stream = stream or sys.stderr
        self.total = total
        self.done = skipped
        self.failed = 0  # every run that did not complete, the diverged ones included
        self.diverged = 0
        self.singular = 0  # counted apart, and shown, only when there is one
        self.running = 0
        self.quiet = quiet
        self.tty = self.stream.isatty()
        self.shown = False

    def line(self):
        left = self.total - self.done - self.running
        singular = f"{self.singular} singular, " if self.singular else ""
        return (f"aic-sweep: {self.done}/{self.total} done, {self.diverged} diverged, "
                f"{singular}{self.failed - self.diverged - self.singular} failed, "
                f"{self.running} running, {left} left")

    def update(self, note=None, finished=False):
        """Redraws the line; off a terminal, prints it only when a run has finished."""
        if self.quiet:
            return
        if self.tty:
            if note:
                self.stream.write("\r\033[K" + note + "\n")
            self.stream.write("\r\033[K" + self.line())
            self.shown = True
        elif finished:
            self.stream.write((note + "\n") if note else "")
            self.stream.write(self.line() + "\n")
        self.stream.flush()

    def close(self):
        if self.shown and self.tty and not self.quiet:
            self.stream.write("\n")
            self.stream.flush()


class Outcome:
    """What execute() did: runs started now, runs skipped (already done), whether it was
    interrupted, and why it stopped early when the disk filled up (None otherwise)."""

    def __init__(self, started, skipped, interrupted, disk_full):
        self.started, self.skipped = started, skipped
        self.interrupted, self.disk_full = interrupted, disk_full


def plan_revision(plan):
    """The source revision of the aic-batch that runs the plan's points (None if it does not
    say)."""
    return programs.source_revision(programs.find_engine(plan["aic_sim"]))


def remove_abandoned_temporaries(out_dir, runs):
    """Removes what an aic-batch killed with an earlier sweep left in the run folders: a run that
    has its result may still hold the temporary of a process that died writing it."""
    for run in runs:
        run_dir = folder.run_folder(out_dir, run)
        for name in folder.RUN_FILES:
            files.remove_abandoned_temporaries(os.path.join(run_dir, name))


def start_runs(out_dir, plan, indices, quiet, revision):
    """The runs of `indices` still to run, how many have a result already, and the progress
    line, with the rejected and skipped runs said. A result of a build of another source
    revision than `revision` does not count (the run is to run again)."""
    runs = [plan["runs"][i] for i in indices]
    remove_abandoned_temporaries(out_dir, runs)
    rejected = [run for run in runs if run["config_error"] is not None]
    todo = [run for run in runs
            if run["config_error"] is None and not folder.is_done(out_dir, run, revision)]
    skipped = len(runs) - len(todo) - len(rejected)
    stale = sum(1 for run in todo if folder.is_done(out_dir, run))  # done, by another build
    progress = Progress(len(runs), skipped + len(rejected), quiet)
    progress.failed = len(rejected)
    # The runs not run again are counted by the outcome they have, as the table will count them.
    to_run = {run["name"] for run in todo}
    for run in runs:
        if run["config_error"] is None and run["name"] not in to_run:
            status = folder.read_result(out_dir, run)["status"]
            progress.failed += status != "completed"
            progress.diverged += status == "diverged"
            progress.singular += status == "singular"
    if rejected and not quiet:
        sys.stderr.write(f"aic-sweep: aic-sim rejects the scenario of {len(rejected)} runs "
                         f"(config_error), e.g. {rejected[0]['name']}: "
                         f"{rejected[0]['config_error'].splitlines()[-1]}\n")
    if skipped and not quiet:
        sys.stderr.write(f"aic-sweep: {skipped} of {len(runs)} runs already have a result "
                         f"for the same scenario; not running them again\n")
    if stale and not quiet:
        sys.stderr.write(f"aic-sweep: {stale} runs have a result of another build (source "
                         f"revision other than {revision}); running them again\n")
    progress.update(finished=True)
    return todo, skipped, progress


def run_label(run):
    """A run's name and its swept values, as a message names it: 0001-ab12cd34ef
    (controller.proportional_gain=[1e12, 1e12])."""
    values = ", ".join(f"{key}={yamlio.flow(value)}" for key, value in run["values"].items())
    return f"{run['name']} ({values})" if values else run["name"]


def _points_file(out_dir, plan, runs):
    """Writes the aic-batch points file of `runs` into OUT; returns its path."""
    text = "".join(programs.points_line(os.path.abspath(folder.run_folder(out_dir, run)),
                                        run["hash"], plan["base"], run["set"],
                                        f"run {run['name']}") for run in runs)
    points = os.path.join(out_dir, f"points-{os.getpid()}.tsv")
    files.atomic_write(points, text, durable=False)  # removed once aic-batch has ended
    return points


def record_rejected(out_dir, plan, jobs):
    """Has aic-batch record the runs whose scenario aic-sim rejects (planned with a
    "config_error"): it writes their log.txt and a config_error result.json as for any point
    whose scenario does not load. Runs that have such a result of this build already are left
    alone. Returns how many were recorded."""
    rejected = [run for run in plan["runs"] if run["config_error"] is not None]
    if not rejected:
        return 0
    engine = programs.find_engine(plan["aic_sim"])
    revision = programs.source_revision(engine)
    todo = []
    for run in rejected:
        result = folder.read_result(out_dir, run)
        if not (folder.is_current(result, revision) and result["status"] == "config_error"):
            todo.append(run)
    if not todo:
        return 0
    # aic-batch removes the abandoned temporaries of each file it writes (io::write_atomically).
    points = _points_file(out_dir, plan, todo)
    try:
        done = subprocess.run([engine, points, "-j", str(jobs), "--stop-with-parent"],
                              stdin=subprocess.DEVNULL, capture_output=True, text=True,
                              start_new_session=True)
    finally:
        _remove(points)
    # A point that could not be recorded has no result.json: it shows as not_run, and the next
    # sweep records it.
    sys.stderr.write(done.stderr)
    return len(todo)


def execute(out_dir, plan, indices, jobs, stop, quiet=False, lockstep=True):
    """Runs the given runs of the plan in one aic-batch, `jobs` at a time; skips runs already
    done by a build of the same source revision (a result of another build would mix two).
    With `lockstep` False, aic-batch runs every point alone (--no-lockstep) instead of running
    the points of one family together.

    When the disk is full (a run's trace, or the sweep's own files, cannot be written for lack
    of space) no further run starts; the runs under way finish. Returns an Outcome.
    """
    engine = programs.find_engine(plan["aic_sim"])
    revision = programs.source_revision(engine)
    todo, skipped, progress = start_runs(out_dir, plan, indices, quiet, revision)
    if not todo:
        progress.close()
        return Outcome(0, skipped, stop.requested, None)

    points = _points_file(out_dir, plan, todo)
    command = [engine, points, "-j", str(jobs), "--stop-with-parent"]
    if not lockstep:
        command.append("--no-lockstep")
    process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True, bufsize=1,
                               start_new_session=True)
    # The engine's own errors (it cannot write a run's files) are passed on, and a full disk
    # among them stops the sweep as a run's full disk does.
    engine_errors = []
    forwarder = threading.Thread(target=_forward_errors, args=(process.stderr, engine_errors),
                                 daemon=True)
    forwarder.start()
    progress.running = min(jobs, len(todo))
    progress.update()
    lines = queue.Queue()
    reader = threading.Thread(target=_read_lines, args=(process.stdout, lines), daemon=True)
    reader.start()
    disk_full = None
    signalled = None
    finished = 0
    try:
        while True:
            if stop.requested and signalled is None:
                signalled = time.monotonic()
                _signal(process, signal.SIGINT)
            if signalled is not None and (stop.count > 1 or
                                          time.monotonic() - signalled > INTERRUPT_GRACE):
                _signal(process, signal.SIGKILL)
            try:
                line = lines.get(timeout=0.02)
            except queue.Empty:
                continue
            if line is None:  # the engine closed its output: it has ended
                break
            index, _, rest = line.rstrip("\n").partition("\t")
            status, _, message = rest.partition("\t")
            try:
                run = todo[int(index)]
            except (ValueError, IndexError):
                continue
            finished += 1
            progress.done += 1
            progress.running = min(jobs, len(todo) - finished)
            note = None
            if status != "completed":
                progress.failed += 1
                progress.diverged += status == "diverged"
                progress.singular += status == "singular"
                note = f"aic-sweep: run {run_label(run)}: {status}: {message}"
            progress.update(note, finished=True)
            if status == "failed" and files.is_disk_full(message) and disk_full is None:
                disk_full = f"the disk is full (run {run['name']}: {message})"
                if not quiet:
                    progress.update(f"aic-sweep: {disk_full}; starting no more runs",
                                    finished=True)
                _signal(process, signal.SIGINT)
        process.wait()
    except KeyboardInterrupt:
        _signal(process, signal.SIGKILL)
        raise
    finally:
        if process.poll() is None:  # only on an unexpected exception
            _signal(process, signal.SIGKILL)
            process.wait()
        progress.close()
        forwarder.join(timeout=5)
        if disk_full is None:
            full = [line for line in engine_errors if files.is_disk_full(line)]
            if full:
                disk_full = f"the disk is full ({full[0].strip()})"
        _remove(points)
    if stop.requested and process.returncode != 0 and not quiet:
        sys.stderr.write("aic-sweep: stopped; the runs under way are marked interrupted\n")
    return Outcome(len(todo), skipped, stop.requested, disk_full)


def _remove(path):
    try:
        os.unlink(path)
    except OSError:
        pass


def _forward_errors(stream, kept):
    for line in stream:
        kept.append(line)
        sys.stderr.write(line)
        sys.stderr.flush()


def _read_lines(stream, lines):
    for line in stream:
        lines.put(line)
    lines.put(None)


def _signal(process, signum):
    try:
        os.killpg(process.pid, signum)
    except (ProcessLookupError, PermissionError):
        pass
