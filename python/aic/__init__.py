"""aic in Python: load a scenario, run it in this process, analyse its traces.

    import aic
    scenario = aic.load("configs/paper/test1_unconstrained.yaml",
                        {"simulation.duration": 2.0})
    result = aic.run(scenario)          # the C++ run, without the GIL
    result.status, result.summary["rms_impedance_error"]
    result.traces["/error/impedance"]   # numpy, a view of the run's own buffer
    result.to_xarray("error")           # as xarray.open_dataset(trace, group="error")
    result.write("run.h5")              # the file aic-sim writes

    table = aic.run_batch([(scenario, {"controller.proportional_gain": [k, k]})
                           for k in (5000.0, 15000.0)], jobs=2)   # pandas.DataFrame

    controller = aic.Controller(scenario)   # a sampled scenario's controller, for one's own loop
    torque = controller.update(t, q, qd, contact_force)

See docs/python.md.
"""

import json
import os
import re

__all__ = ["ConfigError", "Scenario", "Result", "Controller", "Plant", "load", "run", "run_batch",
           "trace_format_version", "__version__"]


class ConfigError(ValueError):
    """A scenario the loader (or the run's validation) refuses.

    str(error) is the loader's message, one problem a line ("SOURCE:LINE:COL: dotted.key: what
    is wrong"); `problems` holds the lines, `keys` the dotted key of each (the first is `key`).
    """

    def __init__(self, problems, prefixes=()):
        self.problems = list(problems)
        self.keys = [_key_of(p, prefixes) for p in self.problems]
        self.key = self.keys[0] if self.keys else None
        super().__init__("\n".join(self.problems))


def _key_of(problem, prefixes):
    text = problem
    for prefix in sorted(prefixes, key=len, reverse=True):
        if text.startswith(prefix + ":"):
            text = re.sub(r"^\d+:\d+:\s*", "", text[len(prefix) + 1:].lstrip())
            break
    return text.split(": ", 1)[0]


from . import _aic  # noqa: E402  (after ConfigError, which its errors raise)

Scenario = _aic.Scenario
Result = _aic.Result
Controller = _aic.Controller
Plant = _aic.Plant
trace_format_version = _aic.trace_format_version
__version__ = _aic.version


def _plain(value):
    """numpy scalars and arrays (and tuples) as the JSON the loader reads as YAML."""
    if hasattr(value, "tolist"):
        return value.tolist()
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def _yaml_value(value):
    # JSON is YAML: numbers (Python writes floats to read back exactly), strings, lists, maps.
    return json.dumps(_plain(value), allow_nan=False)


def _override_list(overrides):
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return [f"{key}={_yaml_value(value)}" for key, value in overrides.items()]
    if isinstance(overrides, str):
        raise TypeError("overrides: expected a dict {dotted.key: value} or a list of "
                        "'dotted.key=VALUE' strings, got a string")
    out = []
    for item in overrides:
        if not isinstance(item, str) or "=" not in item:
            raise TypeError(f"overrides: expected 'dotted.key=VALUE', got {item!r}")
        out.append(item)
    return out


def load(source, overrides=None):
    """The scenario of a YAML file (a path) or of a dict of the file's keys, with `overrides`
    ({dotted.key: value} or ["dotted.key=VALUE", ...], VALUE as YAML), through the loader's
    checks: aic-sim's `--set`. A dict's relative file names are relative to the working folder.
    Raises ConfigError naming the keys."""
    items = _override_list(overrides)
    prefixes = [f"--set {item}" for item in items]
    try:
        if isinstance(source, dict):
            try:
                text = json.dumps(_plain(source), indent=1, allow_nan=False)
            except (TypeError, ValueError) as e:
                raise TypeError(f"scenario dict: {e}") from None
            return _aic.parse(text, "dict", items)
        if isinstance(source, (str, os.PathLike)):
            path = os.fspath(source)
            return _aic.load_file(path, items)
        raise TypeError(f"aic.load: expected a path or a dict, got {type(source).__name__}")
    except ConfigError as e:
        names = prefixes + (["dict"] if isinstance(source, dict) else [os.fspath(source)])
        raise ConfigError(e.problems, names) from None


def run(scenario):
    """Runs a Scenario (or a path or dict, loaded first) in this process and returns its Result:
    .status, .message, .summary, .traces (numpy views), .to_xarray(group), .write(path)."""
    if not isinstance(scenario, Scenario):
        scenario = load(scenario)
    return _aic.run(scenario)


def _point_of(point):
    """(source, overrides) of a point of run_batch: a Scenario, a path or dict, or a pair of one
    of those (a Scenario only without overrides) and its overrides."""
    if isinstance(point, tuple):
        if len(point) != 2:
            raise TypeError(f"run_batch: a point is a scenario or (scenario, overrides), got a "
                            f"tuple of {len(point)}")
        return point
    return point, None


def _progress_bar(total, enabled):
    """A tqdm bar over the runs, or None: progress off, or tqdm (python3-tqdm) not installed."""
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm(total=total, unit="run", desc="aic.run_batch")


def _row(index, overrides, outcome):
    """One row of run_batch's table: the point, its overrides (one column a key), the run's
    status and message, then every summary metric (steps and final_time among them; a
    vector-valued one as NAME[i] columns). An outcome that holds a verdict has it in a column
    right after status."""
    row = {"point": index}
    if isinstance(overrides, dict):
        row.update({key: _plain(value) for key, value in overrides.items()})
    row["status"] = outcome["status"]
    if "verdict" in outcome:  # the run's verdict, when the engine judges one
        row["verdict"] = outcome["verdict"]
    row["message"] = outcome["message"]
    for name, value in outcome["summary"].items():
        if isinstance(value, (list, tuple)):
            for i, v in enumerate(value):
                row[f"{name}[{i}]"] = v
        else:
            row[name] = value
    # The summary's own steps (a float64, as in the trace) when it has them.
    row.setdefault("steps", outcome.get("steps"))
    row.setdefault("final_time", outcome.get("final_time"))
    return row


def run_batch(points, jobs=None, progress=True):
    """Runs many points on `jobs` threads of aic's batch engine (default: the cores this process
    may use), without the GIL and without traces, and returns one pandas.DataFrame, a row per
    point in their order (see _row: point, the overrides, status, message, the summary
    metrics).

    A point is what aic.load takes (a path or a dict) or a Scenario, or a pair (that, overrides)
    with overrides as aic.load takes them. A point that the loader or the run's validation
    refuses is a row of status config_error with the loader's message; the others run. A tqdm
    progress bar (python3-tqdm) is shown unless progress is False or tqdm is not installed.
    Ctrl-C stops the batch: no run starts, the running ones stop, the engine's threads end, and
    KeyboardInterrupt is raised."""
    if jobs is None:
        jobs = _aic.available_cores()
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ValueError(f"jobs: must be an integer ≥ 1, got {jobs!r}")
    import pandas

    pairs = [_point_of(p) for p in points]
    scenarios, runs, refused = [], [], {}
    for i, (source, overrides) in enumerate(pairs):
        if isinstance(source, Scenario):
            if overrides:
                raise TypeError(f"run_batch: point {i}: overrides need a path or a dict, not a "
                                f"loaded Scenario")
            scenarios.append(source)
            runs.append(i)
            continue
        try:
            scenarios.append(load(source, overrides))
            runs.append(i)
        except ConfigError as e:
            refused[i] = {"status": "config_error", "message": str(e), "summary": {}}
    outcomes = dict(refused)
    bar = _progress_bar(len(pairs), progress)
    try:
        if bar is not None and refused:
            bar.update(len(refused))
        ran = _aic.run_batch(scenarios, min(jobs, max(1, len(scenarios))),
                             None if bar is None else bar.update)
    finally:
        if bar is not None:
            bar.close()
    outcomes.update(zip(runs, ran))
    rows = [_row(i, pairs[i][1], outcomes[i]) for i in range(len(pairs))]
    columns = None if rows else ["point", "status", "message", "steps", "final_time"]
    return pandas.DataFrame(rows, columns=columns)  # index i: point i


def _group_of(path):
    return path.rsplit("/", 1)[0].lstrip("/")


def _to_xarray(self, group=None):
    """The traces as xarray.Dataset, as xarray.open_dataset(trace, engine="h5netcdf",
    group=group) reads the file .write() writes: group None (the root: the time coordinate and
    the file's attributes) or one of .groups ("joint", "error", ...), each variable indexed by
    time, with its labelled column dimension, its units and description."""
    import numpy
    import xarray

    channels = self.channels
    traces = self.traces
    if not channels:
        raise ValueError("the run kept no traces (output.content summary)")
    wanted = "" if group is None else group.strip("/")
    groups = self.groups
    if wanted and wanted not in groups:
        raise KeyError(f"no trace group {group!r}; the groups are {', '.join(groups)}")
    time_channel = next(c for c in channels if c["path"] == "/time")
    coords = {"time": ("time", traces["/time"],
                       {"units": time_channel["units"],
                        "description": time_channel["description"]})}
    variables = {}
    for c in channels:
        if c["path"] == "/time" or _group_of(c["path"]) != wanted:
            continue
        name = c["path"].rsplit("/", 1)[1]
        attrs = {"units": c["units"], "description": c["description"]}
        if c["vector_valued"]:
            dimension = c["dimension"]
            coords[dimension] = (dimension, numpy.array(c["labels"], dtype=object))
            variables[name] = (("time", dimension), traces[c["path"]], attrs)
        else:
            variables[name] = (("time",), traces[c["path"]], attrs)
    attrs = dict(self.attributes) if wanted == "" else {}
    return xarray.Dataset(variables, coords=coords, attrs=attrs)


def _groups(self):
    """The trace groups that hold channels, in the order of the channels."""
    seen = []
    for c in self.channels:
        g = _group_of(c["path"])
        if g and g not in seen:
            seen.append(g)
    return seen


def _repr(self):
    return (f"<aic.Result {self.status}: {self.rows} rows to t = {self.final_time:g} s, "
            f"{len(self.channels)} channels>")


Result.to_xarray = _to_xarray
Result.groups = property(_groups)
Result.__repr__ = _repr
