"""A metric of a sweep's results.csv against one swept parameter (lines) or two (heat map)."""

import csv
import math

import numpy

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


def _label(column):
    return column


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
    skipped = 0
    scattered = len(groups) > 1 and all(len(members) == 1 for members in groups.values())
    if scattered:
        # A zip or random sweep: the other columns change with x, so no line holds them
        # fixed; draw the runs as points.
        good = [r for r in rows if r["status"] == "completed"]
        skipped = len(rows) - len(good)
        ax.plot([_number(r[x]) for r in good], [_number(r[metric]) for r in good], "o", ms=5,
                label=f"runs (also varying: {', '.join(others)})")
        groups = {}
    for key, members in sorted(groups.items(), key=lambda item: [_number(v) for v in item[0]]):
        good = [r for r in members if r["status"] == "completed"]
        skipped += len(members) - len(good)
        good.sort(key=lambda r: _number(r[x]))
        xs = [_number(r[x]) for r in good]
        ys = [_number(r[metric]) for r in good]
        label = ", ".join(f"{c} = {v}" for c, v in zip(others, key)) or None
        ax.plot(xs, ys, "o-", ms=4, lw=1.2, label=label)
    if log_x:
        ax.set_xscale("log")
    if log_metric:
        ax.set_yscale("log")
    ax.set_xlabel(_label(x))
    ax.set_ylabel(metric_label(table, metric))
    title = ", ".join(f"{n} = {v}" for n, v in conditions)
    if skipped:
        title = (title + "; " if title else "") + f"{skipped} runs not completed (not drawn)"
    ax.set_title(title, fontsize=9)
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
    ax.set_xticks(range(len(xs)), [f"{v:g}" for v in xs], rotation=45 if len(xs) > 6 else 0)
    ax.set_yticks(range(len(ys)), [f"{v:g}" for v in ys])
    ax.set_xlabel(_label(x))
    ax.set_ylabel(_label(y))
    ax.set_title(", ".join(f"{n} = {v}" for n, v in conditions), fontsize=9)
    return figure


def plot_table(path, out, metric, x, y=None, conditions=(), log_x=False, log_metric=False,
               dpi=120):
    table = Table(path)
    if y is None:
        figure = plot_line(table, metric, x, conditions, log_x, log_metric)
    else:
        figure = plot_heatmap(table, metric, x, y, conditions, log_metric)
    save(figure, out, dpi)
    return out
