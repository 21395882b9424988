"""The results table of a sweep, OUT/results.csv: one row per run, its swept values, its
outcome, its verdict and the /summary metrics that aic-batch wrote to the trace and to
result.json; and, for a sweep with replicates or random draws, OUT/points.csv: one row per
point, the statistics of its runs."""

import csv
import io
import math
import os

from . import files, folder, yamlio

# Summary metrics that count things: written as integers (a float64 in the trace).
COUNT_COLUMNS = ("steps",)


def read_summary(path):
    """[(column, value)] of the /summary group of a trace; vectors become name[i]."""
    import numpy  # here, not at the top: a table from result.json needs neither (0.2 s)
    h5py = _h5py()
    columns = []
    with h5py.File(path, "r") as trace:
        if "summary" not in trace:
            return columns
        group = trace["summary"]
        # h5py's low-level calls for the float datasets (every metric is one): a third of the
        # time of the high-level `group[name][()]`, which a table of many runs adds up.
        for raw in group.id:
            name = raw.decode("utf-8") if isinstance(raw, bytes) else raw
            kind = h5py.h5g.get_objinfo(group.id, raw).type
            if kind != h5py.h5g.DATASET:
                continue
            dataset = h5py.h5d.open(group.id, raw)
            if h5py.h5ds.is_scale(dataset):
                continue  # the labels of a vector metric's axis (joint, ...): not a metric
            if dataset.dtype.kind == "f":
                array = numpy.empty(dataset.shape, dtype=numpy.float64)
                dataset.read(h5py.h5s.ALL, h5py.h5s.ALL, array)
            else:
                array = numpy.asarray(group[name][()])
            if array.ndim == 0:
                columns.append((name, _scalar(array.item())))
            else:
                for i, item in enumerate(array.reshape(-1).tolist()):
                    columns.append((f"{name}[{i}]", _scalar(item)))
    return columns


def _h5py():
    """h5py with HDF5's automatic error printing off (h5py turns it off when imported; this says
    so where the sweep reads traces): errors arrive as exceptions, reported in one line."""
    import h5py
    silence = getattr(getattr(h5py, "_errors", None), "silence_errors", None)
    if silence is not None:
        silence()
    return h5py


def _scalar(value):
    if isinstance(value, bytes):
        return value.decode()
    return value


def format_cell(value, column=None):
    """The text of one cell. A metric without a value (NaN in the trace, e.g. the contact
    force of a run that never touched anything) is an empty cell; counts are integers."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if math.isnan(value):
            return ""
        if column in COUNT_COLUMNS and value.is_integer():
            return str(int(value))
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, (list, dict)):
        return yamlio.flow(value)
    return str(value)


def swept_cells(plan, run):
    cells = {}
    for key in plan["parameters"]:
        value = run["values"][key]
        if isinstance(value, list):
            for i, item in enumerate(value):
                cells[f"{key}[{i}]"] = item
        else:
            cells[key] = value
    return cells


def summary_columns(summary):
    """[(column, value)] of the "summary" of a result.json, as read_summary gives them from the
    trace: vectors become name[i], null (NaN in the trace) is None."""
    columns = []
    for name, value in summary.items():
        if isinstance(value, list):
            columns.extend((f"{name}[{i}]", item) for i, item in enumerate(value))
        else:
            columns.append((name, value))
    return columns


def build_table(out_dir, plan, from_traces=False):
    """(header, rows, status counts) of the results table; rows are lists of cells.

    A run's metrics are the "summary" of its result.json (aic-batch writes there the values it
    wrote to the trace's /summary; a run without a trace has none). With `from_traces` they are
    read from each trace instead (`aic-sweep collect`), and a trace that cannot be read is said
    in the run's row."""
    fixed_columns = ["run", "run_dir"] + plan["columns"] + ["status", "verdict", "exit_code",
                                                            "status_message"]
    metric_columns = []
    records = []
    counts = {status: 0 for status in folder.STATUSES}
    for run in plan["runs"]:
        record = {"run": run["index"], "run_dir": f"runs/{run['name']}"}
        record.update(swept_cells(plan, run))
        result = folder.read_result(out_dir, run)
        metrics = []
        if result is None:
            record.update(status="not_run", verdict="", exit_code=None, status_message="")
        else:
            # "pass", "fail" or "no criteria"; empty for a run that wrote no trace.
            record.update(status=result["status"], verdict=result.get("verdict", ""),
                          exit_code=result["exit_code"],
                          status_message=result.get("status_message", ""))
            trace = os.path.join(folder.run_folder(out_dir, run), "trace.h5")
            summary = result.get("summary")
            if not os.path.exists(trace):
                pass
            elif not from_traces:
                if isinstance(summary, dict):
                    metrics = summary_columns(summary)
            else:
                try:
                    metrics = read_summary(trace)
                except (OSError, ValueError, KeyError) as error:
                    if record["status"] in folder.FINAL_STATUSES:
                        record["status"] = "failed"
                    record["status_message"] = f"cannot read the summary of trace.h5: {error}"
        for column, value in metrics:
            if column not in metric_columns:
                metric_columns.append(column)
            record[column] = value
        counts[record["status"]] += 1
        records.append(record)
    header = fixed_columns + metric_columns
    rows = [[record.get(column) for column in header] for record in records]
    return header, rows, counts


def _csv_text(header, rows):
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    for row in rows:
        writer.writerow([format_cell(cell, column) for cell, column in zip(row, header)])
    return buffer.getvalue()


def write_table(out_dir, plan, from_traces=False):
    """Writes OUT/results.csv atomically, and OUT/points.csv when the sweep has replicates or
    random draws; returns the status counts, with the verdicts counted under "pass" and
    "fail" (describe_counts)."""
    header, rows, counts = build_table(out_dir, plan, from_traces)
    files.atomic_write(os.path.join(out_dir, "results.csv"), _csv_text(header, rows))
    if plan.get("replicate") or plan.get("random"):
        point_header, point_rows = point_statistics(plan, header, rows)
        files.atomic_write(os.path.join(out_dir, "points.csv"),
                           _csv_text(point_header, point_rows))
    verdicts = [row[header.index("verdict")] for row in rows]
    counts = Counts(counts)
    counts.verdicts = {"pass": verdicts.count("pass"), "fail": verdicts.count("fail")}
    return counts


class Counts(dict):
    """{status: runs}, and in `verdicts` {"pass": runs, "fail": runs}."""

    verdicts = None


def describe_counts(counts):
    text = ", ".join(f"{n} {status}" for status, n in counts.items() if n)
    verdicts = getattr(counts, "verdicts", None)
    if verdicts and (verdicts["pass"] or verdicts["fail"]):
        text += f"; verdict: {verdicts['pass']} pass, {verdicts['fail']} fail"
    return text


# The statistics of points.csv, for every metric column: NAME_median, NAME_q1, ...
STATISTICS = ("median", "q1", "q3", "min", "max")


def point_key_columns(plan):
    """The swept columns that name a point: every one but the replicates' key and the keys
    drawn at random (a point's runs differ only in those)."""
    drawn = set(plan.get("random") or []) | ({plan["replicate"]} if plan.get("replicate")
                                             else set())
    return [c for c in plan["columns"] if c.split("[")[0] not in drawn]


def _quantiles(values):
    """(median, q1, q3, min, max) of a non-empty list, quartiles linearly interpolated."""
    ordered = sorted(values)

    def at(fraction):
        position = fraction * (len(ordered) - 1)
        low = math.floor(position)
        high = min(low + 1, len(ordered) - 1)
        return ordered[low] + (ordered[high] - ordered[low]) * (position - low)

    return at(0.5), at(0.25), at(0.75), ordered[0], ordered[-1]


def point_statistics(plan, header, rows):
    """(header, rows) of points.csv: per point (the values of point_key_columns, in the order
    the points first appear) the number of runs, how many completed, how many were judged and
    passed, the fraction passing (of the runs with a verdict; empty without criteria), and the
    median, quartiles, minimum and maximum of every numeric metric over the runs where it has
    a value (a run that did not complete is counted in runs but its metrics are left out)."""
    keys = point_key_columns(plan)
    metric_start = header.index("status_message") + 1
    metrics = header[metric_start:]
    groups = {}
    for row in rows:
        cells = dict(zip(header, row))
        groups.setdefault(tuple(format_cell(cells[k], k) for k in keys), []).append(cells)
    out_header = ["point"] + keys + ["runs", "completed", "judged", "passed", "pass_fraction"]
    out_header += [f"{m}_{s}" for m in metrics for s in STATISTICS]
    out_rows = []
    for index, (point, members) in enumerate(groups.items()):
        completed = [m for m in members if m["status"] == "completed"]
        judged = [m for m in members if m["verdict"] in ("pass", "fail")]
        passed = sum(1 for m in judged if m["verdict"] == "pass")
        row = [index] + list(point) + [len(members), len(completed), len(judged), passed,
                                       passed / len(judged) if judged else None]
        for metric in metrics:
            values = [m[metric] for m in completed
                      if isinstance(m.get(metric), (int, float)) and not isinstance(
                          m.get(metric), bool) and math.isfinite(m[metric])]
            row += list(_quantiles(values)) if values else [None] * len(STATISTICS)
        out_rows.append(row)
    return out_header, out_rows
