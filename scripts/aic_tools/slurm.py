"""Submitting a sweep as one Slurm job array, and the tasks of that array.

`aic-sweep slurm` plans the sweep on the submitting machine (as the local path does), then
writes into OUT/slurm/:

    array-N.sbatch     the job array: task t runs chunk t of the runs listed in array-N.runs
    array-N.runs       JSON: the run indices still to do and the number of tasks
    collect-N.sbatch   a one-task job, started after the array ends, that writes results.csv
    logs/              Slurm's stdout/stderr of each task
    jobs.json          the job ids of every submission

N counts the submissions of this sweep folder (resubmitting after an interruption only lists the
runs that have no final result yet).
"""

import json
import math
import os
import shlex
import subprocess
import sys
import time

from . import files, folder
from .errors import SweepError

MAX_ARRAY_TASKS = 1000  # Slurm's default MaxArraySize is 1001 (indices 0-1000)


def chunk(items, tasks, task):
    """The contiguous share of `items` of task `task` out of `tasks` (sizes differ by <= 1)."""
    size, extra = divmod(len(items), tasks)
    begin = task * size + min(task, extra)
    end = begin + size + (1 if task < extra else 0)
    return items[begin:end]


def _script_path():
    return os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "aic-sweep")


def _next_submission(slurm_dir):
    number = 1
    while os.path.exists(os.path.join(slurm_dir, f"array-{number}.sbatch")):
        number += 1
    return number


def sbatch_lines(options):
    """#SBATCH lines common to both jobs, from the command-line options."""
    lines = []
    for flag, value in (("--partition", options.partition), ("--account", options.account),
                        ("--qos", options.qos), ("--time", options.time),
                        ("--mem", options.mem)):
        if value:
            lines.append(f"#SBATCH {flag}={value}")
    for extra in options.sbatch_arg or []:
        lines.append(f"#SBATCH {extra}")
    return lines


def write_scripts(out_dir, plan, pending, options):
    """Writes array-N.sbatch and array-N.runs; returns (number, array script, tasks)."""
    slurm_dir = os.path.join(out_dir, "slurm")
    os.makedirs(os.path.join(slurm_dir, "logs"), exist_ok=True)
    number = _next_submission(slurm_dir)
    wanted = options.tasks or len(pending)
    if getattr(options, "points_per_task", None):
        wanted = math.ceil(len(pending) / options.points_per_task)
    tasks = min(wanted, len(pending), MAX_ARRAY_TASKS)
    limit = max(1, min(options.limit, tasks))
    runs_file = os.path.join(slurm_dir, f"array-{number}.runs")
    files.atomic_write(runs_file, json.dumps({"runs": pending, "tasks": tasks}) + "\n")
    per_task = math.ceil(len(pending) / tasks)
    python, script = sys.executable, _script_path()
    out = os.path.abspath(out_dir)
    lines = [
        "#!/bin/bash",
        f"# aic-sweep job array {number} of the sweep in {out}",
        f"# {len(pending)} runs in {tasks} tasks (at most {per_task} each), at most {limit} "
        f"tasks at a time.",
        "# Each task runs its chunk of the runs listed in the .runs file beside this script,",
        "# skipping runs that already have a result for the same scenario. Resubmit with",
        "# `aic-sweep slurm` after an interruption; build the table with `aic-sweep collect`.",
        f"#SBATCH --job-name={options.job_name}",
        f"#SBATCH --array=0-{tasks - 1}%{limit}",
        "#SBATCH --nodes=1",
        "#SBATCH --ntasks=1",
        f"#SBATCH --cpus-per-task={options.cpus_per_task}",
        f"#SBATCH --chdir={out}",
        f"#SBATCH --output={out}/slurm/logs/array-{number}-%A_%a.out",
        *sbatch_lines(options),
        "set -eu",
        f"exec {shlex.quote(python)} {shlex.quote(script)} task {shlex.quote(out)} \\",
        f"  --runs-file {shlex.quote(runs_file)} --task \"$SLURM_ARRAY_TASK_ID\" "
        f"-j \"${{SLURM_CPUS_PER_TASK:-1}}\"",
        "",
    ]
    array_script = os.path.join(slurm_dir, f"array-{number}.sbatch")
    files.atomic_write(array_script, "\n".join(lines))
    return number, array_script, tasks


def write_collect_script(out_dir, number, array_job, options):
    out = os.path.abspath(out_dir)
    lines = [
        "#!/bin/bash",
        f"# Builds {out}/results.csv once job array {array_job} has ended (in any state).",
        f"#SBATCH --job-name={options.job_name}-collect",
        f"#SBATCH --dependency=afterany:{array_job}",
        "#SBATCH --nodes=1",
        "#SBATCH --ntasks=1",
        "#SBATCH --cpus-per-task=1",
        f"#SBATCH --chdir={out}",
        f"#SBATCH --output={out}/slurm/logs/collect-{number}-%j.out",
        *[line for line in sbatch_lines(options) if not line.startswith("#SBATCH --mem")],
        "set -eu",
        f"exec {shlex.quote(sys.executable)} {shlex.quote(_script_path())} collect "
        f"{shlex.quote(out)}",
        "",
    ]
    path = os.path.join(out_dir, "slurm", f"collect-{number}.sbatch")
    files.atomic_write(path, "\n".join(lines))
    return path


def sbatch(script):
    """Submits a batch script; returns the job id."""
    try:
        done = subprocess.run(["sbatch", "--parsable", script], capture_output=True, text=True,
                              stdin=subprocess.DEVNULL, timeout=120, start_new_session=True)
    except FileNotFoundError:
        raise SweepError("sbatch not found: Slurm's client commands must be on PATH") \
            from None
    except subprocess.TimeoutExpired:
        raise SweepError(f"sbatch {script} did not answer within 120 s") from None
    if done.returncode != 0:
        raise SweepError(f"sbatch {script} failed (exit code {done.returncode}): "
                                 f"{done.stderr.strip()}")
    job = done.stdout.strip().split(";")[0]
    if not job.isdigit():
        raise SweepError(f"sbatch {script}: unexpected answer {done.stdout.strip()!r}")
    return job


def jobs_alive(job_ids):
    """True while squeue still lists any task of the given jobs."""
    done = subprocess.run(["squeue", "-h", "-j", ",".join(job_ids), "-o", "%i"],
                          capture_output=True, text=True, stdin=subprocess.DEVNULL, timeout=120,
                          start_new_session=True)
    if done.returncode != 0:
        if "Invalid job id" in done.stderr:
            return False  # purged from the controller: finished long ago
        raise SweepError(f"squeue failed (exit code {done.returncode}): "
                                 f"{done.stderr.strip()}")
    return bool(done.stdout.strip())


def scancel(job_ids):
    subprocess.run(["scancel", *job_ids], stdin=subprocess.DEVNULL, timeout=120)


def record_jobs(out_dir, entry):
    path = os.path.join(out_dir, "slurm", "jobs.json")
    jobs = files.read_json(path) or []
    jobs.append(entry)
    files.atomic_write(path, json.dumps(jobs, indent=1) + "\n")


def finished_since(out_dir, plan, indices, since):
    count = 0
    for i in indices:
        path = os.path.join(folder.run_folder(out_dir, plan["runs"][i]), "result.json")
        try:
            if os.path.getmtime(path) >= since:
                count += 1
        except OSError:
            pass
    return count


def wait(out_dir, plan, job_ids, pending, since, stop, quiet):
    """Polls squeue until the jobs end; Ctrl-C cancels them. Returns False if cancelled."""
    last = None
    while True:
        alive = stop.requested or jobs_alive(job_ids)
        if not alive:
            break
        if stop.requested:
            scancel(job_ids)
            sys.stderr.write(f"\naic-sweep: cancelled jobs {' '.join(job_ids)}; resubmit "
                             f"with the same command to finish the sweep\n")
            return False
        finished = finished_since(out_dir, plan, pending, since)
        line = f"aic-sweep: jobs {','.join(job_ids)}: {finished}/{len(pending)} runs finished"
        if not quiet and line != last:
            if sys.stderr.isatty():
                sys.stderr.write("\r\033[K" + line)
            else:
                sys.stderr.write(line + "\n")
            sys.stderr.flush()
            last = line
        for _ in range(20):
            if stop.requested:
                break
            time.sleep(0.1)
    if not quiet and last is not None and sys.stderr.isatty():
        sys.stderr.write("\n")
    return True
