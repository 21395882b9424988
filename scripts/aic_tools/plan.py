"""Planning a sweep: every point resolved as aic-sim resolves it (one `aic-batch --resolve`),
named by the hash of its resolved scenario, written to OUT/plan.json with the scenario.yaml of
each run folder (folder.py describes the layout)."""

import difflib
import glob
import hashlib
import json
import os

import yaml

from . import files, folder, programs, yamlio
from .errors import SweepError


def scenario_hash(text):
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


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
    """Resolves the base scenario with the fixed settings and checks every swept key: a key of
    the base, or one of the scenario schema that the base leaves out (aic-sim's loader then
    judges each point), never a whole section or a key the schema does not have.

    Returns {key: length of the base value} for parameters with `broadcast: true`.
    """
    (code, text, error), = programs.resolve_points(aic_sim, sweep.base, [sweep.fixed], 1)
    if code != 0:
        raise SweepError(f"{sweep.source}: aic-sim does not accept the base scenario {sweep.base}"
                         f" with the fixed settings (exit code {code}):\n{error.strip()}")
    try:
        base_tree = yamlio.loads(text, "aic-sim --print-config")
    except yamlio.YamlError as e:
        raise SweepError(f"cannot read the resolved base scenario: {e}") from None
    lengths = {}
    schema = None
    for parameter in sweep.parameters:
        where = f"{sweep.source}: parameters.{parameter.key}"
        try:
            value = yamlio.lookup(base_tree, parameter.key)
        except KeyError:
            if schema is None:
                schema = programs.scenario_schema(aic_sim)
            _check_schema_key(parameter.key, schema, where)
            if parameter.broadcast is True:
                raise SweepError(f"{where}.broadcast: true takes the length of the key's value "
                                 f"in the base scenario, but {sweep.base} leaves it out: give "
                                 f"the length (broadcast: N)") from None
            continue
        if isinstance(value, dict):
            raise SweepError(f"{where}: is a whole section of the scenario, not a value")
        if parameter.broadcast is True:
            if not isinstance(value, list):
                raise SweepError(f"{where}.broadcast: true needs a list in the base scenario, "
                                 f"but it holds {value!r}")
            lengths[parameter.key] = len(value)
    return lengths


def _check_schema_key(key, schema, where):
    """A SweepError unless `key` is a key of the scenario schema (a value, not a section), with
    the nearest key of the schema as a hint."""
    if key in schema:
        return
    if any(other.startswith(key + ".") for other in schema):
        raise SweepError(f"{where}: is a whole section of the scenario, not a value")
    close = difflib.get_close_matches(key, list(schema), n=1)
    hint = f" (did you mean '{close[0]}'?)" if close else ""
    raise SweepError(f"{where}: not a key of the scenario{hint}; aic-sim --print-schema lists "
                     f"every key")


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
    """Resolves every point (programs.resolve_points) and writes plan.json and the
    scenario.yaml of each run folder. A point aic-sim rejects is planned with its reason in
    "config_error"; aic-batch records it (engine.record_rejected)."""
    lengths = check_base(sweep, aic_sim)
    points = sweep.points()
    pairs = [point_pairs(sweep, point, lengths) for point in points]
    answers = programs.resolve_points(aic_sim, sweep.base, pairs, jobs, stop)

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
        run_dir = folder.run_folder(out_dir, run)
        if not os.path.exists(run_dir):
            _adopt_moved_run(out_dir, run["name"], run["hash"], names)
        os.makedirs(run_dir, exist_ok=True)
        if run["config_error"] is None:
            scenario_file = os.path.join(run_dir, "scenario.yaml")
            if not os.path.exists(scenario_file) or _read_text(scenario_file) != text:
                files.atomic_write(scenario_file, text, durable=False)  # rewritten if torn

    plan = {"format": folder.PLAN_FORMAT, "version": folder.PLAN_VERSION,
            "created_utc": files.utc_now(), "aic_sim": aic_sim, "base": sweep.base,
            "combine": sweep.combine, "parameters": [p.key for p in sweep.parameters],
            "columns": swept_columns(sweep), "runs": runs,
            # The runs of one point (points.csv): the same values of every swept key but these.
            "replicate": sweep.replicate.key if sweep.replicate is not None else None,
            "random": [p.key for p in sweep.parameters if p.random]}
    files.atomic_write(os.path.join(out_dir, "plan.json"), json.dumps(plan, indent=1) + "\n")
    files.atomic_write(os.path.join(out_dir, "sweep.yaml"),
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
        result = files.read_json(os.path.join(old, "result.json"))
        if isinstance(result, dict) and result.get("hash") == digest:
            os.rename(old, os.path.join(runs_dir, name))
            return
