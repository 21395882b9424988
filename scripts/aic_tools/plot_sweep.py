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


def _label(column, table=None, in_ms=False):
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
        text += f" ({'ms' if in_ms else typeset_units(unit)})"
    return f"{text}: {column}"


def _ticks(values):
    """Tick labels rounded to 3 significant digits, more only where needed to tell two
    values apart."""
    for digits in range(3, 17):
        labels = [f"{float(f'{v:.{digits}g}'):g}" for v in values]
        if len(set(labels)) == len(labels):
            return labels
    return [repr(v) for v in values]


def _not_completed(rows, how):
    """'1 diverged, 1 singular, 2 failed (HOW)' for the runs that did not complete, or ''."""
    diverged = sum(1 for r in rows if r["status"] == "diverged")
    singular = sum(1 for r in rows if r["status"] == "singular")
    other = sum(1 for r in rows if r["status"] not in ("completed", "diverged", "singular"))
    parts = [f"{diverged} diverged"] if diverged else []
    if singular:
        parts.append(f"{singular} singular")
    if other:
        parts.append(f"{other} failed")
    return ", ".join(parts) + f" ({how})" if parts else ""


def _verdict_note(rows):
    """'verdict: 7 pass, 3 fail' when the runs have a verdict, else ''."""
    verdicts = [r.get("verdict", "") for r in rows]
    passed, failed = verdicts.count("pass"), verdicts.count("fail")
    return f"verdict: {passed} pass, {failed} fail" if passed or failed else ""


def _set_title(ax, table, metric, conditions, rows, how):
    title = metric_label(table, metric)
    where = ", ".join(f"{n} = {v}" for n, v in conditions)
    details = "; ".join(part for part in (where, _not_completed(rows, how), _verdict_note(rows))
                        if part)
    ax.set_title(title + (f"\n{details}" if details else ""), fontsize=9)


def drawn_columns(table):
    """The swept columns that vary within a point (the replicates' seed, keys drawn at
    random), from the sweep's plan.json beside results.csv; [] without one."""
    import json
    import os
    plan_path = os.path.join(os.path.dirname(os.path.abspath(table.path)), "plan.json")
    try:
        with open(plan_path, encoding="utf-8") as stream:
            plan = json.load(stream)
    except (OSError, ValueError):
        return []
    drawn = set(plan.get("random") or [])
    if plan.get("replicate"):
        drawn.add(plan["replicate"])
    return [c for c in table.swept if c.split("[")[0] in drawn]


def metric_units(table, metric):
    """The units of the metric as its /summary dataset in a run's trace states them ('' when
    no completed run has a trace)."""
    import os
    import re
    name = re.sub(r"\[\d+\]$", "", metric)
    if not hasattr(table, "units"):
        table.units = {}
    if name in table.units:
        return table.units[name]
    units = ""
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
            units = ""
        units = units.decode() if isinstance(units, bytes) else str(units)
        break
    table.units[name] = units
    return units


def display_units(metric, units):
    """(units drawn, factor from the trace's units): lengths in mm, fractions of the time in %,
    anything else as stored."""
    if units == "m":
        return "mm", 1e3
    if units in ("1", "") and metric.split("[")[0].endswith("_fraction"):
        return "%", 100.0
    return units, 1.0


def metric_scale(table, metric):
    return display_units(metric, metric_units(table, metric))[1]


def metric_label(table, metric):
    """The metric's name with the units it is drawn in (mm for a length stored in m, % for a
    fraction of the time), read from the /summary group of a run's trace."""
    units = display_units(metric, metric_units(table, metric))[0]
    return f"{metric} ({units})" if units else metric


def plain_log_ticks(axis):
    """A logarithmic axis labelled in plain numbers (0.5, 1, 2, 5, 10, ...), not 10^k alone."""
    import math as _math
    from matplotlib.ticker import FuncFormatter

    def major(v, _):
        return f"{v:g}" if v > 0 else ""

    def minor(v, _):
        if v <= 0:
            return ""
        lead = round(v / 10 ** _math.floor(_math.log10(v)))
        return f"{v:g}" if lead in (2, 5) else ""
    axis.set_major_formatter(FuncFormatter(major))
    axis.set_minor_formatter(FuncFormatter(minor))


def seconds_in_ms(table, column, values):
    """True when a swept column is in seconds (the schema's unit) and every value is below
    1 s: drawn in ms."""
    import re
    if not hasattr(table, "schema"):
        _label(column, table)
    unit = table.schema.get(re.sub(r"\[\d+\]$", "", column), ("", ""))[0]
    return unit == "s" and bool(values) and all(abs(v) < 1.0 for v in values)


FAIL_COLOR = "tab:red"


def verdict_bound(table, metric):
    """(relation, bound) of the verdict criterion on `metric` when every run that has a
    result.json beside the table judges it with the same bound, else None."""
    import json
    import os
    found = set()
    folder = os.path.dirname(os.path.abspath(table.path))
    for row in table.rows:
        try:
            with open(os.path.join(folder, row["run_dir"], "result.json"),
                      encoding="utf-8") as stream:
                criteria = json.load(stream).get("criteria") or {}
        except (OSError, ValueError, AttributeError):
            continue
        mine = [(c.get("relation"), c.get("bound")) for c in criteria.values()
                if isinstance(c, dict) and c.get("metric") == metric]
        found.add(mine[0] if mine else None)
    if len(found) != 1 or None in found:
        return None
    relation, bound = found.pop()
    return (relation, bound) if isinstance(bound, (int, float)) else None


def _mark_not_completed(ax, rows, x, labelled):
    """A run that did not complete, as a red triangle at the top of the axes at its x."""
    from matplotlib.transforms import blended_transform_factory
    xs = [_number(r[x]) for r in rows if r["status"] != "completed"]
    if not xs:
        return labelled
    ax.plot(xs, [1.0] * len(xs), "v", ms=7, color=FAIL_COLOR, clip_on=False, zorder=5,
            transform=blended_transform_factory(ax.transData, ax.transAxes),
            label=None if labelled else "did not complete (diverged, singular, failed)")
    return True


def _line_of_runs(ax, members, x, metric, label, labels, scale=1.0):
    good = [r for r in members if r["status"] == "completed"]
    good.sort(key=lambda r: _number(r[x]))
    line, = ax.plot([_number(r[x]) for r in good], [scale * _number(r[metric]) for r in good],
                    "o-", ms=4, lw=1.2, label=label)
    failing = [r for r in good if r.get("verdict") == "fail"]
    if failing:
        ax.plot([_number(r[x]) for r in failing],
                [scale * _number(r[metric]) for r in failing], "o",
                ms=10, mfc="none", mec=FAIL_COLOR, mew=1.5, zorder=4,
                label=None if labels["fail"] else "verdict: fail")
        labels["fail"] = True
    return line


def _band_of_replicates(ax, members, x, metric, label, labels, scale=1.0):
    """The median over a point's runs, its quartiles as a band and min/max as thin lines; a
    point where not every judged run passes is ringed and its pass fraction written."""
    by_x = {}
    for r in members:
        by_x.setdefault(_number(r[x]), []).append(r)
    xs, stats, fractions = [], [], []
    for value in sorted(by_x):
        runs = by_x[value]
        ys = [scale * _number(r[metric]) for r in runs if r["status"] == "completed"]
        ys = [y for y in ys if math.isfinite(y)]
        judged = [r for r in runs if r.get("verdict") in ("pass", "fail")]
        fraction = (sum(1 for r in judged if r["verdict"] == "pass") / len(judged)
                    if judged else None)
        if ys:
            xs.append(value)
            stats.append(numpy.percentile(ys, [50, 25, 75, 0, 100]))
            fractions.append(fraction)
    if not xs:
        return None
    stats = numpy.array(stats)
    line, = ax.plot(xs, stats[:, 0], "o-", ms=4, lw=1.4, label=label)
    color = line.get_color()
    ax.fill_between(xs, stats[:, 1], stats[:, 2], color=color, alpha=0.25, lw=0,
                    label=None if labels["band"] else "quartiles")
    ax.plot(xs, stats[:, 3], ":", color=color, lw=0.9,
            label=None if labels["band"] else "min, max")
    ax.plot(xs, stats[:, 4], ":", color=color, lw=0.9)
    labels["band"] = True
    for value, median, fraction in zip(xs, stats[:, 0], fractions):
        if fraction is not None and fraction < 1:
            ax.plot([value], [median], "o", ms=10, mfc="none", mec=FAIL_COLOR, mew=1.5,
                    zorder=4, label=None if labels["fail"] else "not every run passes")
            labels["fail"] = True
            ax.annotate(f"{100 * fraction:.0f} % pass", (value, median), fontsize=6,
                        color=FAIL_COLOR, xytext=(4, 6), textcoords="offset points")
    return line


def plot_line(table, metric, x, conditions=(), log_x=False, log_metric=False):
    rows = table.filter(conditions)
    table.column(metric, "--metric")
    table.column(x, "--x")
    fixed = {name for name, _ in conditions}
    drawn = [c for c in drawn_columns(table) if c != x and c not in fixed]
    others = [c for c in table.swept if c != x and c not in fixed and c not in drawn]
    groups = {}
    for row in rows:
        groups.setdefault(tuple(row[c] for c in others), []).append(row)
    figure, ax = pyplot.subplots(figsize=(7.5, 4.8))
    labels = {"fail": False, "band": False, "not_completed": False}
    scale = metric_scale(table, metric)
    scattered = (not drawn and len(groups) > 1
                 and all(len(members) == 1 for members in groups.values()))
    if scattered:
        # A zip or random sweep: the other columns change with x, so no line holds them
        # fixed; draw the runs as points.
        good = [r for r in rows if r["status"] == "completed"]
        ax.plot([_number(r[x]) for r in good], [scale * _number(r[metric]) for r in good], "o",
                ms=5, label=f"runs (also varying: {', '.join(others)})")
        failing = [r for r in good if r.get("verdict") == "fail"]
        if failing:
            ax.plot([_number(r[x]) for r in failing],
                    [scale * _number(r[metric]) for r in failing],
                    "o", ms=10, mfc="none", mec=FAIL_COLOR, mew=1.5, label="verdict: fail")
        groups = {}
    for key, members in sorted(groups.items(), key=lambda item: [_number(v) for v in item[0]]):
        label = ", ".join(f"{c} = {v}" for c, v in zip(others, key)) or None
        if drawn:
            label = (label + "; " if label else "") + f"median of {', '.join(drawn)}"
            _band_of_replicates(ax, members, x, metric, label, labels, scale)
        else:
            _line_of_runs(ax, members, x, metric, label, labels, scale)
    _mark_not_completed(ax, rows, x, False)
    bound = verdict_bound(table, metric)
    if bound is not None:
        units = display_units(metric, metric_units(table, metric))[0]
        ax.axhline(scale * bound[1], color=FAIL_COLOR, ls="--", lw=1.0,
                   label=f"verdict: {metric} {'≤' if bound[0] == '<=' else '≥'} "
                         f"{scale * bound[1]:g}" + (f" {units}" if units else ""))
    if log_x:
        ax.set_xscale("log")
    if log_metric:
        ax.set_yscale("log")
        plain_log_ticks(ax.yaxis)
    in_ms = seconds_in_ms(table, x, [_number(r[x]) for r in rows])
    if in_ms:
        from matplotlib.ticker import FuncFormatter, NullFormatter
        ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{1e3 * v:.4g}"))
        if log_x:
            ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel(_label(x, table, in_ms))
    ax.set_ylabel(metric_label(table, metric))
    _set_title(ax, table, metric, conditions, rows, "red triangles at the top")
    ax.grid(True, alpha=0.3, which="both")
    if ax.get_legend_handles_labels()[0]:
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
    drawn = [c for c in drawn_columns(table) if c not in (x, y) and c not in fixed]
    for other in table.swept:
        if other in (x, y) or other in fixed or other in drawn:
            continue
        values = sorted({row[other] for row in rows})
        if len(values) > 1:
            raise TableError(f"column {other} takes several values ({', '.join(values)}); "
                             f"choose one with --where {other}=VALUE")
    xs, ys = _sorted_values(rows, x), _sorted_values(rows, y)
    grid = numpy.full((len(ys), len(xs)), numpy.nan)
    status = numpy.full((len(ys), len(xs)), "", dtype=object)
    failing = []  # cells whose run (or a replicate) failed its verdict: outlined in red
    cells = {}
    for row in rows:
        cell = ys.index(_number(row[y])), xs.index(_number(row[x]))
        if cell in cells and not drawn:
            raise TableError(f"runs {row['run']} and another share {x} = {row[x]}, {y} = "
                             f"{row[y]}; choose one with --where")
        cells.setdefault(cell, []).append(row)
    fractions = {}
    scale = metric_scale(table, metric)
    for (i, j), members in cells.items():
        # One run, or a point's replicates: the median of those that completed.
        values = [_number(r[metric]) for r in members if r["status"] == "completed"]
        values = [v for v in values if math.isfinite(v)]
        status[i, j] = "completed" if values else members[0]["status"]
        if values:
            grid[i, j] = scale * float(numpy.median(values))
        judged = [r for r in members if r.get("verdict") in ("pass", "fail")]
        if judged:
            fractions[i, j] = sum(1 for r in judged if r["verdict"] == "pass") / len(judged)
            if fractions[i, j] < 1:
                failing.append((i, j))
    # Sized to read on a screen or a page whatever the number of cells: at most 12 × 8 inches
    # (1440 × 960 px at the default 120 dpi), the cell labels' font shrinking with the cells.
    width = min(12.0, max(5.5, 3.5 + 0.6 * len(xs)))
    height = min(8.0, max(3.8, 2.6 + 0.45 * len(ys)))
    figure, ax = pyplot.subplots(figsize=(width, height))
    cell_font = max(5.0, min(8.0, 0.9 * 72 * (width - 3.0) / max(len(xs), 1) / 6))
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
    bar = figure.colorbar(mesh, ax=ax, label=metric_label(table, metric))
    if norm is not None:
        plain_log_ticks(bar.ax.yaxis)
    if len(xs) * len(ys) <= 400 and len(xs) <= 40:
        for i in range(len(ys)):
            for j in range(len(xs)):
                if status[i, j] == "completed":
                    text = f"{grid[i, j]:.3g}"
                    if drawn and (i, j) in fractions:
                        text += f"\n{100 * fractions[i, j]:.0f} % pass"
                else:
                    text = status[i, j] or "no run"
                bright = status[i, j] == "completed" and mesh.norm(grid[i, j]) > 0.6
                ax.text(j, i, text, ha="center", va="center", fontsize=cell_font,
                        color="white" if status[i, j] == "completed" and not bright else "black")
    from matplotlib.patches import Rectangle
    for i, j in failing:
        ax.add_patch(Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor=FAIL_COLOR, lw=2))
    x_ms, y_ms = seconds_in_ms(table, x, xs), seconds_in_ms(table, y, ys)
    ax.set_xticks(range(len(xs)), _ticks([1e3 * v for v in xs] if x_ms else xs),
                  rotation=45 if len(xs) > 6 else 0, fontsize=8 if len(xs) <= 20 else 6)
    ax.set_yticks(range(len(ys)), _ticks([1e3 * v for v in ys] if y_ms else ys),
                  fontsize=8 if len(ys) <= 20 else 6)
    ax.set_xlabel(_label(x, table, x_ms))
    ax.set_ylabel(_label(y, table, y_ms))
    _set_title(ax, table, metric, conditions, rows, "grey cells" if not drawn else "runs")
    if drawn:
        ax.set_title(ax.get_title() + f"\nmedian over {', '.join(drawn)}", fontsize=9)
    if failing:
        ax.text(1.0, -0.12, "red outline: verdict fail", transform=ax.transAxes, ha="right",
                va="top", fontsize=7, color=FAIL_COLOR)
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
