"""Metrics of a trace for side-by-side tables of controllers (scripts/run-baselines.sh):
the /summary values a sweep tabulates, and the ones that need the samples (contact after a
time, peak torque)."""

import math

import numpy

from . import contact, yamlio

COLUMNS = (
    ("rms_xi_last_quarter_mm", "RMS ξ̃, last quarter (mm)"),
    ("rms_x_last_quarter_mm", "RMS x̃, last quarter (mm)"),
    ("contact_after_2s", "in contact after 2 s (%)"),
    ("peak_torque", "peak applied \\|τ1\\|, \\|τ2\\| (N m)"),
    ("peak_command", "peak commanded \\|τ1\\|, \\|τ2\\| (N m)"),
    ("saturation", "torque saturated (% of time)"),
    ("max_xi_transient_mm", "max ‖ξ̃‖, 0.5-2 s (mm)"),
    ("max_xi_after_2s_mm", "max ‖ξ̃‖ after 2 s (mm)"),
    ("rms_torque_after_2s", "RMS applied τ1, τ2 after 2 s (N m)"),
    ("status", "status"),
    ("verdict", "verdict"),
)


def trace_metrics(path, contact_from=2.0):
    """{column: value} of one trace. The contact fraction counts the logged samples in contact
    (the trace's /contact/inside, penetration δ > 0 as the C++ summary counts it: contact.py)
    among those at t ≥ contact_from (NaN if the run ends before); the peaks, the
    largest ‖ξ̃‖ (0.5 s ≤ t ≤ contact_from, and after) and the RMS torque after contact_from are
    over the logged samples; the RMS values and the saturation fraction are the /summary ones
    (accumulated at every RK4 step); the verdict is the trace's attribute (pass, fail, no
criteria)."""
    import h5py
    with h5py.File(path, "r") as f:
        status = f.attrs.get("status", "")
        status = status.decode() if isinstance(status, bytes) else str(status)
        time = f["/time"][()]
        touching = contact.trace_inside(f, path)
        xi = (numpy.linalg.norm(f["/error/impedance"][()], axis=1) if "/error/impedance" in f
              else numpy.full(time.shape, math.nan))
        torque = f["/control/torque"][()]
        applied = numpy.abs(f["/control/torque"][()])
        command = numpy.abs(f["/control/torque_command"][()])
        scenario = f.attrs.get("scenario", "")
        verdict = f.attrs.get("verdict", "")
        verdict = verdict.decode() if isinstance(verdict, bytes) else str(verdict)
        summary = {name: f["/summary"][name][()] for name in
                   ("rms_impedance_error_last_quarter", "rms_tracking_error_last_quarter",
                    "saturation_fraction")}
    after = time >= contact_from
    in_contact = float(numpy.mean(touching[after])) if numpy.any(after) else math.nan
    tree = yamlio.loads(scenario.decode() if isinstance(scenario, bytes) else scenario, path)
    free = isinstance(tree, dict) and (tree.get("environment") or {}).get("type") == "free"
    transient = (time >= 0.5) & (time <= contact_from)

    def largest(values):
        return 1e3 * float(numpy.max(values)) if values.size else math.nan

    return {
        "max_xi_transient_mm": largest(xi[transient]),
        "max_xi_after_2s_mm": largest(xi[after]),
        "rms_torque_after_2s": ([float(v) for v in numpy.sqrt(numpy.mean(torque[after] ** 2,
                                                                       axis=0))]
                                if numpy.any(after) else [math.nan] * torque.shape[1]),
        "rms_xi_last_quarter_mm": 1e3 * float(summary["rms_impedance_error_last_quarter"]),
        "rms_x_last_quarter_mm": 1e3 * float(summary["rms_tracking_error_last_quarter"]),
        "contact_after_2s": "free space" if free else 100.0 * in_contact,
        "peak_torque": [float(v) for v in numpy.max(applied, axis=0)],
        "peak_command": [float(v) for v in numpy.max(command, axis=0)],
        "saturation": 100.0 * float(summary["saturation_fraction"]),
        "status": status,
        "verdict": verdict or "no verdict in the trace",
    }


def _cell(value):
    if isinstance(value, str):
        return value
    if isinstance(value, list):
        return ", ".join(_cell(v) for v in value)
    if math.isnan(value):
        return "–"
    return f"{value:.4g}"


def markdown_table(rows):
    """rows: [(controller name, metrics)] -> a Markdown table."""
    header = "| controller | " + " | ".join(title for _, title in COLUMNS) + " |"
    rule = "|---|" + "---|" * len(COLUMNS)
    lines = [header, rule]
    for name, metrics in rows:
        lines.append(f"| {name} | " + " | ".join(_cell(metrics[key]) for key, _ in COLUMNS) +
                     " |")
    return "\n".join(lines) + "\n"


def main(argv):
    """python3 -m aic_tools.metrics NAME=TRACE.h5 ... : prints the Markdown table."""
    rows = []
    for argument in argv:
        name, _, path = argument.partition("=")
        if not path:
            raise SystemExit(f"metrics: expected NAME=TRACE.h5, got {argument!r}")
        rows.append((name, trace_metrics(path)))
    print(markdown_table(rows), end="")
    return 0


if __name__ == "__main__":
    import sys
    sys.exit(main(sys.argv[1:]))
