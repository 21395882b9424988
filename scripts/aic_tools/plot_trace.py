"""The paper's figures from one aic-sim trace (docs/hdf5-format.md), as PNG files."""

import math
import os
import re

import numpy

from . import yamlio
from .plotting import make_folder, pyplot, save

FIGURES = ("errors", "path", "kinematic_estimates", "dynamic_estimates", "contact_force",
           "torques", "lyapunov")


# Where the resolved scenario of an arm in physical form records θk and θd.
DERIVED_PARAMETERS = {
    "arm.kinematic_parameters": "arm.physical.derived.kinematic_parameters",
    "arm.dynamic_parameters": "arm.physical.derived.dynamic_parameters",
}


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
        self.diverged_at = None  # time of the last sample kept of a diverged or singular run
        self.steady_from = None  # start of the steady-state insets; None: last quarter

    def _rows(self, keep):
        count = self.time.shape[0]
        for name, values in self.data.items():
            if values.ndim >= 1 and values.shape[0] == count:
                self.data[name] = values[keep]
        self.time = self.data["time"]

    def drop_blown_up_tail(self):
        """Of a diverged (or singular) run, leaves out the tail from the first sample where a value is not
        finite or exceeds 1000 times the largest magnitude (at least 1) of its column over the
        first half of the run: the samples that would flatten every plot."""
        if self.status not in ("diverged", "singular") or self.time.size < 2:
            return
        count = self.time.shape[0]
        first_bad = count
        for name, values in self.data.items():
            if name == "time" or values.shape[0] != count:
                continue
            columns = values.reshape(count, -1)
            half = columns[:max(1, count // 2)]
            with numpy.errstate(invalid="ignore"):
                limit = 1e3 * numpy.maximum(numpy.nanmax(numpy.abs(half), axis=0,
                                                         initial=0.0), 1.0)
                bad = ~numpy.isfinite(columns) | (numpy.abs(columns) > limit)
            rows = numpy.flatnonzero(bad.any(axis=1))
            if rows.size:
                first_bad = min(first_bad, int(rows[0]))
        first_bad = max(first_bad, 1)
        self.diverged_at = float(self.time[first_bad - 1])
        if first_bad < count:
            self._rows(slice(0, first_bad))

    def window(self, start=None, end=None):
        """Keeps the samples with start <= t <= end."""
        keep = numpy.ones(self.time.shape[0], dtype=bool)
        if start is not None:
            keep &= self.time >= start
        if end is not None:
            keep &= self.time <= end
        if not keep.any():
            raise TraceError(f"{self.path}: no sample in the time window [{start}, {end}] s "
                             f"(the trace spans [{self.time[0]:g}, {self.time[-1]:g}] s)")
        self._rows(keep)

    def has(self, name):
        return name in self.data and self.data[name].shape[0] == self.time.shape[0]

    def need(self, name):
        if not self.has(name):
            raise TraceError(f"{self.path}: no dataset /{name} with one row per time sample")
        return self.data[name]

    def setting(self, dotted, default=None):
        """A key of the run's resolved scenario; the base parameters of an arm given in
        physical form are read from the record of their derivation."""
        for key in (dotted, DERIVED_PARAMETERS.get(dotted)):
            if key is None:
                continue
            try:
                return yamlio.lookup(self.scenario, key)
            except KeyError:
                pass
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
    """Splits a units string per component: by ranges, 'N m s^2/rad (1-3), N m (4-5)' (the closed
    forms' traces), or by counts, 'N m s²/rad ×3, N m ×2' (a serial arm's)."""
    parts = re.findall(r"\s*([^,()]+?)\s*\((\d+)-(\d+)\)", units or "")
    result = [units] * count
    if parts:
        for unit, first, last in parts:
            for i in range(int(first) - 1, min(int(last), count)):
                result[i] = unit
        return result
    counted = re.findall(r"\s*([^,×]+?)\s*×\s*(\d+)", units or "")
    if counted:
        result = [unit for unit, times in counted for _ in range(int(times))][:count]
        result += [units] * (count - len(result))
    return result


def typeset_units(units):
    """Units as mathtext: products with a centred dot and powers as superscripts, e.g.
    'N m s^2/rad' -> 'N·m·s$^{2}$/rad'."""
    text = re.sub(r"(?<=[A-Za-z0-9])\s+(?=[A-Za-z])", "\u00b7", str(units or ""))
    return re.sub(r"\^(-?\d+)", r"$^{\1}$", text)


def scenario_name(trace):
    """A name for the run from its stored scenario: the arm, the environment, the path and
    the potential, e.g. 'planar2r on a ring (k_e = 5000 N/m), circle path, pd potential'."""
    parts = [str(trace.setting("arm.model", "arm"))]
    kind = trace.setting("environment.type")
    if kind == "ring":
        parts[0] += f" on a ring (k_e = {trace.setting('environment.stiffness'):g} N/m)"
    elif kind == "wall":
        parts[0] += f" at a wall (k_e = {trace.setting('environment.stiffness'):g} N/m)"
    elif kind == "plane":
        parts[0] += f" at a plane{_stiffness_text(trace)}"
    elif kind == "sphere":
        side = {"inside": "inside a sphere", "outside": "outside a sphere"}.get(
            trace.setting("environment.free_side"), "at a sphere")
        parts[0] += f" {side}{_stiffness_text(trace)}"
    elif kind == "free":
        parts[0] += " in free space"
    if trace.setting("path.type"):
        parts.append(f"{trace.setting('path.type')} path")
    if trace.setting("controller.potential"):
        parts.append(f"{trace.setting('controller.potential')} potential")
    return ", ".join(parts)


def _stiffness_text(trace):
    stiffness = trace.setting("environment.stiffness")
    return f" (k_e = {stiffness:g} N/m)" if isinstance(stiffness, (int, float)) else ""


def _title(figure, trace):
    name = getattr(trace, "title", None) or scenario_name(trace)
    if trace.status and trace.status != "completed":
        name += f" ({trace.status})"
    figure.suptitle(f"{name}\n{os.path.basename(trace.path)}", fontsize=9)


def _mark_divergence(ax, trace):
    if trace.diverged_at is not None:
        ax.axvline(trace.diverged_at, color="tab:red", lw=1.0, ls="-.", zorder=6)
        ax.text(trace.diverged_at, 0.98, f" {trace.status} at t = {trace.diverged_at:.6g} s",
                transform=ax.get_xaxis_transform(), color="tab:red", fontsize=7, ha="right",
                va="top", rotation=90)


def _steady_inset(ax, trace, series):
    """An inset over the steady part of the run (from trace.steady_from, or the last quarter of
    what is shown) with its own axis limits, so a millimetre error is visible under a 0.25 m
    transient. `series` is [(values, style)]; returns the inset axes, or None."""
    t = trace.time
    if t.size < 4:
        return None
    start = trace.steady_from if trace.steady_from is not None else t[0] + 0.75 * (t[-1] - t[0])
    part = t >= start
    if part.sum() < 2:
        return None
    inset = ax.inset_axes([0.58, 0.52, 0.4, 0.44])
    low, high = math.inf, -math.inf
    for values, style in series:
        inset.plot(t[part], values[part], **style)
        finite = values[part][numpy.isfinite(values[part])]
        if finite.size:
            low, high = min(low, float(finite.min())), max(high, float(finite.max()))
    if math.isfinite(low):
        pad = 0.05 * (high - low) if high > low else max(abs(high), 1e-12) * 0.05
        inset.set_ylim(low - pad, high + pad)
    inset.set_xlim(float(t[part][0]), float(t[-1]))
    inset.set_title(f"from t = {float(t[part][0]):.4g} s", fontsize=6, pad=2)
    inset.tick_params(labelsize=6)
    inset.grid(True, alpha=0.3)
    inset.set_label("steady state")
    return inset


def _apply_limits(figure, trace, name):
    limits = getattr(trace, "limits", {}).get(name)
    if limits is None:
        return
    for ax in figure.axes:
        if ax.get_label() not in ("steady state", "<colorbar>", "legend", "3-D view"):
            ax.set_ylim(*limits)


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
            ax.set_ylabel(f"${symbol}_{{{i + 1}}}$ ({typeset_units(units)})")
            _steady_inset(ax, trace, [(values[:, i], {"lw": 0.8})])
            _mark_divergence(ax, trace)
            if i == 0:
                ax.set_title(label)
            ax.grid(True, alpha=0.3)
    for column in range(2):
        axes[-1][column].set_xlabel("time t (s)")
    _title(figure, trace)
    return figure


ARM_POSES = (("first", "0.65"), ("last", "0.25"))  # (which row, colour) of the drawn arm


def arm_poses(trace):
    """The arm at the first and the last row of the window: [(label, colour, points)], points
    (n + 1)×m from the base joint's origin through every joint's to the tip, from
    /arm/joint_origins and /task/position; none for a trace without the joints' origins."""
    if not (trace.has("arm/joint_origins") and trace.has("task/position")):
        return []
    x = _columns(trace.data["task/position"])
    origins = _columns(trace.data["arm/joint_origins"])
    m = x.shape[1]
    if len(x) == 0 or origins.shape[1] % m != 0:
        return []
    poses = []
    for which, colour in ARM_POSES:
        row = 0 if which == "first" else len(x) - 1
        points = numpy.vstack([origins[row].reshape(-1, m), x[row]])
        poses.append((f"arm at t = {trace.time[row]:.3g} s", colour, points))
    return poses


def _draw_arm(ax, poses, axes):
    """The arm's poses as links (lines) and joints (dots) in the task axes `axes` of `ax`."""
    for label, colour, points in poses:
        ax.plot(*(points[:, a] for a in axes), "-o", color=colour, lw=2.2, ms=3.5, zorder=2,
                label=label)


def plot_path(trace):
    x = _columns(trace.need("task/position"))
    if x.shape[1] != 2:
        figure = path_projections(trace, [(trace.time, x, "end effector $x$", "tab:blue")],
                                  "tab:orange")
        _title(figure, trace)
        return figure
    figure, ax = pyplot.subplots(figsize=(6.4, 6.0))
    if trace.has("task/desired"):
        desired = _columns(trace.data["task/desired"])
        if numpy.all(numpy.ptp(desired, axis=0) < 1e-12):  # a setpoint
            ax.plot(desired[0, 0], desired[0, 1], "x", color="tab:orange", ms=9, mew=2,
                    label="desired $x_d$ (setpoint)")
        else:
            ax.plot(desired[:, 0], desired[:, 1], "--", color="tab:orange", lw=1.2, zorder=4,
                    label="desired $x_d$")
    ax.plot(x[:, 0], x[:, 1], color="tab:blue", lw=1.0, zorder=3, label="end effector $x$")
    ax.plot(x[0, 0], x[0, 1], "o", color="tab:blue", ms=5, label="$x(0)$")
    _draw_arm(ax, arm_poses(trace), (0, 1))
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
                color="0.1", lw=1.0, ls=(0, (6, 3)), zorder=5,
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
        ax.plot(ends[:, 0], ends[:, 1], color="0.1", lw=1.0, ls=(0, (6, 3)), zorder=5,
                label="wall surface")
        depth = 0.15 * span * normal
        ax.fill([ends[0, 0], ends[1, 0], ends[1, 0] + depth[0], ends[0, 0] + depth[0]],
                [ends[0, 1], ends[1, 1], ends[1, 1] + depth[1], ends[0, 1] + depth[1]],
                color="0.5", alpha=0.15, lw=0, zorder=0, label="inside the wall")
    elif kind in ("plane", "sphere"):  # in the plane a plane is always seen edge-on
        _draw_surface_projection(ax, environment(trace, 2), (0, 1), x)


# A plane is drawn in a projection when it is seen edge-on there: the components of its unit
# normal along the axes left out of the projection are at most this.
EDGE_ON = 1e-9
SURFACE_STYLE = {"color": "0.1", "lw": 1.0, "ls": (0, (6, 3)), "zorder": 5}


def _vector(trace, key, m, what):
    value = trace.setting(key)
    try:
        vector = numpy.asarray(value, dtype=float)
    except (TypeError, ValueError):
        vector = None
    if vector is None or vector.shape != (m,) or not numpy.all(numpy.isfinite(vector)):
        raise TraceError(f"{trace.path}: scenario {key} of a {what} is not a list of {m} numbers "
                         f"(the trace has {m} task columns): {value!r}")
    return vector


def environment(trace, m):
    """The plane or sphere of the stored scenario, for a task of m coordinates: None (free
    space or none given), {"kind": "plane", "point", "normal" (unit)} or {"kind": "sphere",
    "center", "radius", "free_side" ("inside", "outside" or None when not given)}. Only the
    environment keys are read."""
    kind = trace.setting("environment.type")
    if kind in (None, "free"):
        return None
    if kind in ("ring", "wall"):
        raise TraceError(f"{trace.path}: scenario environment.type is {kind}, a planar surface, "
                         f"but the trace has {m} task columns (in space: plane or sphere)")
    if kind == "plane":
        point = _vector(trace, "environment.point", m, "plane")
        normal = _vector(trace, "environment.normal", m, "plane")
        if not numpy.any(normal):
            raise TraceError(f"{trace.path}: scenario environment.normal of a plane is zero")
        return {"kind": "plane", "point": point, "normal": normal / numpy.linalg.norm(normal)}
    if kind == "sphere":
        center = _vector(trace, "environment.center", m, "sphere")
        radius = trace.setting("environment.radius")
        if (isinstance(radius, bool) or not isinstance(radius, (int, float))
                or not math.isfinite(radius) or radius <= 0):
            raise TraceError(f"{trace.path}: scenario environment.radius of a sphere is not a "
                             f"number > 0: {radius!r}")
        side = trace.setting("environment.free_side")
        if side not in (None, "inside", "outside"):
            raise TraceError(f"{trace.path}: scenario environment.free_side of a sphere is "
                             f"{side!r} (expected inside or outside)")
        return {"kind": "sphere", "center": center, "radius": radius, "free_side": side}
    raise TraceError(f"{trace.path}: scenario environment.type {kind!r} cannot be drawn in "
                     f"{m} task coordinates (expected free, plane or sphere)")


def _sphere_label(surface, what):
    side = {"inside": ", free space inside", "outside": ", free space outside"}.get(
        surface["free_side"], "")
    return f"sphere {what} ($\\rho_e$ = {surface['radius']} m{side})"


def _draw_surface_projection(ax, surface, pair, x):
    """The plane or sphere in the projection on the task axes `pair` (i, j): a sphere's outline
    circle; a plane's trace line when it is seen edge-on (its normal has no component along the
    other axes). Returns None, or why the plane is not drawn. `x`: the points shown (N×m)."""
    if surface is None:
        return None
    i, j = pair
    if surface["kind"] == "sphere":
        angle = numpy.linspace(0.0, 2.0 * math.pi, 721)
        center, radius = surface["center"], surface["radius"]
        ax.plot(center[i] + radius * numpy.cos(angle), center[j] + radius * numpy.sin(angle),
                label=_sphere_label(surface, "outline"), **SURFACE_STYLE)
        return None
    normal, point = surface["normal"], surface["point"]
    others = [k for k in range(normal.size) if k not in pair]
    if any(abs(normal[k]) > EDGE_ON for k in others):
        parallel = abs(normal[i]) <= EDGE_ON and abs(normal[j]) <= EDGE_ON
        return "plane not drawn: " + ("parallel to this view" if parallel else
                                      "oblique to this view")
    normal = numpy.array([normal[i], normal[j]])
    normal /= numpy.linalg.norm(normal)
    tangent = numpy.array([-normal[1], normal[0]])
    shown = x[:, [i, j]]
    middle = 0.5 * (shown.min(axis=0) + shown.max(axis=0))
    center = middle + float(numpy.dot(point[[i, j]] - middle, normal)) * normal
    span = max(0.75 * float(numpy.max(numpy.ptp(shown, axis=0))), 0.01)
    ends = center[None, :] + (numpy.array([-1.0, 1.0]) * span)[:, None] * tangent[None, :]
    ax.plot(ends[:, 0], ends[:, 1], label="plane surface (edge-on)", **SURFACE_STYLE)
    depth = 0.15 * span * normal
    ax.fill([ends[0, 0], ends[1, 0], ends[1, 0] + depth[0], ends[0, 0] + depth[0]],
            [ends[0, 1], ends[1, 1], ends[1, 1] + depth[1], ends[0, 1] + depth[1]],
            color="0.5", alpha=0.15, lw=0, zorder=0, label="beyond the plane")
    return None


def _plane_in_box(point, normal, low, high):
    """The polygon where a plane cuts the box [low, high] (3-vectors): its corners in order
    around it, or None where it does not cut the box."""
    corners = numpy.array([[(low, high)[(k >> axis) & 1][axis] for axis in range(3)]
                           for k in range(8)])
    side = (corners - point) @ normal
    cuts = [corners[k] for k in range(8) if side[k] == 0.0]
    for first in range(8):
        for axis in range(3):
            second = first | (1 << axis)
            a, b = side[first], side[second]
            if second != first and a * b < 0.0:
                cuts.append(corners[first] + a / (a - b) * (corners[second] - corners[first]))
    if len(cuts) < 3:
        return None
    cuts = numpy.array(cuts)
    middle = cuts.mean(axis=0)
    spread = cuts - middle
    u = spread[numpy.argmax(numpy.linalg.norm(spread, axis=1))]
    if not numpy.linalg.norm(u) > 0.0:
        return None
    u = u / numpy.linalg.norm(u)
    v = numpy.cross(normal, u)
    return cuts[numpy.argsort(numpy.arctan2(spread @ v, spread @ u))]


def _draw_view_3d(ax, trace, series, desired, setpoint, desired_color, surface, poses=()):
    if desired is not None:
        if setpoint:
            ax.plot([desired[0, 0]], [desired[0, 1]], [desired[0, 2]], "x", color=desired_color,
                    ms=9, mew=2, label="desired $x_d$ (setpoint)")
        else:
            ax.plot(desired[:, 0], desired[:, 1], desired[:, 2], "--", color=desired_color,
                    lw=1.2, label="desired $x_d$")
    for _, x, label, color in series:
        ax.plot(x[:, 0], x[:, 1], x[:, 2], color=color, lw=1.0, label=label)
    if len(series) == 1:
        _, x, _, color = series[0]
        ax.plot([x[0, 0]], [x[0, 1]], [x[0, 2]], "o", color=color, ms=5, label="$x(0)$")
    _draw_arm(ax, poses, (0, 1, 2))
    shown = numpy.vstack([x for _, x, _, _ in series] +
                         ([desired] if desired is not None else []) +
                         [points for _, _, points in poses])
    low, high = shown.min(axis=0), shown.max(axis=0)
    if surface is not None and surface["kind"] == "sphere":
        low = numpy.minimum(low, surface["center"] - surface["radius"])
        high = numpy.maximum(high, surface["center"] + surface["radius"])
    middle = 0.5 * (low + high)
    half = max(0.55 * float(numpy.max(high - low)), 0.01)
    low, high = middle - half, middle + half
    title = "3-D view"
    if surface is not None and surface["kind"] == "sphere":
        u, v = numpy.meshgrid(numpy.linspace(0.0, 2.0 * math.pi, 25),
                              numpy.linspace(0.0, math.pi, 13))
        center, radius = surface["center"], surface["radius"]
        ax.plot_wireframe(center[0] + radius * numpy.cos(u) * numpy.sin(v),
                          center[1] + radius * numpy.sin(u) * numpy.sin(v),
                          center[2] + radius * numpy.cos(v), color="0.4", lw=0.4, alpha=0.5,
                          label=_sphere_label(surface, "surface"))
    elif surface is not None:
        from mpl_toolkits.mplot3d.art3d import Poly3DCollection
        polygon = _plane_in_box(surface["point"], surface["normal"], low, high)
        if polygon is None:
            title += "\n(plane not drawn: it does not cross this box)"
        else:
            patch = Poly3DCollection([polygon], facecolor="0.5", edgecolor="0.1", alpha=0.25,
                                     label="plane surface")
            ax.add_collection3d(patch)
    ax.set_xlim(low[0], high[0])
    ax.set_ylim(low[1], high[1])
    ax.set_zlim(low[2], high[2])
    ax.set_box_aspect((1.0, 1.0, 1.0))
    units = trace.units.get("task/position", "")
    ax.set_xlabel(f"$x_1$ ({units})", fontsize=8)
    ax.set_ylabel(f"$x_2$ ({units})", fontsize=8)
    ax.set_zlabel(f"$x_3$ ({units})", fontsize=8)
    ax.tick_params(labelsize=6)
    ax.set_title(title, fontsize=9)


def path_projections(trace, series, desired_color):
    """The path of a task of m != 2 coordinates, drawn from the stored scenario of `trace`:
    for m >= 3 one panel per pair of task axes (x1–x2, x1–x3, x2–x3 for m = 3, each with equal
    aspect) with the desired path, each path of `series` [(x (N×m), label, colour)], x(0)
    when there is one path, and the plane or sphere where a projection shows it honestly
    (_draw_surface_projection); for m = 3 also a 3-D view. For m = 1, x1 against time."""
    m = series[0][1].shape[1]
    units = trace.units.get("task/position", "")
    surface = environment(trace, m)
    desired = _columns(trace.data["task/desired"]) if trace.has("task/desired") else None
    setpoint = desired is not None and bool(numpy.all(numpy.ptp(desired, axis=0) < 1e-12))
    if m == 1:
        return _path_over_time(trace, series, desired, desired_color, surface)
    shown = numpy.vstack([x for _, x, _, _ in series])
    # The arm, when one trace is drawn (overlaid traces would draw several arms).
    poses = arm_poses(trace) if len(series) == 1 else []
    pairs = [(i, j) for i in range(m) for j in range(i + 1, m)]
    panels = len(pairs) + (1 if m == 3 else 0)
    columns = 2 if panels <= 4 else 3
    rows = -(-panels // columns)
    figure = pyplot.figure(figsize=(5.4 * columns, 5.0 * rows + 1.4))
    grid = figure.add_gridspec(rows + 1, columns, height_ratios=[1.0] * rows + [0.22])
    handles = {}
    for index, (i, j) in enumerate(pairs):
        ax = figure.add_subplot(grid[index // columns, index % columns],
                                label=f"x{i + 1}-x{j + 1}")
        if desired is not None:
            if setpoint:
                ax.plot(desired[0, i], desired[0, j], "x", color=desired_color, ms=9, mew=2,
                        label="desired $x_d$ (setpoint)")
            else:
                ax.plot(desired[:, i], desired[:, j], "--", color=desired_color, lw=1.2,
                        zorder=4, label="desired $x_d$")
        for _, x, label, color in series:
            ax.plot(x[:, i], x[:, j], color=color, lw=1.0, zorder=3, label=label)
        if len(series) == 1:
            _, x, _, color = series[0]
            ax.plot(x[0, i], x[0, j], "o", color=color, ms=5, label="$x(0)$")
        _draw_arm(ax, poses, (i, j))
        missing = _draw_surface_projection(ax, surface, (i, j), shown)
        ax.set_xlabel(f"$x_{{{i + 1}}}$ ({units})")
        ax.set_ylabel(f"$x_{{{j + 1}}}$ ({units})")
        title = f"projection on $x_{{{i + 1}}}$–$x_{{{j + 1}}}$"
        ax.set_title(title + (f"\n({missing})" if missing else ""), fontsize=9)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, alpha=0.3)
        for handle, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, handle)
    if m == 3:
        ax = figure.add_subplot(grid[(panels - 1) // columns, (panels - 1) % columns],
                                projection="3d", label="3-D view")
        _draw_view_3d(ax, trace, series, desired, setpoint, desired_color, surface, poses)
    # One legend for every panel, in a row of its own below them.
    legend = figure.add_subplot(grid[rows, :], label="legend")
    legend.axis("off")
    legend.legend(list(handles.values()), list(handles), loc="center", ncol=3, fontsize=8,
                  frameon=False)
    return figure


def _path_over_time(trace, series, desired, desired_color, surface):
    figure, ax = pyplot.subplots(figsize=(8, 4.2))
    if desired is not None:
        ax.plot(trace.time, desired[:, 0], "--", color=desired_color, lw=1.2, zorder=4,
                label="desired $x_d$")
    for time, x, label, color in series:
        ax.plot(time, x[:, 0], color=color, lw=1.0, zorder=3, label=label)
    if surface is not None and surface["kind"] == "plane":
        ax.axhline(surface["point"][0], label="plane surface", **SURFACE_STYLE)
    elif surface is not None:
        for sign in (-1.0, 1.0):
            ax.axhline(surface["center"][0] + sign * surface["radius"],
                       label=_sphere_label(surface, "surface") if sign > 0 else None,
                       **SURFACE_STYLE)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel(f"$x_1$ ({trace.units.get('task/position', '')})")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    return figure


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
    _steady_inset(ax, trace, [(estimate[:, i], {"lw": 0.8}) for i in range(estimate.shape[1])])
    _mark_divergence(ax, trace)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel(f"kinematic estimates $\\hat{{\\theta}}_k$ ({typeset_units(units)})")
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
        ax.set_ylabel(f"$\\hat{{\\theta}}_{{d{i + 1}}}$\n({typeset_units(units[i])})", fontsize=8)
        _steady_inset(ax, trace, [(estimate[:, i], {"lw": 0.8})])
        _mark_divergence(ax, trace)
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
    _mark_divergence(ax, trace)
    ax.set_ylabel(f"contact force $f_e$ ({typeset_units(units)})")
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
        ax.set_ylabel(f"$\\tau_{i + 1}$ ({typeset_units(trace.units['control/torque'])})")
        _mark_divergence(ax, trace)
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
    _mark_divergence(ax, trace)
    ax.set_ylabel(f"Lyapunov function $V$, eq. (31) ({typeset_units(trace.units['lyapunov/V'])})")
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


def load(path, start=None, end=None, steady_from=None, limits=None, title=None):
    """The trace prepared for plotting: a diverged run's blown-up tail left out, the time
    window [start, end] s, the start of the steady-state insets, y-axis limits per figure
    ({name: (low, high)}) and a title (default: from the scenario)."""
    trace = Trace(path)
    if trace.time.size == 0:
        raise TraceError(f"{path}: the trace holds no samples")
    trace.drop_blown_up_tail()
    trace.window(start, end)
    trace.steady_from = steady_from
    trace.limits = dict(limits or {})
    trace.title = title
    return trace


def make_figure(trace, name):
    figure = PLOTTERS[name](trace)
    _apply_limits(figure, trace, name)
    return figure


def plot_trace(path, out_dir, prefix="", figures=FIGURES, dpi=120, **options):
    """Writes one PNG per figure into out_dir; returns the files written. `options` are those
    of load()."""
    trace = load(path, **options)
    make_folder(out_dir)
    written = []
    for name in figures:
        figure = make_figure(trace, name)
        target = os.path.join(out_dir, f"{prefix}{name}.png")
        save(figure, target, dpi)
        written.append(target)
    return written
