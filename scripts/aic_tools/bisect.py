"""aic-sweep bisect: the largest (or smallest) value of one scenario key at which the verdict
still holds, found by bisection to a tolerance (docs/sweeps.md).

Each value tried is a small sweep of its own, OUT/steps/KEY=VALUE/ (the runs of the sweep
definition with KEY set to the value, times its replicates), planned and run as `aic-sweep run`
would (a rerun reuses the runs already done). The verdict holds at a value when at least the
required fraction of its runs pass. The search assumes one boundary: the verdict holds on one
side of it and fails on the other.
"""

import json
import math
import os
import sys

from . import engine, files, plan as planmod, table
from .errors import SweepError


class Interrupted(Exception):
    """Ctrl-C while a value's runs were under way; the runs done are kept for a rerun."""


def _tidy(value):
    return float(f"{float(value):.15g}")


class Search:
    """The values of the bisection: integers (an integer key, or a grid of multiples of
    `grid`) or real numbers (halved until the bracket is within `tolerance`)."""

    def __init__(self, low, high, tolerance=None, grid=None):
        # Integer ends without a tolerance: an integer key (a delay in samples).
        self.integer = (grid is None and tolerance is None and isinstance(low, int)
                        and isinstance(high, int))
        self.grid = grid
        if grid is not None:
            self.low, self.high = round(low / grid), round(high / grid)
            for given, index in ((low, self.low), (high, self.high)):
                if not math.isclose(index * grid, given, rel_tol=1e-9, abs_tol=1e-15):
                    raise SweepError(f"--low/--high {given}: not a multiple of --grid {grid}")
        else:
            self.low, self.high = low, high
        if not self.low < self.high:
            raise SweepError(f"--low {low} must be below --high {high}")
        if not (self.integer or grid is not None):
            if tolerance is None or not (tolerance > 0 and math.isfinite(tolerance)):
                raise SweepError("a real-valued key needs --tolerance > 0 (or --grid, or "
                                 "integer --low and --high)")
        self.tolerance = tolerance

    def value(self, index):
        """The scenario value of a point of the search."""
        if self.grid is not None:
            return _tidy(index * self.grid)
        return index

    def middle(self, a, b):
        """The point between a and b to try next, or None when they are close enough."""
        if self.integer or self.grid is not None:
            return None if abs(b - a) <= 1 else (a + b) // 2
        if abs(b - a) <= self.tolerance:
            return None
        return _tidy((a + b) / 2)


def step_folder(out_dir, key, value):
    return os.path.join(out_dir, "steps", f"{key}={value!r}")


def evaluate(sweep_for, key, value, aic_sim, out_dir, jobs, stop, quiet, required,
             lockstep=True):
    """Runs the step sweep of one value; returns its record: runs, judged, passed, fraction,
    holds. A value aic-sim rejects, or a run without criteria, is a SweepError. `lockstep`
    False runs every point alone (engine.execute)."""
    sweep = sweep_for(value)
    folder_path = step_folder(out_dir, key, value)
    plan = planmod.make_plan(sweep, aic_sim, folder_path, jobs, stop)
    rejected = [run for run in plan["runs"] if run["config_error"]]
    if rejected:
        raise SweepError(f"{key}={value!r}: aic-sim rejects the scenario:\n"
                         f"{rejected[0]['config_error']}")
    # One line per value tried (run()), not the progress of each value's runs.
    outcome = engine.execute(folder_path, plan, range(len(plan["runs"])), jobs, stop, True,
                             lockstep=lockstep)
    if outcome.interrupted:
        raise Interrupted()
    if outcome.disk_full:
        raise SweepError(f"stopped: {outcome.disk_full}")
    header, rows, _ = table.build_table(folder_path, plan)
    table.write_table(folder_path, plan)
    verdicts = [dict(zip(header, row))["verdict"] for row in rows]
    statuses = [dict(zip(header, row))["status"] for row in rows]
    if any(v == "no criteria" for v in verdicts):
        raise SweepError("the runs have no verdict criteria: give them in the scenario's verdict "
                         "section, the sweep's verdict or with --verdict")
    for status, verdict in zip(statuses, verdicts):
        if verdict not in ("pass", "fail"):
            raise SweepError(f"{key}={value!r}: a run ended {status} without a verdict; see "
                             f"{folder_path}/results.csv")
    passed = verdicts.count("pass")
    fraction = passed / len(verdicts)
    return {"value": value, "runs": len(verdicts), "passed": passed, "fraction": fraction,
            "holds": fraction >= required - 1e-12, "folder": os.path.relpath(folder_path,
                                                                           out_dir)}


def run(sweep_for, key, search, direction, required, aic_sim, out_dir, jobs, stop, quiet,
        lockstep=True):
    """The bisection; returns the result written to OUT/boundary.json.

    direction "largest": the verdict holds at --low and fails at --high; the result is the
    largest value tried that holds and the smallest above it that fails. "smallest": the
    mirror image (holds at --high, fails at --low)."""
    steps = []

    def holds(index):
        value = search.value(index)
        record = evaluate(sweep_for, key, value, aic_sim, out_dir, jobs, stop, quiet, required,
                          lockstep)
        steps.append(record)
        if not quiet:
            sys.stderr.write(f"aic-sweep bisect: {key} = {value!r}: {record['passed']} of "
                             f"{record['runs']} pass: {'holds' if record['holds'] else 'fails'}\n")
        return record["holds"]

    good, bad = (search.low, search.high) if direction == "largest" else (search.high,
                                                                          search.low)
    result = {"key": key, "direction": direction, "required_pass_fraction": required,
              "low": search.value(search.low), "high": search.value(search.high),
              "tolerance": search.tolerance, "grid": search.grid, "steps": steps}
    good_end, bad_end = ("--low", "--high") if direction == "largest" else ("--high", "--low")
    if not holds(good):
        result.update(found=False, reason=f"the verdict fails at {good_end} "
                      f"{search.value(good)!r} already", last_passing=None,
                      first_failing=search.value(good))
        return result
    if holds(bad):
        result.update(found=False, reason=f"the verdict holds at {bad_end} "
                      f"{search.value(bad)!r} too: the boundary is beyond the range",
                      last_passing=search.value(bad), first_failing=None)
        return result
    while True:
        middle = search.middle(good, bad)
        if middle is None:
            break
        if holds(middle):
            good = middle
        else:
            bad = middle
    result.update(found=True, reason="", last_passing=search.value(good),
                  first_failing=search.value(bad))
    return result


def describe(result):
    key = result["key"]
    if not result["found"]:
        return f"{key}: no boundary found: {result['reason']}"
    word = "largest" if result["direction"] == "largest" else "smallest"
    tried = len(result["steps"])
    return (f"{key}: {word} value where the verdict holds "
            f"({100 * result['required_pass_fraction']:g} % of the runs pass or more): "
            f"{result['last_passing']!r}; bracket [last passing {result['last_passing']!r}, "
            f"first failing {result['first_failing']!r}] after {tried} values tried")


def write(out_dir, result):
    files.atomic_write(os.path.join(out_dir, "boundary.json"),
                       json.dumps(result, indent=1) + "\n")
