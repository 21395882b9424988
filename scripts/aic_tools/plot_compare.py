"""Several aic-sim traces of the same arm overlaid in the paper's figures, one colour and one
legend entry per trace (`aic-plot compare`)."""

import math
import os

import numpy

from . import plot_trace
from .plot_trace import Trace, TraceError, component_units
from .plotting import make_folder, pyplot, save

FIGURES = ("path", "errors", "kinematic_estimates", "dynamic_estimates", "contact_force",
           "torques")


def default_labels(paths):
    """The file names without .h5; the folder is added where two names are the same."""
    names = [os.path.splitext(os.path.basename(p))[0] for p in paths]
    if len(set(names)) == len(names):
        return names
    return [os.path.join(os.path.basename(os.path.dirname(os.path.abspath(p))), n)
            for p, n in zip(paths, names)]


def load(paths, labels=None, start=None, end=None, steady_from=None):
    """The traces and their labels; checks they are of one arm (model and dimensions). Each
    trace is prepared as `aic-plot trace` prepares it: a diverged or singular run's blown-up
    tail left out, then the time window [start, end] s."""
    if len(paths) < 1:
        raise TraceError("compare: give at least one trace")
    if labels is not None and len(labels) != len(paths):
        raise TraceError(f"compare: {len(labels)} --label for {len(paths)} traces (give one "
                         f"per trace, in the same order, or none)")
    traces = []
    for path in paths:
        if not os.path.isfile(path):
            raise TraceError(f"{path}: no such file")
        trace = Trace(path)
        if trace.time.size == 0:
            raise TraceError(f"{path}: the trace holds no samples")
        trace.drop_blown_up_tail()
        trace.window(start, end)
        trace.steady_from = steady_from
        traces.append(trace)
    first = traces[0]
    for trace in traces[1:]:
        if _arm(first) != _arm(trace):
            raise TraceError(f"compare: {trace.path} is of another arm than {first.path} "
                             f"({_describe(trace)} against {_describe(first)}): overlay traces "
                             f"of one arm")
    return traces, list(labels) if labels is not None else default_labels(paths)


def _arm(trace):
    """What the figures overlay must share: n, m, r, p and the units of the estimates. The
    model's name may differ (the paper's arm as planar2r and as a serial chain from its URDF
    give the same θk and θd, in the same units)."""
    def width(name):
        return (trace.data[name].reshape(trace.data[name].shape[0], -1).shape[1]
                if name in trace.data else None)
    return (width("joint/position"), width("task/position"), width("estimate/kinematic"),
            width("estimate/dynamic"), _units(trace, "estimate/kinematic"),
            _units(trace, "estimate/dynamic"))


def _units(trace, name):
    """The units of each column of a dataset, written out (`N m ×2` and `N m (4-5)` alike)."""
    if name not in trace.data:
        return None
    count = _columns(trace.data[name]).shape[1]
    return tuple(unit.replace("^2", "²") for unit in
                 component_units(trace.units.get(name, ""), count))


def _describe(trace):
    arm = _arm(trace)
    text = (f"arm.model {trace.setting('arm.model', 'planar2r')}, n = {arm[0]}, m = {arm[1]}, "
            f"r = {arm[2]}, p = {arm[3]}")
    return text if arm[4] is None and arm[5] is None else f"{text}, units {arm[4]} and {arm[5]}"


def _colors(count):
    cycle = pyplot.rcParams["axes.prop_cycle"].by_key().get("color", ["C0"])
    return [cycle[i % len(cycle)] for i in range(count)]


def _title(figure, what, traces):
    ended = [f"{sum(t.status == s for t in traces)} {s} (cut at the mark)"
             for s in ("diverged", "singular") if any(t.status == s for t in traces)]
    figure.suptitle(f"{what}: {len(traces)} traces" + (f"; {', '.join(ended)}" if ended else ""),
                    fontsize=9)


def _columns(array):
    return array.reshape(array.shape[0], -1)


def _mark_divergences(ax, traces, labels, colors):
    """A dash-dotted line in the trace's colour at the last sample kept of each diverged or
    singular trace, named `LABEL diverged at t = ...`."""
    for trace, label, color in zip(traces, labels, colors):
        if trace.diverged_at is None:
            continue
        ax.axvline(trace.diverged_at, color=color, lw=1.0, ls="-.", zorder=6)
        ax.text(trace.diverged_at, 0.98, f" {label} {trace.status} at t = "
                f"{trace.diverged_at:.6g} s", transform=ax.get_xaxis_transform(), color=color,
                fontsize=6, ha="right", va="top", rotation=90)


def _steady_inset(ax, traces, series):
    """An inset over the steady part (from --steady-from, or the last quarter of the time
    shown by all the traces) with its own limits. `series` is [(trace, values, style)]."""
    first = min(float(t.time[0]) for t, _, _ in series)
    last = max(float(t.time[-1]) for t, _, _ in series)
    steady_from = traces[0].steady_from
    begin = steady_from if steady_from is not None else first + 0.75 * (last - first)
    if not last > begin:
        return None
    inset = None
    low, high = math.inf, -math.inf
    for trace, values, style in series:
        part = trace.time >= begin
        if part.sum() < 2:
            continue
        if inset is None:
            inset = ax.inset_axes([0.58, 0.52, 0.4, 0.44])
        inset.plot(trace.time[part], values[part], **style)
        finite = values[part][numpy.isfinite(values[part])]
        if finite.size:
            low, high = min(low, float(finite.min())), max(high, float(finite.max()))
    if inset is None:
        return None
    if math.isfinite(low):
        pad = 0.05 * (high - low) if high > low else max(abs(high), 1e-12) * 0.05
        inset.set_ylim(low - pad, high + pad)
    inset.set_xlim(begin, last)
    inset.set_title(f"from t = {begin:.4g} s", fontsize=6, pad=2)
    inset.tick_params(labelsize=6)
    inset.grid(True, alpha=0.3)
    inset.set_label("steady state")
    return inset


def _apply_limits(figure, limits):
    if limits is None:
        return
    for ax in figure.axes:
        if ax.get_label() not in ("steady state", "<colorbar>", "legend", "3-D view"):
            ax.set_ylim(*limits)


def plot_path(traces, labels):
    first = traces[0]
    if _columns(first.need("task/position")).shape[1] != 2:
        series = [(trace.time, _columns(trace.need("task/position")), label, color)
                  for trace, label, color in zip(traces, labels, _colors(len(traces)))]
        figure = plot_trace.path_projections(first, series, "0.2")
        _title(figure, "end-effector path", traces)
        return figure
    figure, ax = pyplot.subplots(figsize=(6.4, 6.0))
    if first.has("task/desired"):
        desired = _columns(first.data["task/desired"])
        if numpy.all(numpy.ptp(desired, axis=0) < 1e-12):
            ax.plot(desired[0, 0], desired[0, 1], "x", color="0.2", ms=9, mew=2,
                    label="desired $x_d$ (setpoint)")
        else:
            ax.plot(desired[:, 0], desired[:, 1], "--", color="0.2", lw=1.0,
                    label="desired $x_d$")
    every = []
    for trace, label, color in zip(traces, labels, _colors(len(traces))):
        x = _columns(trace.need("task/position"))
        every.append(x)
        ax.plot(x[:, 0], x[:, 1], color=color, lw=1.0, zorder=3, label=label)
    plot_trace._draw_environment(ax, first, numpy.vstack(every))
    units = first.units["task/position"]
    ax.set_xlabel(f"$x_1$ ({units})")
    ax.set_ylabel(f"$x_2$ ({units})")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    _title(figure, "end-effector path", traces)
    return figure


def plot_errors(traces, labels):
    m = _columns(traces[0].need("error/impedance")).shape[1]
    figure, axes = pyplot.subplots(m, 2, sharex=True, figsize=(10, 2.4 * m + 0.8),
                                   squeeze=False)
    colors = _colors(len(traces))
    for column, (name, symbol, title) in enumerate(
            (("error/impedance", r"\tilde{\xi}", "impedance error"),
             ("error/tracking", r"\tilde{x}", "tracking error"))):
        units = traces[0].units[name]
        for i in range(m):
            ax = axes[i][column]
            for trace, label, color in zip(traces, labels, colors):
                ax.plot(trace.time, _columns(trace.need(name))[:, i], lw=1.0, color=color,
                        label=label)
            ax.axhline(0.0, color="0.6", lw=0.6)
            _steady_inset(ax, traces, [(trace, _columns(trace.need(name))[:, i],
                                        {"lw": 0.8, "color": color})
                                       for trace, color in zip(traces, colors)])
            _mark_divergences(ax, traces, labels, colors)
            ax.set_ylabel(f"${symbol}_{{{i + 1}}}$ ({units})")
            if i == 0:
                ax.set_title(title)
            ax.grid(True, alpha=0.3)
        axes[-1][column].set_xlabel("time t (s)")
    # Upper left, clear of the steady-state inset (upper right) and of the start's transient.
    axes[0][0].legend(loc="upper left", bbox_to_anchor=(0.06, 1.0), fontsize=7)
    _title(figure, "errors", traces)
    return figure


def _plot_estimates(traces, labels, name, true_key, symbol, what):
    count = _columns(traces[0].need(name)).shape[1]
    units = component_units(traces[0].units[name], count)
    figure, axes = pyplot.subplots(count, 1, sharex=True, figsize=(8, 1.7 * count + 0.8),
                                   squeeze=False)
    true = traces[0].setting(true_key)
    colors = _colors(len(traces))
    for i in range(count):
        ax = axes[i][0]
        for trace, label, color in zip(traces, labels, colors):
            ax.plot(trace.time, _columns(trace.need(name))[:, i], lw=1.1, color=color,
                    label=label)
        if true is not None and i < len(true):
            ax.axhline(true[i], ls="--", lw=1.0, color="0.4",
                       label=f"true $\\theta_{{{symbol}{i + 1}}}$ = {true[i]}")
        _steady_inset(ax, traces, [(trace, _columns(trace.need(name))[:, i],
                                    {"lw": 0.8, "color": color})
                                   for trace, color in zip(traces, colors)])
        _mark_divergences(ax, traces, labels, colors)
        ax.set_ylabel(f"$\\hat{{\\theta}}_{{{symbol}{i + 1}}}$\n({units[i]})", fontsize=8)
        ax.grid(True, alpha=0.3)
        if i == 0:
            ax.legend(loc="upper left", bbox_to_anchor=(0.06, 1.0), fontsize=7)
    axes[-1][0].set_xlabel("time t (s)")
    _title(figure, what, traces)
    return figure


def plot_kinematic_estimates(traces, labels):
    return _plot_estimates(traces, labels, "estimate/kinematic", "arm.kinematic_parameters",
                           "k", "kinematic estimates")


def plot_dynamic_estimates(traces, labels):
    return _plot_estimates(traces, labels, "estimate/dynamic", "arm.dynamic_parameters", "d",
                           "dynamic estimates")


def plot_contact_force(traces, labels):
    figure, ax = pyplot.subplots(figsize=(8, 4.2))
    for trace, label, color in zip(traces, labels, _colors(len(traces))):
        force = _columns(trace.need("contact/force"))
        ax.plot(trace.time, numpy.linalg.norm(force, axis=1), lw=1.0, color=color, label=label)
    _mark_divergences(ax, traces, labels, _colors(len(traces)))
    if all(t.setting("environment.type", "free") == "free" for t in traces):
        ax.text(0.5, 0.9, "free space: no contact", transform=ax.transAxes, ha="center",
                fontsize=9, color="0.4")
    ax.set_xlabel("time t (s)")
    ax.set_ylabel(f"contact force $\\|f_e\\|$ ({traces[0].units['contact/force']})")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    _title(figure, "contact force", traces)
    return figure


def plot_torques(traces, labels):
    n = _columns(traces[0].need("control/torque")).shape[1]
    limits = traces[0].setting("arm.torque_limits")
    units = traces[0].units["control/torque"]
    figure, axes = pyplot.subplots(n, 1, sharex=True, figsize=(8, 2.4 * n + 0.8), squeeze=False)
    colors = _colors(len(traces))
    for i in range(n):
        ax = axes[i][0]
        for trace, label, color in zip(traces, labels, colors):
            ax.plot(trace.time, _columns(trace.need("control/torque"))[:, i], lw=0.9,
                    color=color, label=label)
        if limits is not None and i < len(limits) and math.isfinite(limits[i]):
            for sign in (1.0, -1.0):
                ax.axhline(sign * limits[i], ls=":", color="0.3", lw=0.9,
                           label=f"$\\pm T_{i + 1}$ = {limits[i]}" if sign > 0 else None)
        _mark_divergences(ax, traces, labels, colors)
        ax.set_ylabel(f"applied $\\tau_{i + 1}$ ({units})")
        ax.grid(True, alpha=0.3)
        if i == 0:
            ax.legend(loc="upper right", fontsize=7)
    axes[-1][0].set_xlabel("time t (s)")
    _title(figure, "applied torque", traces)
    return figure


PLOTTERS = {
    "path": plot_path,
    "errors": plot_errors,
    "kinematic_estimates": plot_kinematic_estimates,
    "dynamic_estimates": plot_dynamic_estimates,
    "contact_force": plot_contact_force,
    "torques": plot_torques,
}


def figures(paths, labels=None, names=FIGURES, start=None, end=None, steady_from=None,
            limits=None):
    """{figure name: matplotlib Figure} of the overlaid traces (the caller closes them): the
    time window [start, end] s of every trace, the start of the steady-state insets and y
    limits per figure ({name: (low, high)}), as `aic-plot trace` takes them."""
    traces, labels = load(paths, labels, start, end, steady_from)
    drawn = {}
    for name in names:
        drawn[name] = PLOTTERS[name](traces, labels)
        _apply_limits(drawn[name], (limits or {}).get(name))
    return drawn


def plot_compare(paths, out_dir, labels=None, prefix="", names=FIGURES, dpi=120, **options):
    """Writes one PNG per figure into out_dir; returns the files written. `options` are those
    of figures()."""
    drawn = figures(paths, labels, names, **options)
    make_folder(out_dir)
    written = []
    for name, figure in drawn.items():
        target = os.path.join(out_dir, f"{prefix}{name}.png")
        save(figure, target, dpi)
        written.append(target)
    return written
