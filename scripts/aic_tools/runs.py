"""The sweep folder: its plan, its run folders, running aic-sim, and the results table.

Layout of a sweep folder OUT:

    OUT/plan.json                 every run: index, folder, swept values, --set arguments, hash
    OUT/sweep.yaml                the sweep definition with every value listed
    OUT/runs/0007-<hash>/         one folder per run, <hash> = start of the scenario's SHA-256
        scenario.yaml             `aic-sim --print-config` output (the resolved scenario)
        trace.h5                  the HDF5 trace (docs/hdf5-format.md)
        log.txt                   aic-sim's command line, stdout and stderr
        result.json               written last: status, exit code, hash of scenario.yaml and,
                                  from aic-batch, the values of the trace's /summary
    OUT/results.csv               one row per run (written atomically)
"""

import csv
import datetime
import errno
import glob
import hashlib
import io
import json
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import yaml

from . import yamlio

PLAN_FORMAT = "aic-sweep-plan"
PLAN_VERSION = 1
FINAL_STATUSES = ("completed", "diverged", "singular")  # a rerun would give the same result
STATUSES = ("completed", "diverged", "singular", "interrupted", "config_error", "failed",
            "not_run")
# The runs that ended early on their own: the state became non-finite, or a matrix the law
# inverts became singular (aic-sim exits 1 and keeps the partial trace).
RUN_FAILURES = ("diverged", "singular")
INTERRUPT_GRACE = 10.0  # s between forwarding Ctrl-C to aic-sim and killing it


class SweepError(Exception):
    """An error that stops the sweep before any run starts; the message says what and where."""


# A full disk (or quota) stops the sweep: every later run would fail the same way, each after
# integrating for its whole duration. The operating system's words, as aic-sim reports them.
DISK_FULL_ERRNOS = (errno.ENOSPC, errno.EDQUOT)
DISK_FULL_REASONS = tuple(os.strerror(e)[0].lower() + os.strerror(e)[1:]
                          for e in DISK_FULL_ERRNOS)


def is_disk_full(error):
    """True for an OSError of a full disk or quota, or a message that says so."""
    if isinstance(error, OSError):
        return error.errno in DISK_FULL_ERRNOS
    return any(reason in str(error) for reason in DISK_FULL_REASONS)


# ---------------------------------------------------------------------------------------------
# Files


def host_name():
    """This machine's name as it appears in temporary file names (as aic-sim writes it)."""
    return (socket.gethostname() or "localhost").replace("/", "_").replace("@", "_")


def temporary_path(path, pid=None):
    """`PATH.tmp-<pid>@<host>`: the temporary file a process writes before renaming it."""
    return f"{path}.tmp-{os.getpid() if pid is None else pid}@{host_name()}"


def _process_ended(pid):
    """True when no process `pid` runs: it does not exist, or it is a zombie (it has exited and
    waits for its parent to reap it)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except PermissionError:  # it exists, as another user's process
        pass
    try:
        with open(f"/proc/{pid}/stat", encoding="utf-8", errors="replace") as stream:
            return stream.read().rsplit(")", 1)[1].split()[0] == "Z"
    except (OSError, IndexError):
        return False


def remove_abandoned_temporaries(path):
    """Removes `PATH.tmp-<pid>@<host>` (and the older `PATH.tmp-<pid>`) of this host whose
    process no longer runs: left by a process killed with SIGKILL. A live process's file, or
    another host's, is never touched. Returns the paths removed."""
    folder, name = os.path.split(path)
    prefix = name + ".tmp-"
    host = host_name()
    removed = []
    try:
        entries = os.listdir(folder or ".")
    except OSError:
        return removed
    for entry in entries:
        if not entry.startswith(prefix):
            continue
        digits, at, entry_host = entry[len(prefix):].partition("@")
        if "." in digits:  # PATH.tmp-<pid>.<tid>[@<host>]: a thread of aic-batch (result.json)
            digits, _, tid = digits.partition(".")
            if not tid.isdigit() or len(tid) > 9:
                continue
        if not digits.isdigit() or len(digits) > 9 or (at and entry_host != host):
            continue
        pid = int(digits)
        candidate = os.path.join(folder, entry)
        if pid <= 0 or pid == os.getpid() or not _process_ended(pid):
            continue
        if os.path.islink(candidate) or not os.path.isfile(candidate):
            continue
        try:
            os.unlink(candidate)
            removed.append(candidate)
        except FileNotFoundError:
            pass
    return removed


def atomic_write(path, text, durable=True):
    """Writes `text` to `path` through a temporary file in the same folder, fsync and a rename:
    `path` holds either its previous content or all of `text`, whatever happens (a full disk,
    SIGKILL, a power cut). Temporaries of killed writers are removed first.

    durable=False leaves out the two fsyncs (a few ms each): `path` still never holds part of
    `text` while the machine runs, but after a power cut it may be empty or missing. Only for
    files that the next sweep writes again when they are not what it expects (a run's
    scenario.yaml, compared with the resolved scenario by every plan) or that live no longer
    than the sweep (the points file of aic-batch). What a resume trusts, plan.json, sweep.yaml,
    result.json and results.csv, stays durable."""
    remove_abandoned_temporaries(path)
    tmp = temporary_path(path)
    try:
        with open(tmp, "w", encoding="utf-8", newline="") as stream:
            stream.write(text)
            if durable:
                stream.flush()
                os.fsync(stream.fileno())
        os.replace(tmp, path)
    except BaseException as error:
        if os.path.exists(tmp):
            os.unlink(tmp)
        if isinstance(error, OSError) and error.errno is not None:
            raise OSError(error.errno, error.strerror, path) from None  # name the real file
        raise
    if not durable:
        return
    try:  # the rename itself survives a power cut once the folder is synced
        folder = os.open(os.path.dirname(path) or ".", os.O_RDONLY)
        try:
            os.fsync(folder)
        finally:
            os.close(folder)
    except OSError:
        pass


def read_json(path):
    try:
        with open(path, encoding="utf-8") as stream:
            return json.load(stream)
    except (OSError, ValueError):
        return None


def utc_now():
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")


# ---------------------------------------------------------------------------------------------
# aic-sim


def bundled_aic_sim():
    """The aic-sim that belongs to the running aic-sweep: beside it when installed
    (PREFIX/bin), or in the checkout's build folder (build/apps/aic-sim) when it is
    scripts/aic-sweep of a source tree. None if there is none."""
    here = os.path.dirname(os.path.realpath(sys.argv[0] or ""))
    for candidate in (os.path.join(here, "aic-sim"),
                      os.path.join(here, os.pardir, "build", "apps", "aic-sim", "aic-sim")):
        if os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            return os.path.normpath(candidate)
    return None


def find_aic_sim(option=None):
    """The aic-sim binary: --aic-sim, else $AIC_SIM, else the one that belongs to this
    aic-sweep (bundled_aic_sim), else `aic-sim` on PATH."""
    bundled = None if option or os.environ.get("AIC_SIM") else bundled_aic_sim()
    candidate = option or os.environ.get("AIC_SIM") or bundled or shutil.which("aic-sim")
    if not candidate:
        raise SweepError("cannot find aic-sim: pass --aic-sim PATH or set AIC_SIM (or put "
                         "aic-sim on PATH)")
    source = ("--aic-sim" if option else "AIC_SIM" if os.environ.get("AIC_SIM")
              else "the aic-sweep folder" if bundled else "PATH")
    path = shutil.which(candidate) if os.sep not in candidate else candidate
    if not path or not os.path.isfile(path) or not os.access(path, os.X_OK):
        raise SweepError(f"aic-sim given by {source} is not an executable file: {candidate}")
    return os.path.abspath(path)


def set_arguments(pairs):
    """[(dotted key, value)] -> ["--set", "key=VALUE", ...] with the value as YAML flow text."""
    arguments = []
    for key, value in pairs:
        arguments += ["--set", f"{key}={yamlio.flow(value)}"]
    return arguments


def print_config(aic_sim, base, pairs):
    """Runs `aic-sim BASE --set ... --print-config`; returns (exit code, stdout, stderr)."""
    command = [aic_sim, base, *set_arguments(pairs), "--print-config"]
    try:
        done = subprocess.run(command, stdin=subprocess.DEVNULL, capture_output=True,
                              text=True, timeout=120, start_new_session=True)
    except subprocess.TimeoutExpired:
        return -1, "", "aic-sim --print-config did not answer within 120 s"
    return done.returncode, done.stdout, done.stderr


def resolve_points(aic_sim, base, pairs_list, jobs, stop=None):
    """What `aic-sim BASE --set ... --print-config` answers for each list of (key, value)
    overrides: [(exit code, stdout, stderr)]. One `aic-batch --resolve` of the same build
    answers for all of them (one process, `jobs` threads) when there is one; else one aic-sim
    process a point."""
    from . import batch  # batch imports this module
    engine = batch.find_engine(aic_sim)
    lines = []
    for pairs in pairs_list:
        fields = ["-", "-", base] + [f"{key}={yamlio.flow(value)}" for key, value in pairs]
        if any("\t" in field or "\n" in field for field in fields):
            engine = None  # not expressible as a points line: ask aic-sim point by point
            break
        lines.append("\t".join(fields) + "\n")
    if engine is None:
        def resolve(pairs):
            if stop is not None and stop.requested:
                return None
            return print_config(aic_sim, base, pairs)
        with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
            answers = list(pool.map(resolve, pairs_list))
        if stop is not None and stop.requested:
            raise KeyboardInterrupt
        return answers
    if not pairs_list:
        return []
    try:
        done = subprocess.run([engine, "--resolve", "-j", str(max(1, jobs)), "/dev/stdin"],
                              input="".join(lines).encode("utf-8"), capture_output=True,
                              timeout=600, start_new_session=True)
    except subprocess.TimeoutExpired:
        raise SweepError(f"{engine} --resolve did not answer within 600 s") from None
    if stop is not None and stop.requested:
        raise KeyboardInterrupt
    if done.returncode != 0:
        raise SweepError(f"{engine} --resolve failed (exit code {done.returncode}): "
                         f"{done.stderr.decode('utf-8', 'replace').strip()}")
    answers, data, at = [], done.stdout, 0
    while at < len(data):
        end = data.index(b"\n", at)
        index, code, size = (int(field) for field in data[at:end].split(b"\t"))
        text = data[end + 1:end + 1 + size].decode("utf-8")
        at = end + 1 + size
        if index != len(answers):
            raise SweepError(f"{engine} --resolve answered point {index} out of order")
        answers.append((code, text, "") if code == 0 else (code, "", text))
    if len(answers) != len(pairs_list):
        raise SweepError(f"{engine} --resolve answered {len(answers)} of {len(pairs_list)} "
                         f"points")
    return answers


def scenario_hash(text):
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


# ---------------------------------------------------------------------------------------------
# Plan


def swept_columns(sweep):
    """Column names of the swept values: `key`, or `key[0]`, `key[1]`, ... for list values."""
    columns = []
    for parameter in sweep.parameters:
        width = max((len(v) for v in parameter.values if isinstance(v, list)), default=0)
        if width == 0:
            columns.append(parameter.key)
        else:
            columns += [f"{parameter.key}[{i}]" for i in range(width)]
    return columns


def check_base(sweep, aic_sim):
    """Resolves the base scenario with the fixed settings and checks every swept key exists.

    Returns {key: length of the base value} for parameters with `broadcast: true`.
    """
    (code, text, error), = resolve_points(aic_sim, sweep.base, [sweep.fixed], 1)
    if code != 0:
        raise SweepError(f"{sweep.source}: aic-sim does not accept the base scenario {sweep.base}"
                         f" with the fixed settings (exit code {code}):\n{error.strip()}")
    try:
        base_tree = yamlio.loads(text, "aic-sim --print-config")
    except yamlio.YamlError as e:
        raise SweepError(f"cannot read the resolved base scenario: {e}") from None
    lengths = {}
    for parameter in sweep.parameters:
        try:
            value = yamlio.lookup(base_tree, parameter.key)
        except KeyError as e:
            raise SweepError(f"{sweep.source}: parameters.{parameter.key}: {e.args[0]} in the "
                             f"scenario {sweep.base}") from None
        if isinstance(value, dict):
            raise SweepError(f"{sweep.source}: parameters.{parameter.key}: is a whole section "
                             f"of the scenario, not a value")
        if parameter.broadcast is True:
            if not isinstance(value, list):
                raise SweepError(f"{sweep.source}: parameters.{parameter.key}.broadcast: true "
                                 f"needs a list in the base scenario, but it holds {value!r}")
            lengths[parameter.key] = len(value)
    return lengths


def point_pairs(sweep, point, lengths):
    """The (key, value) overrides of one run: the fixed ones, then the swept ones."""
    pairs = list(sweep.fixed)
    for parameter in sweep.parameters:
        pairs.append((parameter.key, parameter.scenario_value(point[parameter.key],
                                                              lengths.get(parameter.key))))
    return pairs


def run_name(index, digest, count):
    width = max(4, len(str(count - 1)))
    return f"{index:0{width}d}-{digest[:10]}"


def make_plan(sweep, aic_sim, out_dir, jobs, stop=None):
    """Resolves every point as aic-sim --print-config does (resolve_points) and writes plan.json and the
    scenario.yaml of each run folder. A point aic-sim rejects becomes a config_error run."""
    lengths = check_base(sweep, aic_sim)
    points = sweep.points()
    pairs = [point_pairs(sweep, point, lengths) for point in points]
    answers = resolve_points(aic_sim, sweep.base, pairs, jobs, stop)

    os.makedirs(os.path.join(out_dir, "runs"), exist_ok=True)
    runs = []
    for i, (point, run_pairs, (code, text, error)) in enumerate(zip(points, pairs, answers)):
        set_text = [[key, yamlio.flow(value)] for key, value in run_pairs]
        if code == 0:
            digest = scenario_hash(text)
            problem = None
        else:
            unresolved = "\n".join([sweep.base] + [f"{k}={v}" for k, v in set_text])
            digest = scenario_hash("unresolved\n" + unresolved)
            problem = error.strip() or f"aic-sim --print-config exited with code {code}"
        runs.append({"index": i, "name": run_name(i, digest, len(points)), "values": point,
                     "set": set_text, "hash": digest, "config_error": problem})
    names = {run["name"] for run in runs}
    for run, (_, text, _) in zip(runs, answers):
        folder = os.path.join(out_dir, "runs", run["name"])
        if not os.path.exists(folder):
            _adopt_moved_run(out_dir, run["name"], run["hash"], names)
        os.makedirs(folder, exist_ok=True)
        if run["config_error"] is None:
            scenario_file = os.path.join(folder, "scenario.yaml")
            if not os.path.exists(scenario_file) or _read_text(scenario_file) != text:
                atomic_write(scenario_file, text, durable=False)  # rewritten if torn
        else:
            record_config_error(folder, run["hash"], answers[run["index"]][0],
                                run["config_error"], pairs=run["set"])

    plan = {"format": PLAN_FORMAT, "version": PLAN_VERSION, "created_utc": utc_now(),
            "aic_sim": aic_sim, "base": sweep.base, "combine": sweep.combine,
            "parameters": [p.key for p in sweep.parameters], "columns": swept_columns(sweep),
            "runs": runs}
    atomic_write(os.path.join(out_dir, "plan.json"), json.dumps(plan, indent=1) + "\n")
    atomic_write(os.path.join(out_dir, "sweep.yaml"),
                 yaml.safe_dump(sweep.to_yaml_dict(), sort_keys=False, width=100))
    return plan


def _read_text(path):
    with open(path, encoding="utf-8") as stream:
        return stream.read()


def _adopt_moved_run(out_dir, name, digest, names):
    """Renames the folder of an earlier run of the same scenario under another index (the
    sweep grew or was reordered), so that it is not run again. Folders that are themselves
    runs of the new plan are left alone."""
    runs_dir = os.path.join(out_dir, "runs")
    for old in sorted(glob.glob(os.path.join(glob.escape(runs_dir), f"*-{digest[:10]}"))):
        if os.path.basename(old) in names:
            continue
        result = read_json(os.path.join(old, "result.json"))
        if isinstance(result, dict) and result.get("hash") == digest:
            os.rename(old, os.path.join(runs_dir, name))
            return


def load_plan(out_dir):
    path = os.path.join(out_dir, "plan.json")
    plan = read_json(path)
    if plan is None:
        if not os.path.exists(path):
            raise SweepError(f"{out_dir}: not a sweep folder (no plan.json)")
        raise SweepError(f"{path}: unreadable or not JSON")
    if plan.get("format") != PLAN_FORMAT or plan.get("version") != PLAN_VERSION:
        raise SweepError(f"{path}: not an {PLAN_FORMAT} version {PLAN_VERSION} file")
    return plan


# ---------------------------------------------------------------------------------------------
# One run


def run_folder(out_dir, run):
    return os.path.join(out_dir, "runs", run["name"])


def read_result(out_dir, run):
    """The result.json of a run if it belongs to the run's current scenario, else None."""
    result = read_json(os.path.join(run_folder(out_dir, run), "result.json"))
    if not isinstance(result, dict) or result.get("hash") != run["hash"]:
        return None
    if result.get("status") not in STATUSES:
        return None
    return result


def is_done(out_dir, run, revision=None):
    """True if the run finished with a final status for exactly this scenario (and, when
    `revision` is given, by a build of that source revision)."""
    result = read_result(out_dir, run)
    if revision is not None and result is not None and \
            result.get("source_revision") != revision:
        return False
    return (result is not None and result["status"] in FINAL_STATUSES
            and os.path.isfile(os.path.join(run_folder(out_dir, run), "trace.h5")))


def start_runs(out_dir, plan, indices, quiet, revision=None):
    """The runs of `indices` still to run, how many have a result already, and the progress
    line, with the rejected and skipped runs said. With `revision`, a result of a build of
    another source revision does not count (the run is to run again)."""
    runs = [plan["runs"][i] for i in indices]
    # Left by an aic-sim or aic-batch killed with an earlier sweep, in every run's folder: a
    # run that has its result may still hold the temporary of a process that died writing it.
    for run in runs:
        folder = run_folder(out_dir, run)
        for name in ("result.json", "log.txt", "trace.h5"):
            remove_abandoned_temporaries(os.path.join(folder, name))
    rejected = [run for run in runs if run["config_error"] is not None]
    todo = [run for run in runs
            if run["config_error"] is None and not is_done(out_dir, run, revision)]
    skipped = len(runs) - len(todo) - len(rejected)
    stale = 0 if revision is None else sum(
        1 for run in todo if is_done(out_dir, run))  # done, but by another build
    progress = Progress(len(runs), skipped + len(rejected), quiet)
    progress.failed = len(rejected)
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


def record_config_error(folder, digest, code, message, pairs):
    with open(os.path.join(folder, "log.txt"), "w", encoding="utf-8") as log:
        log.write("# aic-sim --print-config with\n")
        for key, value in pairs:
            log.write(f"#   --set {key}={value}\n")
        log.write(message + "\n")
    write_result(folder, {"status": "config_error", "exit_code": code, "hash": digest,
                          "status_message": message.splitlines()[-1] if message else "",
                          "started_utc": utc_now(), "elapsed": 0.0})


def write_result(folder, result):
    atomic_write(os.path.join(folder, "result.json"), json.dumps(result, indent=1) + "\n")


def _h5py():
    """h5py with HDF5's automatic error printing off (h5py turns it off when imported; this says
    so where the sweep reads traces): errors arrive as exceptions, reported in one line."""
    import h5py
    silence = getattr(getattr(h5py, "_errors", None), "silence_errors", None)
    if silence is not None:
        silence()
    return h5py


def trace_status(path):
    """(status, status_message) from a trace's root attributes, or (None, why not)."""
    try:
        h5py = _h5py()
        with h5py.File(path, "r") as trace:
            status = trace.attrs.get("status")
            message = trace.attrs.get("status_message", "")
    except (OSError, ValueError) as error:
        return None, f"cannot read {os.path.basename(path)}: {error}"
    if isinstance(status, bytes):
        status = status.decode()
    if isinstance(message, bytes):
        message = message.decode()
    return (str(status) if status is not None else None), str(message)


class Running:
    """An aic-sim process of one run."""

    def __init__(self, out_dir, plan, run):
        self.run = run
        self.folder = run_folder(out_dir, run)
        os.makedirs(self.folder, exist_ok=True)
        for stale in ("result.json", "trace.h5"):
            path = os.path.join(self.folder, stale)
            if os.path.exists(path):
                os.unlink(path)
        # Left by an aic-sim killed with the sweep; aic-sim would remove them too.
        remove_abandoned_temporaries(os.path.join(self.folder, "trace.h5"))
        command = [plan["aic_sim"], plan["base"]]
        for key, value in run["set"]:
            command += ["--set", f"{key}={value}"]
        command += ["-o", "trace.h5", "--quiet"]
        self.log = open(os.path.join(self.folder, "log.txt"), "w", encoding="utf-8")
        self.log.write("# " + " ".join(_quote(c) for c in command) + "\n")
        self.log.write(f"# started {utc_now()} on {os.uname().nodename}\n")
        self.log.flush()
        self.started_utc = utc_now()
        self.started = time.monotonic()
        self.signalled = False
        self.process = subprocess.Popen(command, cwd=self.folder, stdin=subprocess.DEVNULL,
                                        stdout=self.log, stderr=subprocess.STDOUT,
                                        start_new_session=True)

    def interrupt(self):
        self.signalled = True
        _signal_group(self.process, signal.SIGINT)

    def kill(self):
        self.signalled = True
        _signal_group(self.process, signal.SIGKILL)

    def finish(self, code):
        """Records the outcome of the finished process in result.json; returns the result."""
        elapsed = time.monotonic() - self.started
        try:
            self.log.close()
        except OSError:
            pass
        # aic-sim renames its temporary file when it closes the trace; one left behind is
        # from this process killed by a signal.
        leftover = temporary_path(os.path.join(self.folder, "trace.h5"), self.process.pid)
        if os.path.exists(leftover):
            os.unlink(leftover)
        trace = os.path.join(self.folder, "trace.h5")
        status, message = (trace_status(trace) if os.path.exists(trace)
                           else (None, "no trace written"))
        last = _last_log_line(self.folder)
        if code == 0 and status == "completed":
            outcome = "completed"
        elif code == 1 and status in RUN_FAILURES + ("interrupted",):
            outcome = status
        elif code == 1 and status is None and last.startswith("aic-sim: cannot write trace"):
            # The trace could not be written (full disk, I/O error, file-size limit): aic-sim's
            # one line names the reason. Not final: a rerun after the fault is fixed completes.
            outcome, message = "failed", last[len("aic-sim: "):]
        elif code == 2:
            outcome, message = "config_error", _last_log_line(self.folder)
        elif self.signalled:
            outcome = "interrupted"
            how = f"killed by signal {-code}" if code < 0 else f"exit code {code}"
            message = f"stopped by aic-sweep ({how}): {message}" if message else \
                f"stopped by aic-sweep ({how})"
        else:
            outcome = "failed"
            how = f"killed by signal {-code}" if code < 0 else f"exit code {code}"
            found = f"trace status {status!r}" if status else message
            message = f"aic-sim {how}, {found}; {_last_log_line(self.folder)}".rstrip("; ")
        result = {"status": outcome, "exit_code": code, "hash": self.run["hash"],
                  "status_message": message or "", "started_utc": self.started_utc,
                  "elapsed": round(elapsed, 6)}
        write_result(self.folder, result)
        return result


def _quote(word):
    if word and all(c.isalnum() or c in "-_./=,:+[]" for c in word):
        return word
    return "'" + word.replace("'", "'\\''") + "'"


def _signal_group(process, signum):
    try:
        os.killpg(process.pid, signum)
    except (ProcessLookupError, PermissionError):
        pass


def _last_log_line(folder):
    try:
        with open(os.path.join(folder, "log.txt"), encoding="utf-8", errors="replace") as log:
            lines = [line.strip() for line in log if line.strip() and not line.startswith("# ")]
    except OSError:
        return ""
    return lines[-1] if lines else ""


# ---------------------------------------------------------------------------------------------
# Running many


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


def execute(out_dir, plan, indices, jobs, stop, quiet=False):
    """Runs the given runs of the plan, `jobs` at a time; skips runs already done.

    The runs go to one aic-batch process (`jobs` threads) when there is an aic-batch beside the
    plan's aic-sim (batch.py), else to one aic-sim process each.
    When the disk is full (a run's trace, or the sweep's own files, cannot be written for lack
    of space) no further run starts; the runs under way finish. Returns an Outcome.
    """
    from . import batch
    engine = batch.find_engine(plan["aic_sim"])
    if engine is not None:
        return batch.execute(engine, out_dir, plan, indices, jobs, stop, quiet)
    todo, skipped, progress = start_runs(out_dir, plan, indices, quiet)
    running = []
    forwarded = False
    started = 0
    disk_full = None

    def stop_for_full_disk(why):
        nonlocal disk_full
        if disk_full is None:
            disk_full = why
            todo.clear()
            if not quiet:
                progress.update(f"aic-sweep: {why}; starting no more runs"
                                + (f", waiting for {len(running)} under way" if running else ""),
                                finished=True)

    try:
        while todo or running:
            if stop.requested and not forwarded:
                forwarded = True
                todo.clear()
                for r in running:
                    r.interrupt()
                if running and not quiet:
                    progress.update(f"aic-sweep: stopping; waiting for {len(running)} "
                                    f"runs to stop")
            if forwarded and running and (stop.count > 1 or
                                          time.monotonic() - stop.first > INTERRUPT_GRACE):
                for r in running:
                    r.kill()
            while todo and len(running) < jobs and not stop.requested:
                run = todo.pop(0)
                try:
                    running.append(Running(out_dir, plan, run))
                except OSError as error:
                    if not is_disk_full(error):
                        raise
                    stop_for_full_disk(f"run {run['name']}: cannot write its files: "
                                       f"{error.strerror.lower()}")
                    break
                started += 1
                progress.running = len(running)
                progress.update()
            for r in list(running):
                code = r.process.poll()
                if code is None:
                    continue
                running.remove(r)
                try:
                    result = r.finish(code)
                except OSError as error:
                    if not is_disk_full(error):
                        raise
                    # No result.json: the run counts as not run and is run again on resume.
                    result = {"status": "failed", "status_message":
                              f"cannot record the result: {error.strerror.lower()}"}
                progress.running = len(running)
                progress.done += 1
                note = None
                if result["status"] != "completed":
                    progress.failed += 1
                    progress.diverged += result["status"] == "diverged"
                    progress.singular += result["status"] == "singular"
                    note = (f"aic-sweep: run {r.run['name']}: {result['status']}: "
                            f"{result['status_message']}")
                progress.update(note, finished=True)
                if result["status"] == "failed" and is_disk_full(result["status_message"]):
                    stop_for_full_disk(f"the disk is full (run {r.run['name']}: "
                                       f"{result['status_message']})")
            time.sleep(0.02)
    finally:
        for r in running:  # only reached on an unexpected exception
            r.kill()
            r.finish(r.process.wait())
        progress.close()
    return Outcome(started, skipped, stop.requested, disk_full)


# ---------------------------------------------------------------------------------------------
# Results table


def read_summary(path):
    """[(column, value)] of the /summary group of a trace; vectors become name[i]."""
    import numpy
    h5py = _h5py()
    columns = []
    with h5py.File(path, "r") as trace:
        if "summary" not in trace:
            return columns
        group = trace["summary"]
        # h5py's low-level calls for the float datasets (every metric is one): a third of the
        # time of the high-level `group[name][()]`, which a table of many runs adds up.
        for raw in group.id:
            name = raw.decode("utf-8") if isinstance(raw, bytes) else raw
            kind = h5py.h5g.get_objinfo(group.id, raw).type
            if kind != h5py.h5g.DATASET:
                continue
            dataset = h5py.h5d.open(group.id, raw)
            if dataset.dtype.kind == "f":
                array = numpy.empty(dataset.shape, dtype=numpy.float64)
                dataset.read(h5py.h5s.ALL, h5py.h5s.ALL, array)
            else:
                array = numpy.asarray(group[name][()])
            if array.ndim == 0:
                columns.append((name, _scalar(array.item())))
            else:
                for i, item in enumerate(array.reshape(-1).tolist()):
                    columns.append((f"{name}[{i}]", _scalar(item)))
    return columns


def _scalar(value):
    if isinstance(value, bytes):
        return value.decode()
    return value


# Summary metrics that count things: written as integers (a float64 in the trace).
COUNT_COLUMNS = ("steps",)


def format_cell(value, column=None):
    """The text of one cell. A metric without a value (NaN in the trace, e.g. the contact
    force of a run that never touched anything) is an empty cell; counts are integers."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if math.isnan(value):
            return ""
        if column in COUNT_COLUMNS and value.is_integer():
            return str(int(value))
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, (list, dict)):
        return yamlio.flow(value)
    return str(value)


def swept_cells(plan, run):
    cells = {}
    for key in plan["parameters"]:
        value = run["values"][key]
        if isinstance(value, list):
            for i, item in enumerate(value):
                cells[f"{key}[{i}]"] = item
        else:
            cells[key] = value
    return cells


def summary_columns(summary):
    """[(column, value)] of the "summary" of a result.json, as read_summary gives them from the
    trace: vectors become name[i], null (NaN in the trace) is None."""
    columns = []
    for name, value in summary.items():
        if isinstance(value, list):
            columns.extend((f"{name}[{i}]", item) for i, item in enumerate(value))
        else:
            columns.append((name, value))
    return columns


def build_table(out_dir, plan, from_traces=False):
    """(header, rows, status counts) of the results table; rows are lists of cells.

    A run's metrics come from the "summary" of its result.json, which aic-batch writes from the
    values it wrote to the trace's /summary, when there is one and the trace is there; otherwise,
    and for every run when `from_traces`, from the trace itself (a trace that cannot be read is
    said in the run's row)."""
    fixed_columns = ["run", "run_dir"] + plan["columns"] + ["status", "exit_code",
                                                            "status_message"]
    metric_columns = []
    records = []
    counts = {status: 0 for status in STATUSES}
    for run in plan["runs"]:
        record = {"run": run["index"], "run_dir": f"runs/{run['name']}"}
        record.update(swept_cells(plan, run))
        result = read_result(out_dir, run)
        metrics = []
        if result is None:
            record.update(status="not_run", exit_code=None, status_message="")
        else:
            record.update(status=result["status"], exit_code=result["exit_code"],
                          status_message=result.get("status_message", ""))
            trace = os.path.join(run_folder(out_dir, run), "trace.h5")
            summary = result.get("summary")
            if not from_traces and isinstance(summary, dict) and os.path.exists(trace):
                metrics = summary_columns(summary)
            elif os.path.exists(trace):
                try:
                    metrics = read_summary(trace)
                except (OSError, ValueError, KeyError) as error:
                    if record["status"] in FINAL_STATUSES:
                        record["status"] = "failed"
                    record["status_message"] = f"cannot read the summary of trace.h5: {error}"
        for column, value in metrics:
            if column not in metric_columns:
                metric_columns.append(column)
            record[column] = value
        counts[record["status"]] += 1
        records.append(record)
    header = fixed_columns + metric_columns
    rows = [[record.get(column) for column in header] for record in records]
    return header, rows, counts


def write_table(out_dir, plan, from_traces=False):
    """Writes OUT/results.csv atomically; returns the status counts."""
    header, rows, counts = build_table(out_dir, plan, from_traces)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    for row in rows:
        writer.writerow([format_cell(cell, column) for cell, column in zip(row, header)])
    atomic_write(os.path.join(out_dir, "results.csv"), buffer.getvalue())
    return counts


def describe_counts(counts):
    return ", ".join(f"{n} {status}" for status, n in counts.items() if n)
