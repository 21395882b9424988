"""The paper's figures from one aic-sim trace (docs/hdf5-format.md), as PNG files."""

import math
import os
import re

import numpy

from . import yamlio
from .plotting import pyplot, save

FIGURES = ("errors", "path", "kinematic_estimates", "dynamic_estimates", "contact_force",
           "torques", "lyapunov")


class TraceError(Exception):
    pass


class Trace:
    """The datasets of a trace, read into memory, with their units and the stored scenario."""

    def __init__(self, path):
        import h5py
        self.path = path
        try:
            with h5py.File(path, "r") as f:
                attributes = {k: _text(v) for k, v in f.attrs.items()}
                if attributes.get("format") != "aic-trace":
                    raise TraceError(f"{path}: not an aic-trace file (root attribute format is "
                                     f"{attributes.get('format')!r})")
                self.data, self.units = {}, {}
                for name in _datasets(f):
                    dataset = f[name]
                    self.data[name] = numpy.asarray(dataset[()], dtype=float)
                    self.units[name] = _text(dataset.attrs.get("units", ""))
        except OSError as error:
            raise TraceError(f"{path}: cannot read as HDF5: {error}") from None
        self.status = attributes.get("status", "")
        self.status_message = attributes.get("status_message", "")
        try:
            self.scenario = yamlio.loads(attributes.get("scenario", ""), f"{path}: scenario")
        except yamlio.YamlError as error:
            raise TraceError(str(error)) from None
        if not isinstance(self.scenario, dict):
            self.scenario = {}
        if "time" not in self.data:
            raise TraceError(f"{path}: no /time dataset")
        self.time = self.data["time"]

    def has(self, name):
        return name in self.data and self.data[name].shape[0] == self.time.shape[0]

    def need(self, name):
        if not self.has(name):
            raise TraceError(f"{self.path}: no dataset /{name} with one row per time sample")
        return self.data[name]

    def setting(self, dotted, default=None):
        try:
            return yamlio.lookup(self.scenario, dotted)
        except KeyError:
            return default


def _text(value):
    if isinstance(value, bytes):
        return value.decode()
    if hasattr(value, "item"):
        value = value.item()
    return value if isinstance(value, str) else str(value)


def _datasets(group, prefix=""):
    import h5py
    names = []
    for key, item in group.items():
        if isinstance(item, h5py.Group):
            if key != "summary":
                names += _datasets(item, prefix + key + "/")
        elif prefix + key == "time" or not _is_dimension_scale(item):
            names.append(prefix + key)
    return names


def _is_dimension_scale(dataset):
    """Column labels and the links of /time in each group (docs/hdf5-format.md)."""
    value = dataset.attrs.get("CLASS")
    return (value.decode() if isinstance(value, bytes) else value) == "DIMENSION_SCALE"


def component_units(units, count):
    """Splits a units string such as 'N m s^2/rad (1-3), N m (4-5)' per component."""
    parts = re.findall(r"\s*([^,()]+?)\s*\((\d+)-(\d+)\)", units or "")
    result = [units] * count
    if parts:
        for unit, first, last in parts:
            for i in range(int(first) - 1, min(int(last), count)):
                result[i] = unit
    return result


def _title(figure, trace):
    folder = os.path.basename(os.path.dirname(os.path.abspath(trace.path)))
    name = os.path.join(folder, os.path.basename(trace.path))
    if trace.status and trace.status != "completed":
        name += f" ({trace.status})"
    figure.suptitle(name, fontsize=9)


def _columns(array):
    return array.reshape(array.shape[0], -1)


def plot_errors(trace):
    impedance = _columns(trace.need("error/impedance"))
    tracking = _columns(trace.need("error/tracking"))
    m = impedance.shape[1]
    figure, axes = pyplot.subplots(m, 2, sharex=True, figsize=(10, 2.4 * m + 0.8),
                                   squeeze=False)
    for i in range(m):
        for column, (values, symbol, units, label) in enumerate(
                ((impedance, r"\tilde{\xi}", trace.units["error/impedance"], "impedance error"),
                 (tracking, r"\tilde{x}", trace.units["error/tracking"], "tracking error"))):
            ax = axes[i][column]
            ax.plot(trace.time, values[:, i], lw=1.0)
            ax.axhline(0.0, color="0.6", lw=0.6)
            ax.set_ylabel(f"${symbol}_{{{i + 1}}}$ ({units})")
            if i == 0:
                ax.set_title(label)
            ax.grid(True, alpha=0.3)
    for column in range(2):
        axes[-1][column].set_xlabel("time t (s)")
    _title(figure, trace)
    return figure


def plot_path(trace):
    x = _columns(trace.need("task/position"))
    figure, ax = pyplot.subplots(figsize=(6.4, 6.0))
    if trace.has("task/desired"):
        desired = _columns(trace.data["task/desired"])
        if numpy.all(numpy.ptp(desired, axis=0) < 1e-12):  # a setpoint
            ax.plot(desired[0, 0], desired[0, 1], "x", color="tab:orange", ms=9, mew=2,
                    label="desired $x_d$ (setpoint)")
        else:
            ax.plot(desired[:, 0], desired[:, 1], "--", color="tab:orange", lw=1.2,
                    label="desired $x_d$")
    ax.plot(x[:, 0], x[:, 1], color="tab:blue", lw=1.0, zorder=3, label="end effector $x$")
    ax.plot(x[0, 0], x[0, 1], "o", color="tab:blue", ms=5, label="$x(0)$")
    _draw_environment(ax, trace, x)
    units = trace.units["task/position"]
    ax.set_xlabel(f"$x_1$ ({units})")
    ax.set_ylabel(f"$x_2$ ({units})")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    _title(figure, trace)
    return figure


def _draw_environment(ax, trace, x):
    kind = trace.setting("environment.type")
    if kind == "ring":
        center = trace.setting("environment.center")
        radius = trace.setting("environment.radius")
        if center is None or radius is None:
            raise TraceError(f"{trace.path}: scenario environment.type is ring but center or "
                             f"radius is missing")
        angle = numpy.linspace(0.0, 2.0 * math.pi, 721)
        ax.plot(center[0] + radius * numpy.cos(angle), center[1] + radius * numpy.sin(angle),
                color="0.25", lw=2.0, alpha=0.5, zorder=1,
                label=f"ring surface ($\\rho_e$ = {radius} m)")
    elif kind == "wall":
        point = numpy.asarray(trace.setting("environment.point"), dtype=float)
        normal = numpy.asarray(trace.setting("environment.normal"), dtype=float)
        if point.shape != (2,) or normal.shape != (2,) or not numpy.any(normal):
            raise TraceError(f"{trace.path}: scenario environment.type is wall but point or "
                             f"normal is not a 2-vector")
        normal = normal / numpy.linalg.norm(normal)
        tangent = numpy.array([-normal[1], normal[0]])
        span = max(float(numpy.ptp(x[:, 0])), float(numpy.ptp(x[:, 1])), 0.1)
        along = numpy.array([-1.0, 1.0]) * span
        ends = point[None, :] + along[:, None] * tangent[None, :]
        ax.plot(ends[:, 0], ends[:, 1], color="0.25", lw=2.0, alpha=0.5, zorder=1,
                label="wall surface")
        depth = 0.15 * span * normal
        ax.fill([ends[0, 0], ends[1, 0], ends[1, 0] + depth[0], ends[0, 0] + depth[0]],
                [ends[0, 1], ends[1, 1], ends[1, 1] + depth[1], ends[0, 1] + depth[1]],
                color="0.5", alpha=0.15, lw=0, zorder=0, label="inside the wall")


def plot_kinematic_estimates(trace):
    estimate = _columns(trace.need("estimate/kinematic"))
    true = trace.setting("arm.kinematic_parameters")
    units = trace.units["estimate/kinematic"]
    figure, ax = pyplot.subplots(figsize=(8, 4.2))
    for i in range(estimate.shape[1]):
        line, = ax.plot(trace.time, estimate[:, i], lw=1.2,
                        label=f"$\\hat{{\\theta}}_{{k{i + 1}}}$")
        if true is not None and i < len(true):
            ax.axhline(true[i], ls="--", lw=1.0, color=line.get_color(),
                       label=f"true $\\theta_{{k{i + 1}}}$ = {true[i]}")
    ax.set_xlabel("time t (s)")
    ax.set_ylabel(f"kinematic estimates $\\hat{{\\theta}}_k$ ({units})")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    _title(figure, trace)
    return figure


def plot_dynamic_estimates(trace):
    estimate = _columns(trace.need("estimate/dynamic"))
    true = trace.setting("arm.dynamic_parameters")
    p = estimate.shape[1]
    units = component_units(trace.units["estimate/dynamic"], p)
    figure, axes = pyplot.subplots(p, 1, sharex=True, figsize=(8, 1.7 * p + 0.8),
                                   squeeze=False)
    for i in range(p):
        ax = axes[i][0]
        ax.plot(trace.time, estimate[:, i], lw=1.2, label=f"$\\hat{{\\theta}}_{{d{i + 1}}}$")
        if true is not None and i < len(true):
            ax.axhline(true[i], ls="--", lw=1.0, color="0.4",
                       label=f"true $\\theta_{{d{i + 1}}}$ = {true[i]}")
        ax.set_ylabel(f"$\\hat{{\\theta}}_{{d{i + 1}}}$\n({units[i]})", fontsize=8)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=7)
    axes[-1][0].set_xlabel("time t (s)")
    _title(figure, trace)
    return figure


def plot_contact_force(trace):
    force = _columns(trace.need("contact/force"))
    units = trace.units["contact/force"]
    figure, ax = pyplot.subplots(figsize=(8, 4.2))
    for i in range(force.shape[1]):
        ax.plot(trace.time, force[:, i], lw=1.0, label=f"$f_{{e{i + 1}}}$")
    ax.plot(trace.time, numpy.linalg.norm(force, axis=1), lw=1.0, color="0.3", ls=":",
            label="$\\|f_e\\|$")
    if trace.setting("environment.type", "free") == "free":
        ax.text(0.5, 0.9, "free space: no contact", transform=ax.transAxes, ha="center",
                fontsize=9, color="0.4")
    ax.set_xlabel("time t (s)")
    ax.set_ylabel(f"contact force $f_e$ ({units})")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    _title(figure, trace)
    return figure


def plot_torques(trace):
    command = _columns(trace.need("control/torque_command"))
    applied = _columns(trace.need("control/torque"))
    limits = trace.setting("arm.torque_limits")
    n = command.shape[1]
    figure, axes = pyplot.subplots(n, 1, sharex=True, figsize=(8, 2.4 * n + 0.8), squeeze=False)
    for i in range(n):
        ax = axes[i][0]
        ax.plot(trace.time, command[:, i], lw=0.9, color="tab:orange",
                label=f"commanded $\\tau_{i + 1}$, eq. (16)")
        ax.plot(trace.time, applied[:, i], lw=0.9, color="tab:blue",
                label=f"applied $\\tau_{i + 1}$")
        if limits is not None and i < len(limits):
            for sign in (1.0, -1.0):
                ax.axhline(sign * limits[i], ls=":", color="0.3", lw=0.9,
                           label=f"$\\pm T_{i + 1}$ = {limits[i]}" if sign > 0 else None)
        # Commanded peaks far beyond the limit would flatten the applied torque: clip the axis
        # and say so.
        applied_peak = float(numpy.nanmax(numpy.abs(applied[:, i]), initial=0.0))
        command_peak = float(numpy.nanmax(numpy.abs(command[:, i]), initial=0.0))
        scale = max(applied_peak, limits[i] if limits is not None and i < len(limits) else 0.0)
        if scale > 0 and command_peak > 3.0 * scale:
            ax.set_ylim(-1.5 * scale, 1.5 * scale)
            ax.text(0.01, 0.04, f"axis clipped: commanded peak |τ| = {command_peak:.4g} "
                    f"{trace.units['control/torque']}",
                    transform=ax.transAxes, fontsize=7, color="tab:orange")
        ax.set_ylabel(f"$\\tau_{i + 1}$ ({trace.units['control/torque']})")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=7)
    axes[-1][0].set_xlabel("time t (s)")
    _title(figure, trace)
    return figure


def plot_lyapunov(trace):
    values = trace.need("lyapunov/V").reshape(-1)
    figure, ax = pyplot.subplots(figsize=(8, 4.2))
    ax.plot(trace.time, values, lw=1.0)
    finite = values[numpy.isfinite(values)]
    if finite.size and numpy.all(finite > 0):
        ax.set_yscale("log")
    ax.set_xlabel("time t (s)")
    ax.set_ylabel(f"Lyapunov function $V$, eq. (31) ({trace.units['lyapunov/V']})")
    ax.grid(True, alpha=0.3, which="both")
    _title(figure, trace)
    return figure


PLOTTERS = {
    "errors": plot_errors,
    "path": plot_path,
    "kinematic_estimates": plot_kinematic_estimates,
    "dynamic_estimates": plot_dynamic_estimates,
    "contact_force": plot_contact_force,
    "torques": plot_torques,
    "lyapunov": plot_lyapunov,
}


def plot_trace(path, out_dir, prefix="", figures=FIGURES, dpi=120):
    """Writes one PNG per figure into out_dir; returns the files written."""
    trace = Trace(path)
    if trace.time.size == 0:
        raise TraceError(f"{path}: the trace holds no samples")
    os.makedirs(out_dir, exist_ok=True)
    written = []
    for name in figures:
        figure = PLOTTERS[name](trace)
        target = os.path.join(out_dir, f"{prefix}{name}.png")
        save(figure, target, dpi)
        written.append(target)
    return written
