"""The sweep folder: where its files are, and reading what they hold.

Layout of a sweep folder OUT:

    OUT/plan.json                 every run: index, folder, swept values, --set arguments, hash
    OUT/sweep.yaml                the sweep definition with every value listed
    OUT/runs/0007-<hash>/         one folder per run, <hash> = start of the scenario's SHA-256
        scenario.yaml             `aic-sim --print-config` output (the resolved scenario)
        trace.h5                  the HDF5 trace (docs/hdf5-format.md)
        log.txt                   the run's aic-sim command line, and what aic-sim would print
        result.json               written last, by aic-batch: status, exit code, hash of the
                                  scenario, source revision and the values of the trace's
                                  /summary
    OUT/results.csv               one row per run (written atomically)
    OUT/points.csv                with replicates or random draws: one row per point, the
                                  statistics of its runs (table.py)

plan.py writes plan.json, sweep.yaml and scenario.yaml; aic-batch (engine.py) writes the rest of
a run's folder; table.py writes results.csv.
"""

import os

from . import files
from .errors import SweepError

PLAN_FORMAT = "aic-sweep-plan"
PLAN_VERSION = 1
# A rerun would give the same result.
FINAL_STATUSES = ("completed", "diverged", "singular", "plant_error")
STATUSES = ("completed", "diverged", "singular", "plant_error", "interrupted", "config_error",
            "failed", "not_run")
RUN_FILES = ("result.json", "log.txt", "trace.h5")


def run_folder(out_dir, run):
    return os.path.join(out_dir, "runs", run["name"])


def load_plan(out_dir):
    path = os.path.join(out_dir, "plan.json")
    plan = files.read_json(path)
    if plan is None:
        if not os.path.exists(path):
            raise SweepError(f"{out_dir}: not a sweep folder (no plan.json)")
        raise SweepError(f"{path}: unreadable or not JSON")
    if plan.get("format") != PLAN_FORMAT or plan.get("version") != PLAN_VERSION:
        raise SweepError(f"{path}: not an {PLAN_FORMAT} version {PLAN_VERSION} file")
    return plan


def read_result(out_dir, run):
    """The result.json of a run if it belongs to the run's current scenario, else None."""
    result = files.read_json(os.path.join(run_folder(out_dir, run), "result.json"))
    if not isinstance(result, dict) or result.get("hash") != run["hash"]:
        return None
    if result.get("status") not in STATUSES:
        return None
    return result


def is_current(result, revision):
    """True if `result` was recorded by a build of source revision `revision` (any build when
    `revision` is None)."""
    return result is not None and (revision is None or result.get("source_revision") == revision)


def is_done(out_dir, run, revision=None):
    """True if the run finished with a final status for exactly this scenario (and, when
    `revision` is given, by a build of that source revision)."""
    result = read_result(out_dir, run)
    return (is_current(result, revision) and result["status"] in FINAL_STATUSES
            and os.path.isfile(os.path.join(run_folder(out_dir, run), "trace.h5")))
