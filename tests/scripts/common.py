"""Shared helpers of the script tests: where things are, and running the scripts.

Environment (set by CMakeLists.txt): AIC_SOURCE_DIR (the source tree), AIC_SIM (the aic-sim
binary; tests that run it fail without it), AIC_TEST_SCRATCH (a folder for outputs).
"""

import glob
import os
import shutil
import subprocess
import sys
import tempfile

SOURCE_DIR = os.environ.get("AIC_SOURCE_DIR",
                            os.path.dirname(os.path.dirname(os.path.dirname(
                                os.path.abspath(__file__)))))
SCRIPTS_DIR = os.path.join(SOURCE_DIR, "scripts")
AIC_SWEEP = os.path.join(SCRIPTS_DIR, "aic-sweep")
AIC_PLOT = os.path.join(SCRIPTS_DIR, "aic-plot")
TEST1 = os.path.join(SOURCE_DIR, "configs", "paper", "test1_unconstrained.yaml")
TEST2 = os.path.join(SOURCE_DIR, "configs", "paper", "test2_ring_contact.yaml")

sys.path.insert(0, SCRIPTS_DIR)


def aic_sim():
    path = os.environ.get("AIC_SIM")
    if not path or not os.access(path, os.X_OK):
        raise RuntimeError("AIC_SIM must name the aic-sim binary (CTest sets it)")
    return path


def scratch(name):
    """A fresh folder for one test's outputs, kept for inspection until the same test runs
    again (then the folders of its earlier runs are removed)."""
    base = os.environ.get("AIC_TEST_SCRATCH") or tempfile.gettempdir()
    os.makedirs(base, exist_ok=True)
    if os.environ.get("AIC_TEST_SCRATCH"):
        for old in glob.glob(os.path.join(glob.escape(base), f"{name}-*")):
            if old not in _CREATED:
                shutil.rmtree(old, ignore_errors=True)
    folder = tempfile.mkdtemp(prefix=name + "-", dir=base)
    _CREATED.add(folder)
    return folder


_CREATED = set()


def decoy_python_path(folder):
    """PATH with a `python3` first that fails: the scripts must not depend on it."""
    bin_dir = os.path.join(folder, "decoy-bin")
    os.makedirs(bin_dir, exist_ok=True)
    decoy = os.path.join(bin_dir, "python3")
    with open(decoy, "w") as stream:
        stream.write("#!/bin/sh\necho 'decoy python3 on PATH was used' >&2\nexit 97\n")
    os.chmod(decoy, 0o755)
    return bin_dir + os.pathsep + os.environ.get("PATH", "")


def run(command, env=None, timeout=300, **kwargs):
    """Runs a script (directly, through its shebang); returns CompletedProcess with text."""
    full_env = dict(os.environ)
    full_env.update(env or {})
    return subprocess.run(command, env=full_env, capture_output=True, text=True,
                          timeout=timeout, stdin=subprocess.DEVNULL, **kwargs)


def read_table(path):
    import csv
    with open(path, newline="") as stream:
        rows = list(csv.DictReader(stream))
    with open(path, newline="") as stream:
        header = next(csv.reader(stream))
    return header, rows


def write(path, text):
    with open(path, "w") as stream:
        stream.write(text)
    return path


def read_text(path):
    with open(path) as stream:
        return stream.read()


# The channels of a trace (docs/hdf5-format.md, lib/simulation/include/aic/simulation/trace.hpp):
# name -> (columns: "n", "m", "r", "p" or None for one column, units, column dimension).
TRACE_CHANNELS = {
    "joint/position": ("n", "rad", "joint"),
    "joint/velocity": ("n", "rad/s", "joint"),
    "joint/acceleration_estimate": ("n", "rad/s^2", "joint"),
    "task/position": ("m", "m", "task_axis"),
    "task/desired": ("m", "m", "task_axis"),
    "task/impedance_offset": ("m", "m", "task_axis"),
    "error/impedance": ("m", "m", "task_axis"),
    "error/tracking": ("m", "m", "task_axis"),
    "estimate/kinematic": ("r", "m", "kinematic_parameter"),
    "estimate/dynamic": ("p", None, "dynamic_parameter"),
    "contact/force": ("m", "N", "task_axis"),
    "contact/inside": (None, "1", None),
    "control/torque_command": ("n", "N m", "joint"),
    "control/torque": ("n", "N m", "joint"),
    "lyapunov/V": (None, "J (mixed)", None),
}
COLUMN_LABELS = {"joint": "q", "task_axis": "x", "kinematic_parameter": "theta_k",
                 "dynamic_parameter": "theta_d"}


def write_trace(path, scenario, time, sizes, data=None, dynamic_units="N m s^2/rad",
                status="completed"):
    """Writes a trace of format version 3 in aic-sim's layout: the root attributes, every
    channel with its units, /time as the dimension scale of axis 0 (and its hard link in each
    group), and the column labels (q1.., x1.., theta_k1.., theta_d1..) as the scales of axis 1.
    `sizes`: {"n", "m", "r", "p"}; `data`: {channel: array} for the channels to set, the others
    get distinct smooth columns. `scenario`: the YAML text of the root attribute."""
    import h5py
    import numpy
    time = numpy.asarray(time, dtype=float)
    data = dict(data or {})
    with h5py.File(path, "w") as f:
        for key, value in (("format", "aic-trace"), ("software_version", "0.1.0"),
                           ("source_revision", "test"), ("scenario", scenario),
                           ("status", status), ("status_message", ""),
                           ("created_utc", "2026-12-23T00:00:00Z")):
            f.attrs[key] = value
        f.attrs["format_version"] = numpy.int64(3)
        clock = f.create_dataset("time", data=time, maxshape=(None,), chunks=True)
        clock.attrs["units"], clock.attrs["description"] = "s", "simulated time t"
        clock.make_scale("time")
        scales = {}
        for index, (name, (size, units, dimension)) in enumerate(TRACE_CHANNELS.items()):
            group_name, _ = name.split("/")
            group = f.require_group(group_name)
            if "time" not in group:
                group["time"] = clock  # a hard link, not a copy
            count = sizes[size] if size else None
            if name in data:
                values = numpy.asarray(data[name], dtype=float)
            elif count is None:
                values = 1.0 + numpy.cos(time + index)
            else:
                values = numpy.column_stack([0.1 * (index + 1) * numpy.sin((k + 1) * time + index)
                                             for k in range(count)])
            expected = (time.size,) if count is None else (time.size, count)
            if values.shape != expected:
                raise ValueError(f"write_trace: /{name} has shape {values.shape}, not {expected}")
            dataset = f.create_dataset(name, data=values, maxshape=(None,) + values.shape[1:],
                                       chunks=True)
            dataset.attrs["units"] = units if units is not None else dynamic_units
            dataset.attrs["description"] = name
            dataset.dims[0].attach_scale(clock)
            if dimension is not None:
                key = (group_name, dimension)
                if key not in scales:
                    labels = [f"{COLUMN_LABELS[dimension]}{k + 1}" for k in range(count)]
                    scale = group.create_dataset(dimension, data=labels,
                                                 dtype=h5py.string_dtype())
                    scale.make_scale(dimension)
                    scales[key] = scale
                dataset.dims[1].attach_scale(scales[key])
    return path
