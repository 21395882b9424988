"""A metric of a sweep's results.csv against one swept parameter (lines) or two (heat map)."""

import csv
import math

import numpy

from . import programs
from .errors import SweepError
from .plot_trace import typeset_units
from .plotting import pyplot, save


class TableError(Exception):
    pass


class Table:
    """results.csv of aic-sweep: swept columns are those between run_dir and status."""

    def __init__(self, path):
        self.path = path
        try:
            with open(path, encoding="utf-8", newline="") as stream:
                reader = csv.reader(stream)
                try:
                    self.header = next(reader)
                except StopIteration:
                    raise TableError(f"{path}: empty file") from None
                self.rows = [dict(zip(self.header, row)) for row in reader]
        except OSError as error:
            raise TableError(f"{path}: cannot read: {error.strerror}") from None
        for required in ("run", "run_dir", "status"):
            if required not in self.header:
                raise TableError(f"{path}: no column '{required}'; not a results table of "
                                 f"aic-sweep")
        self.swept = self.header[self.header.index("run_dir") + 1:self.header.index("status")]

    def column(self, name, option):
        if name not in self.header:
            import difflib
            near = difflib.get_close_matches(name, self.header, n=1, cutoff=0.8)
            hint = f" (did you mean {near[0]}?)" if near else ""
            raise TableError(f"{option} {name}: no such column in {self.path}{hint}; columns: "
                             f"{', '.join(self.header)}")
        return name

    def filter(self, conditions):
        """Rows whose columns equal the given values (compared as numbers when both are)."""
        rows = self.rows
        for name, value in conditions:
            self.column(name, "--where")
            rows = [row for row in rows if _same(row[name], value)]
            if not rows:
                raise TableError(f"--where {name}={value}: no run has this value; values: "
                                 f"{', '.join(sorted(set(r[name] for r in self.rows)))}")
        return rows


def _number(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def _same(cell, value):
    a, b = _number(cell), _number(value)
    if math.isnan(a) or math.isnan(b):
        return cell == value
    return a == b or math.isclose(a, b, rel_tol=1e-12)


def _sorted_values(rows, column):
    values = sorted({_number(row[column]) for row in rows})
    if any(math.isnan(v) for v in values):
        raise TableError(f"column {column}: not numeric in every run")
    return values


def _schema_rows(aic_sim):
    """{key: (unit, symbol)} from the scenario schema (programs.scenario_schema) that declares
    every key; {} when aic-sim cannot be run or prints no such schema."""
    try:
        keys = programs.scenario_schema(aic_sim)
        return {key: (keys[key]["unit"], keys[key]["symbol"]) for key in keys}
    except (SweepError, KeyError):
        return {}


def _mathtext(symbol):
    """'K_P' -> '$K_{P}$', 'θ̂k(0)' stays as it is."""
    import re
    match = re.fullmatch(r"([A-Za-z\u0370-\u03ff]+)_([A-Za-z0-9,]+)", symbol)
    return f"${match.group(1)}_{{{match.group(2)}}}$" if match else symbol


def _find_aic_sim(table):
    """The aic-sim of the sweep (its plan.json beside results.csv), else the usual search."""
    import json
    import os
    plan = os.path.join(os.path.dirname(os.path.abspath(table.path)), "plan.json")
    try:
        with open(plan, encoding="utf-8") as stream:
            path = json.load(stream).get("aic_sim")
        if path and os.access(path, os.X_OK):
            return path
    except (OSError, ValueError, AttributeError):
        pass
    try:
        return programs.find_aic_sim(None)
    except Exception:  # noqa: BLE001 - no aic-sim: plain labels
        return None


def _label(column, table=None):
    """A swept column as the paper's symbol with its unit, then the key:
    '$K_{P}$ (N/m): controller.proportional_gain[0]'. The symbol and unit are those of the
    scenario schema (aic-sim --print-schema); without them, the key alone."""
    import re
    if table is None:
        return column
    if not hasattr(table, "schema"):
        aic_sim = _find_aic_sim(table)
        table.schema = _schema_rows(aic_sim) if aic_sim else {}
    key = re.sub(r"\[\d+\]$", "", column)
    unit, symbol = table.schema.get(key, ("", ""))
    if not symbol:
        return column
    text = _mathtext(symbol)
    index = re.search(r"\[(\d+)\]$", column)
    if index:
        text += f" [{index.group(1)}]"
    if unit:
        text += f" ({typeset_units(unit)})"
    return f"{text}: {column}"


def _ticks(values):
    """Tick labels rounded to 3 significant digits, more only where needed to tell two
    values apart."""
    for digits in range(3, 17):
        labels = [f"{float(f'{v:.{digits}g}'):g}" for v in values]
        if len(set(labels)) == len(labels):
            return labels
    return [repr(v) for v in values]


def _not_drawn(rows):
    """'1 diverged, 1 singular, 2 failed (not drawn)' for the runs that did not complete, or
    ''."""
    diverged = sum(1 for r in rows if r["status"] == "diverged")
    singular = sum(1 for r in rows if r["status"] == "singular")
    other = sum(1 for r in rows if r["status"] not in ("completed", "diverged", "singular"))
    parts = [f"{diverged} diverged"] if diverged else []
    if singular:
        parts.append(f"{singular} singular")
    if other:
        parts.append(f"{other} failed")
    return ", ".join(parts) + " (not drawn)" if parts else ""


def _set_title(ax, table, metric, conditions, rows):
    title = metric_label(table, metric)
    where = ", ".join(f"{n} = {v}" for n, v in conditions)
    note = _not_drawn(rows)
    details = "; ".join(part for part in (where, note) if part)
    ax.set_title(title + (f"\n{details}" if details else ""), fontsize=9)


def metric_label(table, metric):
    """The metric's name with its units, read from the /summary group of a run's trace."""
    import os
    import re
    name = re.sub(r"\[\d+\]$", "", metric)
    for row in table.rows:
        trace = os.path.join(os.path.dirname(os.path.abspath(table.path)), row["run_dir"],
                             "trace.h5")
        if row["status"] != "completed" or not os.path.exists(trace):
            continue
        try:
            import h5py
            with h5py.File(trace, "r") as f:
                units = f[f"summary/{name}"].attrs.get("units", "")
        except (OSError, KeyError):
            return metric
        units = units.decode() if isinstance(units, bytes) else str(units)
        return f"{metric} ({units})" if units else metric
    return metric


def plot_line(table, metric, x, conditions=(), log_x=False, log_metric=False):
    rows = table.filter(conditions)
    table.column(metric, "--metric")
    table.column(x, "--x")
    fixed = {name for name, _ in conditions}
    others = [c for c in table.swept if c != x and c not in fixed]
    groups = {}
    for row in rows:
        groups.setdefault(tuple(row[c] for c in others), []).append(row)
    figure, ax = pyplot.subplots(figsize=(7.5, 4.8))
    scattered = len(groups) > 1 and all(len(members) == 1 for members in groups.values())
    if scattered:
        # A zip or random sweep: the other columns change with x, so no line holds them
        # fixed; draw the runs as points.
        good = [r for r in rows if r["status"] == "completed"]
        ax.plot([_number(r[x]) for r in good], [_number(r[metric]) for r in good], "o", ms=5,
                label=f"runs (also varying: {', '.join(others)})")
        groups = {}
    for key, members in sorted(groups.items(), key=lambda item: [_number(v) for v in item[0]]):
        good = [r for r in members if r["status"] == "completed"]
        good.sort(key=lambda r: _number(r[x]))
        xs = [_number(r[x]) for r in good]
        ys = [_number(r[metric]) for r in good]
        label = ", ".join(f"{c} = {v}" for c, v in zip(others, key)) or None
        ax.plot(xs, ys, "o-", ms=4, lw=1.2, label=label)
    if log_x:
        ax.set_xscale("log")
    if log_metric:
        ax.set_yscale("log")
    ax.set_xlabel(_label(x, table))
    ax.set_ylabel(metric_label(table, metric))
    _set_title(ax, table, metric, conditions, rows)
    ax.grid(True, alpha=0.3, which="both")
    if len(groups) > 1 or scattered:
        ax.legend(fontsize=7, loc="best")
    return figure


def plot_heatmap(table, metric, x, y, conditions=(), log_metric=False):
    rows = table.filter(conditions)
    table.column(metric, "--metric")
    table.column(x, "--x")
    table.column(y, "--y")
    if x == y:
        raise TableError(f"--x and --y are the same column {x}")
    fixed = {name for name, _ in conditions}
    for other in table.swept:
        if other in (x, y) or other in fixed:
            continue
        values = sorted({row[other] for row in rows})
        if len(values) > 1:
            raise TableError(f"column {other} takes several values ({', '.join(values)}); "
                             f"choose one with --where {other}=VALUE")
    xs, ys = _sorted_values(rows, x), _sorted_values(rows, y)
    grid = numpy.full((len(ys), len(xs)), numpy.nan)
    status = numpy.full((len(ys), len(xs)), "", dtype=object)
    for row in rows:
        i, j = ys.index(_number(row[y])), xs.index(_number(row[x]))
        if status[i, j]:
            raise TableError(f"runs {row['run']} and another share {x} = {row[x]}, {y} = "
                             f"{row[y]}; choose one with --where")
        status[i, j] = row["status"]
        if row["status"] == "completed":
            grid[i, j] = _number(row[metric])
    figure, ax = pyplot.subplots(figsize=(1.0 * len(xs) + 4.0, 0.7 * len(ys) + 3.0))
    ax.set_facecolor("0.85")
    shown = numpy.ma.masked_invalid(grid)
    norm = None
    if log_metric:
        from matplotlib.colors import LogNorm
        positive = grid[numpy.isfinite(grid) & (grid > 0)]
        if positive.size:
            norm = LogNorm(vmin=positive.min(), vmax=positive.max())
    mesh = ax.pcolormesh(numpy.arange(len(xs) + 1) - 0.5, numpy.arange(len(ys) + 1) - 0.5,
                         shown, cmap="viridis", norm=norm, shading="flat")
    figure.colorbar(mesh, ax=ax, label=metric_label(table, metric))
    if len(xs) * len(ys) <= 144:
        for i in range(len(ys)):
            for j in range(len(xs)):
                if status[i, j] == "completed":
                    text = f"{grid[i, j]:.3g}"
                else:
                    text = status[i, j] or "no run"
                bright = status[i, j] == "completed" and mesh.norm(grid[i, j]) > 0.6
                ax.text(j, i, text, ha="center", va="center", fontsize=7,
                        color="white" if status[i, j] == "completed" and not bright else "black")
    ax.set_xticks(range(len(xs)), _ticks(xs), rotation=45 if len(xs) > 6 else 0)
    ax.set_yticks(range(len(ys)), _ticks(ys))
    ax.set_xlabel(_label(x, table))
    ax.set_ylabel(_label(y, table))
    _set_title(ax, table, metric, conditions, rows)
    return figure


def make_figure(path, metric, x, y=None, conditions=(), log_x=False, log_metric=False):
    table = Table(path)
    if y is None:
        return plot_line(table, metric, x, conditions, log_x, log_metric)
    return plot_heatmap(table, metric, x, y, conditions, log_metric)


def plot_table(path, out, metric, x, y=None, conditions=(), log_x=False, log_metric=False,
               dpi=120):
    save(make_figure(path, metric, x, y, conditions, log_x, log_metric), out, dpi)
    return out
