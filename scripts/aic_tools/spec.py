"""The sweep definition: which scenario, which keys, which values, and the list of runs.

A sweep file (see docs/sweeps.md):

    base: ../paper/test1_unconstrained.yaml     # scenario, relative to this file
    set:                                        # fixed overrides for every run (optional)
      simulation.duration: 0.5
    combine: product                            # product (default) or zip
    parameters:                                 # dotted scenario key -> values
      controller.proportional_gain:
        values: [5000.0, 15000.0]
        broadcast: 2                            # scalar -> [v, v]; `true`: length from base
      controller.derivative_gain:
        range: {start: 1000.0, stop: 3000.0, num: 3}     # or step: 1000.0; scale: log
      controller.adaptation.kinematic_gain:
        random: {distribution: log-uniform, low: 0.1, high: 10.0, samples: 4, seed: 1}
    verdict:                                    # criteria of every run (optional): the
      max_saturation_fraction: 0.05             # scenario's verdict keys, set on every run
    replicates: 10                              # seeds per point (optional), or
                                                # {count: 10, key: sensors.seed, start: 1}

Every key is checked; an unknown or misspelt one is an error naming it and its line.
"""

import itertools
import math
import os

from . import yamlio


class SpecError(Exception):
    """A sweep definition that cannot be used; the message says what and where."""


TOP_KEYS = ("base", "set", "combine", "parameters", "verdict", "replicates")
REPLICATE_KEYS = ("count", "key", "start")
DEFAULT_REPLICATE_KEY = "sensors.seed"
PARAMETER_KEYS = ("values", "range", "random", "broadcast")
RANGE_KEYS = ("start", "stop", "num", "step", "scale")
RANDOM_KEYS = ("distribution", "low", "high", "samples", "seed")
DISTRIBUTIONS = ("uniform", "log-uniform")


class Parameter:
    """One swept key: its values as given (before broadcasting) and how to broadcast them."""

    def __init__(self, key, values, broadcast=None, random=False, replicate=False):
        self.key = key
        self.values = values  # list of scalars or lists
        self.broadcast = broadcast  # None, an int, or True (length of the base value)
        self.random = random  # drawn at random: each value is a draw, not a point
        self.replicate = replicate  # the replicates' seed: each value is a replicate

    def scenario_value(self, value, base_length=None):
        """The value given to aic-sim for one swept value."""
        if self.broadcast is None:
            return value
        length = base_length if self.broadcast is True else self.broadcast
        return [value] * length


class Sweep:
    """A parsed sweep definition."""

    def __init__(self, base, fixed, combine, parameters, source, replicate=None):
        self.base = base  # absolute path of the base scenario
        self.fixed = fixed  # list of (dotted key, value)
        self.combine = combine  # "product" or "zip"
        self.parameters = parameters  # list of Parameter, in the order given
        self.source = source  # where the definition came from, for messages
        # The replicates' Parameter (its key, e.g. sensors.seed, and one value per replicate),
        # or None: it is the last of `parameters`, combined as a product with all the others.
        self.replicate = replicate
        if replicate is not None:
            self.parameters = self.parameters + [replicate]

    def points(self):
        """The swept values of every run, in run order: a list of {key: value as given}.
        With replicates, the replicates of a point are consecutive runs."""
        swept = [p for p in self.parameters if not p.replicate]
        keys = [p.key for p in swept]
        if not swept:
            rows = [()]
        elif self.combine == "zip":
            rows = zip(*(p.values for p in swept))
        else:
            rows = itertools.product(*(p.values for p in swept))
        points = [dict(zip(keys, row)) for row in rows]
        if self.replicate is None:
            return points
        return [dict(point, **{self.replicate.key: seed}) for point in points
                for seed in self.replicate.values]

    def to_yaml_dict(self):
        """The definition with every value listed explicitly, for the record in the sweep folder."""
        parameters = {}
        for p in self.parameters:
            if p.replicate:
                continue
            entry = {"values": p.values}
            if p.broadcast is not None:
                entry["broadcast"] = p.broadcast
            parameters[p.key] = entry
        out = {"base": self.base, "set": _plain_tree(dict(self.fixed)),
               "combine": self.combine, "parameters": _plain_tree(parameters)}
        if self.replicate is not None:
            out["replicates"] = {"count": len(self.replicate.values), "key": self.replicate.key,
                                 "start": self.replicate.values[0]}
        return out


def _plain_tree(value):
    """Plain dicts and lists all the way down, for yaml.safe_dump: a mapping read from YAML (a
    value given with --set, e.g. `verdict={}`) is a yamlio.LineDict."""
    if isinstance(value, dict):
        return {key: _plain_tree(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain_tree(item) for item in value]
    return value


def _where(source, mapping, key):
    if key is None:
        line = getattr(mapping, "line", None)
    else:
        line = getattr(mapping, "lines", {}).get(key)
    return f"{source}:{line}" if line else source


def _check_keys(mapping, allowed, source, path):
    for key in mapping:
        if key not in allowed:
            raise SpecError(f"{_where(source, mapping, key)}: {path}: unknown key '{key}' "
                            f"(expected one of: {', '.join(allowed)})")


def _is_number(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _number(mapping, key, source, path, integer=False, required=True):
    if key not in mapping:
        if required:
            raise SpecError(f"{_where(source, mapping, None)}: {path}: missing key '{key}'")
        return None
    value = mapping[key]
    if integer:
        if not isinstance(value, int) or isinstance(value, bool):
            raise SpecError(f"{_where(source, mapping, key)}: {path}.{key}: expected an "
                            f"integer, got {value!r}")
    elif not _is_number(value) or not math.isfinite(value):
        raise SpecError(f"{_where(source, mapping, key)}: {path}.{key}: expected a finite "
                        f"number, got {value!r}")
    return value


def _range_values(spec, source, path):
    if not isinstance(spec, dict):
        raise SpecError(f"{source}: {path}: expected a mapping with start, stop and num or step")
    _check_keys(spec, RANGE_KEYS, source, path)
    start = _number(spec, "start", source, path)
    stop = _number(spec, "stop", source, path)
    has_num, has_step = "num" in spec, "step" in spec
    if has_num == has_step:
        raise SpecError(f"{_where(source, spec, None)}: {path}: give exactly one of 'num' "
                        f"and 'step'")
    scale = spec.get("scale", "linear")
    if scale not in ("linear", "log"):
        raise SpecError(f"{_where(source, spec, 'scale')}: {path}.scale: expected 'linear' or "
                        f"'log', got {scale!r}")
    if has_num:
        import numpy  # here, not at the top: a sweep of listed values never needs it (0.1 s)
        num = _number(spec, "num", source, path, integer=True)
        if num < 1:
            raise SpecError(f"{_where(source, spec, 'num')}: {path}.num: must be at least 1, "
                            f"got {num}")
        if scale == "log":
            if start <= 0 or stop <= 0:
                raise SpecError(f"{_where(source, spec, 'scale')}: {path}: a log range needs "
                                f"start and stop > 0, got {start} and {stop}")
            values = numpy.geomspace(start, stop, num)
        else:
            values = numpy.linspace(start, stop, num)
        values = [_tidy(v) for v in values]
        if num > 1:  # exact end points
            values[0], values[-1] = float(start), float(stop)
        return values
    if scale != "linear":
        raise SpecError(f"{_where(source, spec, 'scale')}: {path}: 'scale: log' needs 'num', "
                        f"not 'step'")
    step = _number(spec, "step", source, path)
    if step == 0 or (stop - start) * step < 0:
        raise SpecError(f"{_where(source, spec, 'step')}: {path}.step: {step} does not lead "
                        f"from {start} to {stop}")
    count = int(math.floor((stop - start) / step + 1e-9)) + 1
    integers = all(isinstance(v, int) for v in (start, stop, step))
    return [start + i * step if integers else _tidy(start + i * step) for i in range(count)]


def _tidy(value):
    """Rounds to 15 significant digits, so that a range gives 5000.0, not 4999.999999999999."""
    return float(f"{float(value):.15g}")


def _random_values(spec, source, path):
    if not isinstance(spec, dict):
        raise SpecError(f"{source}: {path}: expected a mapping with distribution, low, high, "
                        f"samples and seed")
    _check_keys(spec, RANDOM_KEYS, source, path)
    for key in RANDOM_KEYS:
        if key not in spec:
            raise SpecError(f"{_where(source, spec, None)}: {path}: missing key '{key}'")
    distribution = spec["distribution"]
    if distribution not in DISTRIBUTIONS:
        raise SpecError(f"{_where(source, spec, 'distribution')}: {path}.distribution: "
                        f"expected one of {', '.join(DISTRIBUTIONS)}, got {distribution!r}")
    samples = _number(spec, "samples", source, path, integer=True)
    seed = _number(spec, "seed", source, path, integer=True)
    if samples < 1:
        raise SpecError(f"{_where(source, spec, 'samples')}: {path}.samples: must be at "
                        f"least 1, got {samples}")
    if seed < 0:
        raise SpecError(f"{_where(source, spec, 'seed')}: {path}.seed: must be >= 0, got {seed}")
    low, high = spec["low"], spec["high"]
    vector = isinstance(low, list) or isinstance(high, list)
    low_list = low if isinstance(low, list) else [low]
    high_list = high if isinstance(high, list) else [high]
    if vector and (not isinstance(low, list) or not isinstance(high, list)
                   or len(low) != len(high) or not low):
        raise SpecError(f"{_where(source, spec, 'low')}: {path}: low and high must both be "
                        f"numbers or both lists of the same length")
    for i, (lo, hi) in enumerate(zip(low_list, high_list)):
        label = f"[{i}]" if vector else ""
        if not (_is_number(lo) and _is_number(hi) and math.isfinite(lo) and math.isfinite(hi)):
            raise SpecError(f"{_where(source, spec, 'low')}: {path}: low{label} and "
                            f"high{label} must be finite numbers, got {lo!r} and {hi!r}")
        if not lo < hi:
            raise SpecError(f"{_where(source, spec, 'low')}: {path}: low{label} = {lo} must be "
                            f"below high{label} = {hi}")
        if distribution == "log-uniform" and lo <= 0:
            raise SpecError(f"{_where(source, spec, 'low')}: {path}: log-uniform needs "
                            f"low{label} > 0, got {lo}")
    import numpy  # here, not at the top: a sweep of listed values never needs it (0.1 s)
    rng = numpy.random.default_rng(seed)
    lo = numpy.array(low_list, dtype=float)
    hi = numpy.array(high_list, dtype=float)
    if distribution == "uniform":
        draws = rng.uniform(lo, hi, size=(samples, len(lo)))
    else:
        draws = numpy.exp(rng.uniform(numpy.log(lo), numpy.log(hi), size=(samples, len(lo))))
    if vector:
        return [[float(v) for v in row] for row in draws]
    return [float(row[0]) for row in draws]


def _values_list(values, source, mapping, path):
    if not isinstance(values, list) or not values:
        raise SpecError(f"{_where(source, mapping, 'values')}: {path}.values: expected a "
                        f"non-empty list, got {values!r}")
    for value in values:
        if isinstance(value, dict):
            raise SpecError(f"{_where(source, mapping, 'values')}: {path}.values: a value "
                            f"must be a scalar or a list, got the mapping {value!r}")
    return list(values)


def parse_parameter(key, spec, source, mapping=None):
    """Reads one entry of `parameters` (`mapping` is its parent, for line numbers)."""
    path = f"parameters.{key}"
    if not key or any(not part for part in key.split(".")):
        raise SpecError(f"{_where(source, mapping, key)}: {path}: not a dotted scenario key")
    if isinstance(spec, list):  # shorthand: a plain list of values
        spec = {"values": spec}
    if not isinstance(spec, dict):
        raise SpecError(f"{_where(source, mapping, key)}: {path}: expected a list of values or "
                        f"a mapping with one of values, range, random, got {spec!r}")
    _check_keys(spec, PARAMETER_KEYS, source, path)
    given = [k for k in ("values", "range", "random") if k in spec]
    if len(given) != 1:
        raise SpecError(f"{_where(source, mapping, key)}: {path}: give exactly one of values, "
                        f"range, random (got {', '.join(given) if given else 'none'})")
    kind = given[0]
    if kind == "values":
        values = _values_list(spec["values"], source, spec, path)
    elif kind == "range":
        values = _range_values(spec["range"], source, f"{path}.range")
    else:
        values = _random_values(spec["random"], source, f"{path}.random")
    broadcast = spec.get("broadcast")
    if broadcast is not None:
        if broadcast is False:
            broadcast = None
        elif not (broadcast is True or (isinstance(broadcast, int) and broadcast >= 1)):
            raise SpecError(f"{_where(source, spec, 'broadcast')}: {path}.broadcast: expected "
                            f"a positive integer or true, got {broadcast!r}")
        elif any(isinstance(v, list) for v in values):
            raise SpecError(f"{_where(source, spec, 'broadcast')}: {path}.broadcast: applies "
                            f"to scalar values only, but the values include a list")
    return Parameter(key, values, broadcast, random=kind == "random")


def parse_replicates(spec, source, mapping=None):
    """Reads `replicates`: a count, or {count, key, start}; the Parameter of the seeds."""
    if isinstance(spec, int) and not isinstance(spec, bool):
        spec = {"count": spec}
    if not isinstance(spec, dict):
        raise SpecError(f"{_where(source, mapping, 'replicates')}: replicates: expected a "
                        f"count or a mapping with count, key, start, got {spec!r}")
    _check_keys(spec, REPLICATE_KEYS, source, "replicates")
    count = _number(spec, "count", source, "replicates", integer=True)
    if count < 1:
        raise SpecError(f"{_where(source, spec, 'count')}: replicates.count: must be at least "
                        f"1, got {count}")
    start = _number(spec, "start", source, "replicates", integer=True, required=False)
    start = 1 if start is None else start
    if start < 0:
        raise SpecError(f"{_where(source, spec, 'start')}: replicates.start: must be >= 0, got "
                        f"{start}")
    key = spec.get("key", DEFAULT_REPLICATE_KEY)
    if not isinstance(key, str) or not key or any(not part for part in key.split(".")):
        raise SpecError(f"{_where(source, spec, 'key')}: replicates.key: not a dotted scenario "
                        f"key: {key!r}")
    return Parameter(key, list(range(start, start + count)), replicate=True)


def parse(tree, source, base_dir, cli_base=None, cli_set=(), cli_params=(), cli_combine=None,
          cli_verdict=(), cli_replicates=None):
    """Builds a Sweep from a parsed sweep file (or None) and command-line additions.

    `cli_set` and `cli_params` are lists of (key, value) and (key, spec) pairs whose values are
    already parsed YAML; they add to the file's `set` and `parameters` or replace entries with
    the same key. `cli_verdict` are (criterion, bound) pairs added to the file's `verdict`;
    `cli_replicates` replaces the file's `replicates` (a count).
    """
    if tree is None:
        tree = yamlio.LineDict()
    if not isinstance(tree, dict):
        raise SpecError(f"{source}: expected a mapping with keys {', '.join(TOP_KEYS)}")
    _check_keys(tree, TOP_KEYS, source, "sweep")

    base = cli_base
    if base is None:
        if "base" not in tree:
            raise SpecError(f"{source}: missing key 'base' (the scenario to sweep; or pass "
                            f"--base)")
        if not isinstance(tree["base"], str) or not tree["base"]:
            raise SpecError(f"{_where(source, tree, 'base')}: base: expected a file name, got "
                            f"{tree['base']!r}")
        base = os.path.join(base_dir, tree["base"])
    base = os.path.abspath(base)
    if not os.path.isfile(base):
        where = _where(source, tree, "base") if cli_base is None else "--base"
        raise SpecError(f"{where}: base: no such scenario file: {base}")

    fixed = {}
    file_set = tree.get("set", {})
    if file_set is None:
        file_set = {}
    if not isinstance(file_set, dict):
        raise SpecError(f"{_where(source, tree, 'set')}: set: expected a mapping of dotted "
                        f"keys to values")
    for key, value in list(file_set.items()) + list(cli_set):
        if not isinstance(key, str) or not key or any(not p for p in key.split(".")):
            raise SpecError(f"{_where(source, file_set, key)}: set: {key!r} is not a dotted "
                            f"scenario key")
        fixed[key] = value
    file_verdict = tree.get("verdict", {})
    if file_verdict is None:
        file_verdict = {}
    if not isinstance(file_verdict, dict):
        raise SpecError(f"{_where(source, tree, 'verdict')}: verdict: expected a mapping of "
                        f"criteria (the scenario's verdict keys) to bounds")
    for key, value in list(file_verdict.items()) + list(cli_verdict):
        if not isinstance(key, str) or not key or "." in key:
            raise SpecError(f"{_where(source, file_verdict, key)}: verdict: {key!r} is not a "
                            f"criterion (a key of the scenario's verdict section)")
        fixed[f"verdict.{key}"] = value

    combine = cli_combine or tree.get("combine", "product")
    if combine not in ("product", "zip"):
        raise SpecError(f"{_where(source, tree, 'combine')}: combine: expected 'product' or "
                        f"'zip', got {combine!r}")

    parameters = {}
    file_params = tree.get("parameters", {})
    if file_params is None:
        file_params = {}
    if not isinstance(file_params, dict):
        raise SpecError(f"{_where(source, tree, 'parameters')}: parameters: expected a mapping "
                        f"of dotted keys to values, ranges or random samples")
    for key, spec in file_params.items():
        parameters[key] = parse_parameter(key, spec, source, file_params)
    for key, spec in cli_params:
        parameters[key] = parse_parameter(key, spec, f"--param {key}")
    if not parameters and cli_replicates is None and tree.get("replicates") is None:
        raise SpecError(f"{source}: no parameters to sweep (add 'parameters' or pass --param)")
    for key in parameters:
        if key in fixed:
            raise SpecError(f"{source}: '{key}' is both swept (parameters) and fixed (set): "
                            f"give it in one of them")
        for other in parameters:
            if other != key and other.startswith(key + "."):
                raise SpecError(f"{source}: parameters '{key}' and '{other}' overlap")

    replicate = None
    if cli_replicates is not None:
        replicate = parse_replicates(cli_replicates, "--replicates")
    elif tree.get("replicates") is not None:
        replicate = parse_replicates(tree["replicates"], source, tree)
    if replicate is not None:
        if replicate.key in fixed or replicate.key in parameters:
            raise SpecError(f"{source}: replicates.key '{replicate.key}' is also "
                            f"{'fixed (set)' if replicate.key in fixed else 'swept (parameters)'}"
                            f": the replicates give it its values")

    parameter_list = list(parameters.values())
    if combine == "zip":
        lengths = {p.key: len(p.values) for p in parameter_list}
        if len(set(lengths.values())) > 1:
            listed = ", ".join(f"{k}: {n}" for k, n in lengths.items())
            raise SpecError(f"{_where(source, tree, 'combine')}: combine: zip needs the same "
                            f"number of values for every parameter, got {listed}")
    return Sweep(base, list(fixed.items()), combine, parameter_list, source, replicate)


def load(path, **cli):
    """Reads a sweep file; `cli` are the command-line additions of `parse`."""
    tree = yamlio.load_file(path)
    return parse(tree, str(path), os.path.dirname(os.path.abspath(path)), **cli)
