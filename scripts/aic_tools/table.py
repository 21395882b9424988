"""The results table of a sweep, OUT/results.csv: one row per run, its swept values, its
outcome and the /summary metrics that aic-batch wrote to the trace and to result.json."""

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
    fixed_columns = ["run", "run_dir"] + plan["columns"] + ["status", "exit_code",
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
            record.update(status="not_run", exit_code=None, status_message="")
        else:
            record.update(status=result["status"], exit_code=result["exit_code"],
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


def write_table(out_dir, plan, from_traces=False):
    """Writes OUT/results.csv atomically; returns the status counts."""
    header, rows, counts = build_table(out_dir, plan, from_traces)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    for row in rows:
        writer.writerow([format_cell(cell, column) for cell, column in zip(row, header)])
    files.atomic_write(os.path.join(out_dir, "results.csv"), buffer.getvalue())
    return counts


def describe_counts(counts):
    return ", ".join(f"{n} {status}" for status, n in counts.items() if n)
