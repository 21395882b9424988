"""Running the runs of a plan in one aic-batch process (a pool of threads), instead of one
aic-sim process per run: same run folders, same result.json, same statuses.

aic-batch reads a points file (one run a line: FOLDER, HASH, BASE, then the run's `--set`
KEY=VALUE overrides, tab-separated) and prints `INDEX<TAB>STATUS<TAB>MESSAGE` as each run ends.
The sweep definition stays here (spec.py expands it, runs.py plans it); the engine only runs.
"""

import os
import queue
import signal
import subprocess
import sys
import threading
import time

from . import runs as runsmod


def find_engine(aic_sim):
    """The aic-batch of the same build as `aic_sim`: beside it (installed, PREFIX/bin) or in
    the build tree (build/apps/aic-batch/aic-batch beside build/apps/aic-sim/aic-sim). None if
    there is none (then every run is an aic-sim process)."""
    here = os.path.dirname(os.path.realpath(aic_sim))
    for candidate in (os.path.join(here, "aic-batch"),
                      os.path.join(here, os.pardir, "aic-batch", "aic-batch")):
        if os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            return os.path.normpath(candidate)
    return None


def source_revision(program):
    """The source revision a binary was built from (`--version` prints it in parentheses)."""
    try:
        done = subprocess.run([program, "--version"], capture_output=True, text=True, timeout=60,
                              stdin=subprocess.DEVNULL)
    except (OSError, subprocess.TimeoutExpired):
        return None
    text = done.stdout.strip()
    if done.returncode != 0 or "(" not in text:
        return None
    return text[text.rfind("(") + 1:text.rfind(")")]


def plan_revision(plan):
    """The source revision of the engine that runs the plan's points, None without one."""
    engine = find_engine(plan["aic_sim"])
    return source_revision(engine) if engine else None


def _points_text(out_dir, plan, runs):
    lines = []
    for run in runs:
        fields = [os.path.abspath(runsmod.run_folder(out_dir, run)), run["hash"], plan["base"]]
        fields += [f"{key}={value}" for key, value in run["set"]]
        for field in fields:
            if "\t" in field or "\n" in field:
                raise runsmod.SweepError(f"run {run['name']}: a tab or line break in {field!r} "
                                         f"cannot be passed to aic-batch")
        lines.append("\t".join(fields))
    return "".join(line + "\n" for line in lines)


def execute(engine, out_dir, plan, indices, jobs, stop, quiet=False):
    """runs.execute() through aic-batch. A run done by a build of another source revision runs
    again (its result would mix two builds)."""
    revision = source_revision(engine)
    todo, skipped, progress = runsmod.start_runs(out_dir, plan, indices, quiet, revision)
    if not todo:
        progress.close()
        return runsmod.Outcome(0, skipped, stop.requested, None)

    points = os.path.join(out_dir, f"points-{os.getpid()}.tsv")
    runsmod.atomic_write(points, _points_text(out_dir, plan, todo), durable=False)  # removed below
    command = [engine, points, "-j", str(jobs), "--stop-with-parent"]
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
                                          time.monotonic() - signalled > runsmod.INTERRUPT_GRACE):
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
                note = f"aic-sweep: run {run['name']}: {status}: {message}"
            progress.update(note, finished=True)
            if status == "failed" and runsmod.is_disk_full(message) and disk_full is None:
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
            full = [line for line in engine_errors if runsmod.is_disk_full(line)]
            if full:
                disk_full = f"the disk is full ({full[0].strip()})"
        try:
            os.unlink(points)
        except OSError:
            pass
    if stop.requested and process.returncode != 0 and not quiet:
        sys.stderr.write("aic-sweep: stopped; the runs under way are marked interrupted\n")
    return runsmod.Outcome(len(todo), skipped, stop.requested, disk_full)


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
