"""Finding the aic-sim and aic-batch binaries of a sweep, and asking them: the source revision
they were built from, and what aic-sim would make of each point (`aic-batch --resolve`)."""

import json
import os
import shutil
import subprocess
import sys

from . import yamlio
from .errors import SweepError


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


def engine_candidates(aic_sim):
    """Where the aic-batch of the same build as `aic_sim` is: beside it (installed,
    PREFIX/bin), or in the build tree (build/apps/aic-batch/aic-batch beside
    build/apps/aic-sim/aic-sim)."""
    here = os.path.dirname(os.path.realpath(aic_sim))
    return [os.path.normpath(os.path.join(here, "aic-batch")),
            os.path.normpath(os.path.join(here, os.pardir, "aic-batch", "aic-batch"))]


def find_engine(aic_sim):
    """The aic-batch of the same build as `aic_sim` (engine_candidates), which runs and resolves
    every point of a sweep; a SweepError naming where it was looked for if there is none."""
    candidates = engine_candidates(aic_sim)
    for candidate in candidates:
        if os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            return candidate
    raise SweepError(f"no aic-batch beside {aic_sim} (looked for {' and '.join(candidates)}): "
                     f"aic-sweep runs the points with the aic-batch of the aic-sim's build")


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


def scenario_schema(aic_sim):
    """{dotted key: its entry (type, unit, symbol, presence, default, doc)} of the scenario
    schema, as `aic-sim --print-schema --format json` prints it: every key a scenario may hold,
    whether or not a given scenario holds it. A SweepError saying why when aic-sim cannot tell."""
    try:
        done = subprocess.run([aic_sim, "--print-schema", "--format", "json"],
                              capture_output=True, text=True, timeout=60,
                              stdin=subprocess.DEVNULL)
    except (OSError, subprocess.SubprocessError) as error:
        raise SweepError(f"{aic_sim} --print-schema --format json: cannot run: {error}") from None
    if done.returncode != 0:
        raise SweepError(f"{aic_sim} --print-schema --format json failed (exit code "
                         f"{done.returncode}): {done.stderr.strip()}")
    try:
        keys = json.loads(done.stdout)["keys"]
        if isinstance(keys, dict) and all(isinstance(v, dict) for v in keys.values()):
            return keys
    except (ValueError, KeyError, TypeError):
        pass
    raise SweepError(f"{aic_sim} --print-schema --format json: not the scenario schema")


def points_line(folder, digest, base, overrides, what):
    """One line of an aic-batch points file: FOLDER, HASH, BASE, then KEY=VALUE overrides
    (VALUE as YAML flow text), tab-separated. `what` names the point in the error raised when a
    field holds a tab or a line break (a points file cannot carry them)."""
    fields = [folder, digest, base] + [f"{key}={value}" for key, value in overrides]
    for field in fields:
        if "\t" in field or "\n" in field:
            raise SweepError(f"{what}: a tab or line break in {field!r} cannot be passed to "
                             f"aic-batch")
    return "\t".join(fields) + "\n"


def resolve_points(aic_sim, base, pairs_list, jobs, stop=None):
    """What `aic-sim BASE --set ... --print-config` answers for each list of (key, value)
    overrides: [(exit code, stdout, stderr)], from one `aic-batch --resolve` of the same build
    (one process, `jobs` threads)."""
    engine = find_engine(aic_sim)
    if not pairs_list:
        return []
    lines = [points_line("-", "-", base, [(k, yamlio.flow(v)) for k, v in pairs],
                         f"point {i}") for i, pairs in enumerate(pairs_list)]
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
