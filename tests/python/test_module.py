"""The Python module aic (docs/python.md) against aic-sim: aic.run of a paper scenario gives
aic-sim's trace bit for bit, to_xarray() what xarray reads of the file, bad input an
aic.ConfigError naming the key; the module beside h5py in one process.

Environment (set by CMakeLists.txt): PYTHONPATH holding the built package aic, AIC_SIM,
AIC_SOURCE_DIR, AIC_TEST_SCRATCH.
"""

import glob
import os
import subprocess
import sys
import tempfile
import threading
import unittest

import h5py
import numpy

import aic

SOURCE = os.environ["AIC_SOURCE_DIR"]
TEST1 = os.path.join(SOURCE, "configs", "paper", "test1_unconstrained.yaml")
TEST2 = os.path.join(SOURCE, "configs", "paper", "test2_ring_contact.yaml")
DIGITAL = os.path.join(SOURCE, "configs", "digital", "test1_1khz.yaml")
CLOCK = {"wall_time", "steps_per_second"}  # the summary's two metrics of the wall clock


def scratch(name):
    base = os.environ.get("AIC_TEST_SCRATCH") or tempfile.gettempdir()
    os.makedirs(base, exist_ok=True)
    return tempfile.mkdtemp(prefix=name + "-", dir=base)


def aic_sim(config, output, *sets):
    command = [os.environ["AIC_SIM"], config, "-o", output, "--quiet"]
    for s in sets:
        command += ["--set", s]
    done = subprocess.run(command, capture_output=True, text=True)
    # 1 with the trace written: a run that did not complete (the bilateral ring diverges).
    if done.returncode != 0 and not (done.returncode == 1 and os.path.exists(output)):
        raise RuntimeError(f"aic-sim failed: {done.stderr}")


def datasets(path):
    """Every dataset link of a file (the per-group links of /time too): name -> (value, its
    attributes but the dimension-scale ones); strings decoded."""
    out = {}

    def walk(group, prefix):
        for key in group:
            item = group[key]
            name = f"{prefix}{key}"
            if isinstance(item, h5py.Group):
                walk(item, name + "/")
                continue
            attrs = {k: v for k, v in item.attrs.items()
                     if k not in ("DIMENSION_LIST", "REFERENCE_LIST")}
            value = item[()]
            if isinstance(value, numpy.ndarray) and value.dtype.kind in "OS":
                value = [v.decode() if isinstance(v, bytes) else v for v in value.tolist()]
            out[name] = (value, attrs)

    with h5py.File(path, "r") as f:
        walk(f, "")
    return out


def same(a, b):
    if isinstance(a, list) or isinstance(b, list):
        return a == b
    a, b = numpy.asarray(a), numpy.asarray(b)
    return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()


def root_attributes(path):
    with h5py.File(path, "r") as f:
        return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}


def shipped_configs():
    """Every shipped paper and digital scenario and the MuJoCo ones: (name, file, sampled)."""
    import yaml
    out = []
    for folder in ("paper", "digital", "mujoco"):
        for path in sorted(glob.glob(os.path.join(SOURCE, "configs", folder, "*.yaml"))):
            with open(path) as f:
                controller = yaml.safe_load(f)["controller"]
            name = f"{folder}/{os.path.basename(path)[:-len('.yaml')]}"
            out.append((name, path, "sample_period" in controller))
    return out


class RunEqualsAicSim(unittest.TestCase):
    """aic.run of every shipped paper, digital and MuJoCo scenario against aic-sim's files."""

    @classmethod
    def setUpClass(cls):
        cls.folder = scratch("python-run")
        cls.cases = {}
        cls.sampled = {}
        for name, config, sampled in shipped_configs():
            sets = ["simulation.duration=0.4", "output.decimation=3"]
            trace = os.path.join(cls.folder, f"{name.replace('/', '_')}_sim.h5")
            aic_sim(config, trace, *sets)
            result = aic.run(aic.load(config, sets))
            cls.cases[name] = (trace, result)
            cls.sampled[name] = sampled

    def test_every_channel_equals_the_trace_bit_for_bit_with_its_units(self):
        for name, (trace, result) in self.cases.items():
            attributes = root_attributes(trace)
            self.assertEqual(result.status, attributes["status"], name)
            self.assertEqual(result.message, attributes["status_message"], name)
            self.assertEqual(result.status == "completed",
                             name != "paper/test2_bilateral_ring", name)
            stored = datasets(trace)
            channels = [c["path"] for c in result.channels]
            # The float datasets but the summary's and the per-group links of /time.
            expected = ["/" + n for n, (v, _) in stored.items()
                        if not n.startswith("summary/") and not isinstance(v, list)
                        and (n == "time" or not n.endswith("/time"))]
            self.assertEqual(sorted(channels), sorted(expected), name)
            for c in result.channels:
                value, attrs = stored[c["path"].lstrip("/")]
                array = result.traces[c["path"]]
                self.assertEqual(array.dtype, numpy.float64)
                self.assertEqual(array.shape, value.shape, c["path"])
                self.assertEqual(array.tobytes(), value.tobytes(), f"{name} {c['path']}")
                self.assertEqual(attrs["units"].decode() if isinstance(attrs["units"], bytes)
                                 else attrs["units"], c["units"])
            for key, value in result.summary.items():
                if key in CLOCK:
                    continue
                expected = stored[f"summary/{key}"][0]
                self.assertEqual(numpy.asarray(value).tobytes(),
                                 numpy.asarray(expected, dtype=numpy.float64).tobytes(),
                                 f"{name} summary {key}")
            # /summary's datasets but its dimension scales (the labels of its vector metrics).
            with h5py.File(trace, "r") as f:
                metrics = {k for k in f["summary"] if not h5py.h5ds.is_scale(f["summary"][k].id)}
            self.assertEqual(result.summary.keys(), metrics)
            attributes = root_attributes(trace)
            mine = result.attributes
            for key in ("format", "format_version", "software_version", "source_revision",
                        "scenario", "status", "status_message", "verdict"):
                self.assertEqual(mine[key], attributes[key], f"{name} {key}")

    def test_traces_view_the_run_buffers_read_only_and_keep_the_result_alive(self):
        _, result = self.cases["paper/test1_unconstrained"]
        a = result.traces["/error/impedance"]
        b = result.traces["/error/impedance"]
        self.assertTrue(numpy.shares_memory(a, b))  # one buffer, no copy per access
        self.assertFalse(a.flags.writeable)
        self.assertFalse(a.flags.owndata)
        with self.assertRaises(ValueError):
            a[0, 0] = 1.0
        self.assertEqual(a.shape, (result.rows, 2))
        self.assertEqual(result.traces["/time"].shape, (result.rows,))
        # An array outlives every other reference to its result.
        local = aic.run(aic.load(TEST1, {"simulation.duration": 0.05}))
        time = local.traces["/time"]
        expected = time.copy()
        del local
        import gc
        gc.collect()
        numpy.testing.assert_array_equal(time, expected)
        self.assertEqual(time[-1], 0.05)

    def test_write_gives_the_file_aic_sim_writes(self):
        for name, (trace, result) in self.cases.items():
            written = os.path.join(self.folder, f"{name.replace('/', '_')}_written.h5")
            self.assertEqual(str(result.write(written)), written)
            a, b = datasets(trace), datasets(written)
            self.assertEqual(sorted(a), sorted(b), name)
            for key in a:
                if key[len("summary/"):] in CLOCK:
                    continue
                self.assertTrue(same(a[key][0], b[key][0]), f"{name} {key}")
                self.assertEqual(sorted(a[key][1]), sorted(b[key][1]), f"{name} {key}")
            ra, rb = root_attributes(trace), root_attributes(written)
            self.assertEqual(rb.pop("created_utc"), result.attributes["created_utc"])
            ra.pop("created_utc")
            self.assertEqual(ra, rb, name)

    def test_to_xarray_equals_xarray_reading_of_the_file(self):
        import xarray
        for name, (trace, result) in self.cases.items():
            groups = result.groups
            self.assertIn("error", groups)
            self.assertEqual("sensor" in groups, self.sampled.get(name, False), name)
            for group in [None] + groups:
                with xarray.open_dataset(trace, engine="h5netcdf", group=group) as stored:
                    mine = result.to_xarray(group)
                    if group is None:
                        # Two runs, aic-sim's and this one: their start times may be a second
                        # apart (the attribute's resolution).
                        self.assertIn("created_utc", mine.attrs)
                        mine.attrs["created_utc"] = stored.attrs["created_utc"]
                    xarray.testing.assert_identical(mine, stored.load())
                    for variable in mine.variables:
                        self.assertEqual(mine[variable].dtype, stored[variable].dtype,
                                         f"{name} {group} {variable}")
        with self.assertRaises(KeyError):
            result.to_xarray("summary")

    def test_a_diverging_run_returns_its_status_and_partial_traces(self):
        bilateral = os.path.join(SOURCE, "configs", "paper", "test2_bilateral_ring.yaml")
        result = aic.run(aic.load(bilateral, {"simulation.duration": 0.15}))
        self.assertEqual(result.status, "diverged")
        self.assertIn("non-finite", result.message)
        self.assertLess(result.traces["/time"][-1], 0.15)
        self.assertTrue(numpy.isfinite(result.traces["/joint/position"]).all())

    def test_a_summary_only_run_has_no_traces(self):
        result = aic.run(aic.load(TEST1, {"simulation.duration": 0.05,
                                          "output.content": "summary"}))
        self.assertEqual(result.traces, {})
        self.assertIn("rms_impedance_error", result.summary)
        with self.assertRaises(ValueError):
            result.to_xarray()


class BadInput(unittest.TestCase):
    """Every refusal is an aic.ConfigError naming the key, with the loader's message."""

    def assert_refused(self, key, source, overrides=None, fragment=None):
        with self.assertRaises(aic.ConfigError) as caught:
            aic.load(source, overrides)
        error = caught.exception
        self.assertIsInstance(error, ValueError)
        self.assertIn(key, error.keys, str(error))
        self.assertEqual(len(error.keys), len(error.problems))
        if fragment:
            self.assertIn(fragment, str(error))
        return error

    def test_a_misspelt_key(self):
        e = self.assert_refused("controller.impedance.inertai", TEST1,
                                {"controller.impedance.inertai": [1, 1]}, "did you mean")
        self.assertEqual(e.key, "controller.impedance.inertai")
        # The loader's message, as aic-sim prints it.
        self.assertEqual(str(e), "--set controller.impedance.inertai=[1, 1]: "
                                 "controller.impedance.inertai: unknown key "
                                 "(did you mean 'inertia'?)")
        scenario = yaml_dict(TEST1)
        scenario["controller"]["proportinal_gain"] = scenario["controller"].pop(
            "proportional_gain")
        self.assert_refused("controller.proportinal_gain", scenario)

    def test_desired_inertia_at_and_below_zero_and_just_above(self):
        for value in (0.0, -2.0, -1e-300):
            self.assert_refused("controller.impedance.inertia[0]", TEST1,
                                {"controller.impedance.inertia": [value, 1.0]}, "must be > 0")
        scenario = aic.load(TEST1, {"controller.impedance.inertia": [1e-3, 1.0],
                                    "simulation.duration": 0.01})
        self.assertIn("inertia: [0.001, 1.0]", scenario.to_yaml().replace("\n  ", " "))

    def test_a_wrong_type_or_length(self):
        self.assert_refused("controller.impedance.inertia", TEST1,
                            {"controller.impedance.inertia": "abc"}, "expected a list of 2")
        self.assert_refused("controller.impedance.inertia", TEST1,
                            {"controller.impedance.inertia": [1.0, 1.0, 1.0]})
        self.assert_refused("simulation.duration", TEST1, ["simulation.duration={a: 1}"])
        scenario = yaml_dict(TEST1)
        scenario["simulation"]["time_step"] = "fast"
        self.assert_refused("simulation.time_step", scenario)
        scenario = yaml_dict(TEST1)
        scenario["controller"]["impedance"]["inertia"] = numpy.array([1.0, 1.0])
        aic.load(scenario)  # numpy values are numbers
        with self.assertRaises(TypeError):
            aic.load(42)
        with self.assertRaises(TypeError):
            aic.load(TEST1, "simulation.duration=1")
        with self.assertRaises(TypeError):
            aic.load(TEST1, ["simulation.duration"])
        with self.assertRaises(TypeError):
            aic.run(None)

    def test_a_missing_file_names_it(self):
        with self.assertRaises(aic.ConfigError) as caught:
            aic.load(os.path.join(SOURCE, "configs", "no_such.yaml"))
        self.assertIn("no_such.yaml", str(caught.exception))

    def test_an_unwritable_output_is_an_oserror(self):
        result = aic.run(aic.load(TEST1, {"simulation.duration": 0.01}))
        with self.assertRaises(OSError):
            result.write(os.path.join(SOURCE, "no_such_folder", "x.h5"))

    def test_the_interpreter_survives_every_refusal(self):
        # In a child interpreter, so that a crash shows as its exit status.
        code = (
            "import aic, sys\n"
            f"t = {TEST1!r}\n"
            "for o in ({'controller.impedance.inertia': [0, 1]}, {'x.y': 1},\n"
            "          {'controller.impedance.inertia': 'abc'}, ['simulation.duration=-1']):\n"
            "    try:\n"
            "        aic.load(t, o)\n"
            "    except aic.ConfigError as e:\n"
            "        print(e.key)\n"
            "print('alive')\n")
        done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(done.stdout.split(), ["controller.impedance.inertia[0]", "x",
                                               "controller.impedance.inertia",
                                               "simulation.duration", "alive"])


def yaml_dict(path):
    import yaml
    with open(path) as stream:
        return yaml.safe_load(stream)


class BesideH5py(unittest.TestCase):
    """aic and h5py in one process share Debian's shared HDF5 (the module cannot hold the
    library's archive, which is not position-independent code): neither disturbs the other,
    aic leaves HDF5's settings as it finds them, and importing aic changes no setting of the
    process (environment, exit)."""

    def run_child(self, first):
        folder = scratch("python-h5py")
        code = f"""
import atexit, os, sys
env_before = dict(os.environ)
import {first}
import {'h5py' if first == 'aic' else 'aic'}
import h5py, numpy
assert dict(os.environ) == env_before, "importing changed the environment"
atexit.register(lambda: print("exit handlers ran"))
folder = {folder!r}
with h5py.File(os.path.join(folder, "mine.h5"), "w") as f:
    f["x"] = numpy.arange(5.0)
r = aic.run(aic.load({TEST1!r}, {{"simulation.duration": 0.02}}))
path = str(r.write(os.path.join(folder, "run.h5")))
with h5py.File(path, "r") as f:
    assert f["/time"].shape == (21,), f["/time"].shape  # every 10th step
    assert (f["/error/impedance"][()] == r.traces["/error/impedance"]).all()
    try:
        f["/no/such"]
    except KeyError:
        pass
with h5py.File(os.path.join(folder, "mine.h5"), "r") as f:
    assert list(f["x"][()]) == [0, 1, 2, 3, 4]
try:
    h5py.File(os.path.join(folder, "missing.h5"), "r")
except OSError:
    pass
# The file h5py keeps open, aic writes beside and reads again; HDF5's file locks are both
# libraries' defaults.
keep = h5py.File(os.path.join(folder, "mine.h5"), "r")
r.write(os.path.join(folder, "run2.h5"))
keep.close()
print("ok")
"""
        return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)

    def test_both_import_orders_write_and_read_and_exit_normally(self):
        for first in ("aic", "h5py"):
            done = self.run_child(first)
            self.assertEqual(done.returncode, 0, f"{first} first: {done.stderr}")
            self.assertEqual(done.stdout.split("\n")[:2], ["ok", "exit handlers ran"], first)
            self.assertNotIn("HDF5-DIAG", done.stderr)  # no HDF5 error stack printed
            self.assertEqual(done.stderr, "", first)

    def test_the_module_exports_no_hdf5_or_yaml_symbols(self):
        module = glob.glob(os.path.join(os.path.dirname(aic.__file__), "_aic*.so"))
        self.assertEqual(len(module), 1, module)
        done = subprocess.run(["nm", "-D", "--defined-only", module[0]], capture_output=True,
                              text=True)
        self.assertEqual(done.returncode, 0, done.stderr)
        symbols = [line.split()[-1] for line in done.stdout.splitlines() if line.strip()]
        self.assertIn("PyInit__aic", symbols)
        leaked = [s for s in symbols if s.startswith(("H5", "_ZN2H5", "_ZN4YAML", "deflate"))]
        self.assertEqual(leaked, [])
        # The one HDF5 of the process: h5py's.
        import h5py.defs
        def hdf5_of(library):
            done = subprocess.run(["ldd", library], capture_output=True, text=True)
            return sorted(line.split("=>")[1].split()[0] for line in done.stdout.splitlines()
                          if "libhdf5" in line and "=>" in line and "_hl" not in line
                          and "cpp" not in line)
        self.assertEqual(hdf5_of(module[0]), hdf5_of(h5py.defs.__file__))
        self.assertEqual(len(hdf5_of(module[0])), 1)

    def test_hdf5_error_printing_is_left_as_the_host_set_it(self):
        # The host turns HDF5's automatic error printing on (HDF5's default, H5Eprint2) on its
        # thread; aic's runs, writes and failed writes leave it on.
        folder = scratch("python-hdf5-errors")
        code = f"""
import ctypes, glob, os, sys
import aic, h5py
path = [l.split("=>")[1].split()[0] for l in os.popen("ldd " + glob.glob(
    os.path.join(os.path.dirname(aic.__file__), "_aic*.so"))[0]) if "libhdf5_serial.so" in l][0]
hdf5 = ctypes.CDLL(path)
hdf5.H5Eset_auto2.argtypes = [ctypes.c_int64, ctypes.c_void_p, ctypes.c_void_p]
hdf5.H5Eget_auto2.argtypes = [ctypes.c_int64, ctypes.POINTER(ctypes.c_void_p),
                              ctypes.POINTER(ctypes.c_void_p)]
print_function = ctypes.cast(hdf5.H5Eprint2, ctypes.c_void_p).value
assert hdf5.H5Eset_auto2(0, print_function, None) >= 0
def current():
    f, d = ctypes.c_void_p(), ctypes.c_void_p()
    assert hdf5.H5Eget_auto2(0, ctypes.byref(f), ctypes.byref(d)) >= 0
    return f.value
r = aic.run(aic.load({TEST1!r}, {{"simulation.duration": 0.02}}))
r.write(os.path.join({folder!r}, "run.h5"))
try:
    r.write(os.path.join({folder!r}, "no_such_folder", "run.h5"))
except OSError:
    pass
print("after aic:", current() == print_function)
"""
        done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
        self.assertEqual(done.returncode, 0, done.stderr)
        self.assertEqual(done.stdout.strip(), "after aic: True")
        self.assertEqual(done.stderr, "")


class RunsWithoutTheGil(unittest.TestCase):
    def test_python_threads_run_while_aic_runs(self):
        scenario = aic.load(TEST1, {"simulation.duration": 1.0})
        results = []
        worker = threading.Thread(target=lambda: results.append(aic.run(scenario)))
        count = 0
        worker.start()
        while worker.is_alive():
            count += 1
        worker.join()
        self.assertEqual(results[0].status, "completed")
        # Held through the run, the GIL would let this loop turn only between runs' callbacks.
        self.assertGreater(count, 10000)

    def test_ctrl_c_ends_the_run_with_keyboard_interrupt(self):
        code = (
            "import aic, os, signal, threading, time\n"
            f"s = aic.load({TEST1!r}, {{'simulation.duration': 1000.0}})\n"
            "threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT)).start()\n"
            "start = time.monotonic()\n"
            "try:\n"
            "    aic.run(s)\n"
            "except KeyboardInterrupt:\n"
            "    print(time.monotonic() - start)\n")
        done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                              timeout=60)
        self.assertEqual(done.returncode, 0, done.stderr)
        # Interrupted at 0.3 s of a run of about 100 s.
        self.assertLess(float(done.stdout), 5.0)


class ControllerInOnesOwnLoop(unittest.TestCase):
    """aic.Controller driven from a Python loop with aic.Plant (the library's plant: RK4 at the
    time step, the torque held between samples) reproduces the sampled Test 1 at 1 kHz that
    aic.run gives, bit for bit (ideal sensors)."""

    def scenario(self, duration):
        d = yaml_dict(DIGITAL)
        d.pop("sensors", None)
        d["simulation"]["duration"] = duration
        return aic.load(d)

    def test_with_the_library_plant_reproduces_the_sampled_test1(self):
        scenario = self.scenario(0.5)
        traces = aic.run(scenario).traces
        controller, plant = aic.Controller(scenario), aic.Plant(scenario)
        per_sample = round(controller.period / plant.time_step)
        self.assertEqual(per_sample, 10)
        row, torque = 0, None
        for k in range(round(0.5 / plant.time_step)):
            self.assertEqual(plant.steps, k)
            if k % per_sample == 0:
                for name, value in (("/joint/position", plant.q), ("/joint/velocity", plant.qd),
                                    ("/estimate/kinematic", controller.kinematic_estimate),
                                    ("/estimate/dynamic", controller.dynamic_estimate),
                                    ("/task/impedance_offset", controller.impedance_offset)):
                    self.assertEqual(value.tobytes(), traces[name][row].tobytes(),
                                     f"{name} at t = {plant.time}")
                command = controller.update(plant.time, plant.q, plant.qd, plant.contact_force)
                torque = plant.saturate(command)
                self.assertEqual(command.tobytes(), traces["/control/torque_command"][row].tobytes())
                self.assertEqual(torque.tobytes(), traces["/control/torque"][row].tobytes())
                self.assertEqual(controller.impedance_error.tobytes(),
                                 traces["/error/impedance"][row].tobytes())
                row += 1
            plant.step(torque)
        self.assertEqual(row, len(traces["/time"]) - 1)
        self.assertEqual(plant.q.tobytes(), traces["/joint/position"][-1].tobytes())
        self.assertEqual(controller.samples, 500)
        controller.reset()
        self.assertEqual(controller.samples, 0)
        self.assertEqual(controller.kinematic_estimate.tobytes(),
                         traces["/estimate/kinematic"][0].tobytes())

    def test_bad_input_is_an_exception_naming_the_field(self):
        scenario = self.scenario(0.01)
        controller, plant = aic.Controller(scenario), aic.Plant(scenario)
        with self.assertRaises(RuntimeError):
            controller.impedance_error  # no sample yet
        q, qd, f = plant.q, plant.qd, plant.contact_force
        for args, fragment in (((0.0, [1.0], qd, f), "q: expected 2 numbers"),
                               ((0.0, q, [[1.0, 2.0]], f), "qd: expected 2 numbers"),
                               ((0.0, q, qd, "ab"), "contact_force: expected 2 numbers"),
                               ((0.0, [0.1, float("nan")], qd, f), "q[1]: must be finite"),
                               ((float("inf"), q, qd, f), "time: must be finite")):
            with self.assertRaises(ValueError) as caught:
                controller.update(*args)
            self.assertIn(fragment, str(caught.exception))
        self.assertEqual(controller.samples, 0)
        self.assertEqual(len(controller.update(0.0, q, qd, f)), 2)  # numpy and lists alike
        self.assertEqual(len(controller.update(0.001, list(q), tuple(qd), [0, 0])), 2)
        with self.assertRaises(ValueError):
            plant.step([1.0, 2.0, 3.0])
        with self.assertRaises(ValueError):
            plant.saturate([float("nan"), 0.0])
        # A continuous scenario has no sampled controller.
        with self.assertRaises(aic.ConfigError) as caught:
            aic.Controller(aic.load(TEST1))
        self.assertEqual(caught.exception.key, "controller.sample_period")


if __name__ == "__main__":
    unittest.main()


def task_count():
    """The threads of this process, native ones too."""
    return len(os.listdir("/proc/self/task"))


class RunBatch(unittest.TestCase):
    """aic.run_batch: the points on the batch engine's threads, one table of their summaries;
    a refused point is a row, not an exception; tqdm when installed; Ctrl-C stops it."""

    GAINS = (5000.0, 15000.0, 30000.0)

    def points(self, duration=0.2):
        return [(TEST1, {"controller.proportional_gain": [k, k], "simulation.duration": duration})
                for k in self.GAINS]

    def test_each_row_is_the_summary_of_aic_run_of_its_point(self):
        table = aic.run_batch(self.points(), jobs=2, progress=False)
        self.assertEqual(list(table["point"]), [0, 1, 2])
        self.assertEqual([v[0] for v in table["controller.proportional_gain"]], list(self.GAINS))
        for i, (source, overrides) in enumerate(self.points()):
            alone = aic.run(aic.load(source, overrides))
            row = table.loc[i]
            self.assertEqual(row["status"], "completed")
            # The scenario's verdict, as the trace's root attribute says it.
            self.assertEqual(row["verdict"], alone.attributes["verdict"])
            self.assertIn(row["verdict"], ("pass", "fail"))
            self.assertEqual(list(table.columns).index("verdict"),
                             list(table.columns).index("status") + 1)
            self.assertEqual(row["steps"], alone.steps)
            self.assertEqual(row["final_time"], alone.final_time)
            for name, value in alone.summary.items():
                if name in CLOCK:
                    continue
                if numpy.ndim(value) == 0:
                    self.assertTrue(same(row[name], value) or (numpy.isnan(row[name]) and
                                                                numpy.isnan(value)), name)
                else:
                    for j, v in enumerate(value):
                        self.assertTrue(same(row[f"{name}[{j}]"], v), f"{name}[{j}]")
        # Different gains, different errors: the rows are not one run repeated.
        self.assertEqual(len(set(table["rms_impedance_error"])), len(self.GAINS))

    def test_a_refused_point_is_a_config_error_row_and_the_others_run(self):
        points = self.points()
        for value in (0.0, -1e-300):
            points[1] = (TEST1, {"controller.impedance.inertia": [value, 1.0],
                                 "simulation.duration": 0.2})
            table = aic.run_batch(points, jobs=2, progress=False)
            self.assertEqual(list(table["status"]),
                             ["completed", "config_error", "completed"])
            self.assertIn("controller.impedance.inertia[0]: must be > 0", table.loc[1, "message"])
        points[1] = (TEST1, {"controller.impedance.inertia": [1e-300, 1.0],
                             "simulation.duration": 0.2})
        # Just above 0 it passes every check and runs (to whatever end).
        table = aic.run_batch(points, jobs=2, progress=False)
        self.assertNotEqual(table.loc[1, "status"], "config_error")

    def test_loaded_scenarios_and_no_points(self):
        scenario = aic.load(TEST1, {"simulation.duration": 0.1})
        table = aic.run_batch([scenario, scenario], jobs=1, progress=False)
        self.assertEqual(list(table["status"]), ["completed", "completed"])
        self.assertEqual(len(aic.run_batch([], progress=False)), 0)
        with self.assertRaises(TypeError):
            aic.run_batch([(scenario, {"simulation.duration": 0.2})], progress=False)

    def test_jobs_below_one_or_not_an_integer_is_refused(self):
        for jobs in (0, -1, 1.5, True):
            with self.assertRaises(ValueError) as caught:
                aic.run_batch(self.points(), jobs=jobs, progress=False)
            self.assertIn("jobs", str(caught.exception))

    def run_code(self, code, timeout=60):
        done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                              timeout=timeout)
        self.assertEqual(done.returncode, 0, done.stderr)
        return done

    def test_a_tqdm_bar_when_installed_and_none_without_it(self):
        points = repr(self.points(0.05))
        done = self.run_code(f"import aic\nt = aic.run_batch({points}, jobs=2)\n"
                             "print(list(t['status']))")
        self.assertIn("aic.run_batch", done.stderr)
        self.assertIn("3/3", done.stderr)
        self.assertEqual(done.stdout.strip(), "['completed', 'completed', 'completed']")
        # Without tqdm (an import that fails): no bar, no error, the same table.
        done = self.run_code("import sys\nsys.modules['tqdm'] = None\nimport aic\n"
                             f"t = aic.run_batch({points}, jobs=2)\nprint(list(t['status']))")
        self.assertEqual(done.stderr, "")
        self.assertEqual(done.stdout.strip(), "['completed', 'completed', 'completed']")

    def test_python_threads_run_while_the_batch_runs(self):
        points = self.points(1.0)
        results = []
        worker = threading.Thread(
            target=lambda: results.append(aic.run_batch(points, jobs=2, progress=False)))
        count = 0
        worker.start()
        while worker.is_alive():
            count += 1
        worker.join()
        self.assertEqual(list(results[0]["status"]), ["completed"] * 3)
        self.assertGreater(count, 10000)

    def test_ctrl_c_stops_every_run_and_raises_keyboard_interrupt(self):
        # The engine's threads are the ones named aic-batch (the host's libraries may start
        # threads of their own, which this test does not count).
        code = (
            "import aic, os, signal, threading, time\n"
            "def engine():\n"
            "    names = []\n"
            "    for t in os.listdir('/proc/self/task'):\n"
            "        try:\n"
            "            names.append(open(f'/proc/self/task/{t}/comm').read().strip())\n"
            "        except OSError:\n"
            "            pass\n"
            "    return names.count('aic-batch')\n"
            f"points = [({TEST1!r}, {{'simulation.duration': 1000.0}})] * 6\n"
            "before = engine()\n"
            "during = []\n"
            "def interrupt():\n"
            # Once the engine runs (loading the points comes first): at most 5 s.
            "    for _ in range(500):\n"
            "        if engine() == 2:\n"
            "            break\n"
            "        time.sleep(0.01)\n"
            "    during.append(engine())\n"
            "    os.kill(os.getpid(), signal.SIGINT)\n"
            "timer = threading.Timer(0.2, interrupt)\n"
            "timer.start()\n"
            "start = time.monotonic()\n"
            "try:\n"
            "    aic.run_batch(points, jobs=2, progress=False)\n"
            "except KeyboardInterrupt:\n"
            "    took = time.monotonic() - start\n"
            "    timer.join()\n"
            "    print(took, before, during[0], engine())\n")
        done = self.run_code(code)
        took, before, during, after = done.stdout.split()
        # Interrupted within a second of runs of about 100 s each; every thread of the engine
        # ended.
        self.assertLess(float(took), 8.0)
        self.assertEqual(int(before), 0)
        self.assertEqual(int(during), 2)  # jobs=2: the module's engine thread and one of the pool
        self.assertEqual(int(after), 0)
