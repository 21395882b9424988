"""Traces open in xarray (Debian's python3-xarray and python3-h5netcdf): every group of a trace
is a Dataset indexed by time, with named columns, holding the same numbers as h5py reads."""

import os
import unittest

import common

# group -> {variable: column dimension or None for a 1-D series}
GROUPS = {
    "joint": {"position": "joint", "velocity": "joint", "acceleration_estimate": "joint"},
    "task": {"position": "task_axis", "desired": "task_axis", "impedance_offset": "task_axis"},
    "error": {"impedance": "task_axis", "tracking": "task_axis"},
    "estimate": {"kinematic": "kinematic_parameter", "dynamic": "dynamic_parameter"},
    "contact": {"force": "task_axis", "inside": None},
    "control": {"torque_command": "joint", "torque": "joint"},
    "lyapunov": {"V": None},
    "arm": {"joint_origins": "joint_origin_axis"},
}
LABELS = {
    "joint": ["q1", "q2"],
    "task_axis": ["x1", "x2"],
    "kinematic_parameter": ["theta_k1", "theta_k2"],
    "dynamic_parameter": ["theta_d1", "theta_d2", "theta_d3", "theta_d4", "theta_d5"],
    "joint_origin_axis": ["joint1.x1", "joint1.x2", "joint2.x1", "joint2.x2"],
}


class XarrayOpensTraces(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.folder = common.scratch("xarray")
        cls.trace = os.path.join(cls.folder, "test2.h5")
        done = common.run([common.aic_sim(), common.TEST2, "-o", cls.trace, "--quiet",
                           "--set", "simulation.duration=0.3"])
        if done.returncode != 0:
            raise RuntimeError(f"aic-sim failed: {done.stderr}")

    def test_every_group_is_a_dataset_indexed_by_time_with_named_columns(self):
        import h5py
        import numpy
        import xarray
        with h5py.File(self.trace, "r") as f:
            time = f["/time"][()]
            stored = {f"{g}/{v}": f[f"/{g}/{v}"][()] for g, vs in GROUPS.items() for v in vs}
        self.assertEqual(time.shape, (301,))
        for group, variables in GROUPS.items():
            with xarray.open_dataset(self.trace, engine="h5netcdf", group=group) as ds:
                self.assertEqual(sorted(ds.data_vars), sorted(variables), group)
                self.assertIn("time", ds.indexes, group)
                numpy.testing.assert_array_equal(ds["time"].values, time)
                for name, column in variables.items():
                    variable = ds[name]
                    expected_dims = ("time",) if column is None else ("time", column)
                    self.assertEqual(variable.dims, expected_dims, f"{group}/{name}")
                    if column is not None:
                        self.assertEqual(list(ds[column].values), LABELS[column], column)
                    numpy.testing.assert_array_equal(variable.values, stored[f"{group}/{name}"])
        # The named columns select like pandas: x̃1 at t = 0.2 s.
        with xarray.open_dataset(self.trace, engine="h5netcdf", group="error") as ds:
            value = float(ds["tracking"].sel(task_axis="x1").sel(time=0.2, method="nearest"))
        index = int(numpy.argmin(abs(time - 0.2)))
        self.assertEqual(value, stored["error/tracking"][index, 0])
        # The root group holds the time coordinate itself.
        with xarray.open_dataset(self.trace, engine="h5netcdf") as root:
            numpy.testing.assert_array_equal(root["time"].values, time)

    def test_h5py_still_reads_the_documented_layout(self):
        import h5py
        with h5py.File(self.trace, "r") as f:
            self.assertEqual(f["/error/impedance"].shape, (301, 2))
            self.assertEqual(f["/error/impedance"].attrs["units"], "m")
            # Axis 0 carries the time scale (HDF5 names it by any of its links, /time or
            # /GROUP/time: they are one dataset).
            scale = f["/error/impedance"].dims[0][0]
            self.assertEqual(scale.attrs["NAME"], b"time")
            self.assertEqual(h5py.h5o.get_info(scale.id).addr,
                             h5py.h5o.get_info(f["/time"].id).addr)
            self.assertEqual([s.decode() if isinstance(s, bytes) else s
                              for s in f["/estimate/kinematic_parameter"][()]],
                             LABELS["kinematic_parameter"])


# /summary's vector metrics and the dimension of each; every other metric is a scalar.
SUMMARY_VECTORS = {
    "final_kinematic_estimate": "kinematic_parameter",
    "kinematic_estimate_error": "kinematic_parameter",
    "final_dynamic_estimate": "dynamic_parameter",
    "max_abs_dynamic_estimate": "dynamic_parameter",
    "max_abs_dynamic_estimate_time": "dynamic_parameter",
    "max_torque_command": "joint",
    "max_torque": "joint",
}


class XarrayOpensTheSummary(unittest.TestCase):
    """The summary group opens in xarray as it is (no phony_dims): its vector metrics are indexed
    by the trace's labels, for a full trace, a summary-only one and a sampled run's."""

    def check(self, trace, labels):
        import h5py
        import numpy
        import xarray
        with h5py.File(trace, "r") as f:
            stored = {name: f["/summary"][name][()] for name in f["/summary"]
                      if f["/summary"][name].attrs.get("CLASS") != b"DIMENSION_SCALE"}
        with xarray.open_dataset(trace, engine="h5netcdf", group="summary") as ds:
            self.assertEqual(sorted(ds.data_vars), sorted(stored))
            for name, values in stored.items():
                variable = ds[name]
                if name in SUMMARY_VECTORS:
                    dimension = SUMMARY_VECTORS[name]
                    self.assertEqual(variable.dims, (dimension,), name)
                    self.assertEqual(list(ds[dimension].values), labels[dimension], name)
                else:
                    self.assertEqual(variable.dims, (), name)
                numpy.testing.assert_array_equal(variable.values, values)
            self.assertEqual(sorted(ds.coords), sorted(set(SUMMARY_VECTORS.values())))
            # Selected by label, like the groups' columns.
            theta = float(ds["final_dynamic_estimate"].sel(dynamic_parameter="theta_d2"))
            self.assertEqual(theta, stored["final_dynamic_estimate"][1])

    def test_full_summary_only_and_sampled_traces(self):
        folder = common.scratch("xarray-summary")
        cases = [("full.h5", common.TEST2, []),
                 ("summary_only.h5", common.TEST1, ["output.content=summary"]),
                 ("sampled.h5", os.path.join(common.SOURCE_DIR, "configs", "digital",
                                             "test1_1khz.yaml"), [])]
        for name, scenario, settings in cases:
            trace = os.path.join(folder, name)
            command = [common.aic_sim(), scenario, "-o", trace, "--quiet", "--set",
                       "simulation.duration=0.2"]
            for setting in settings:
                command += ["--set", setting]
            done = common.run(command)
            self.assertEqual(done.returncode, 0, done.stderr)
            self.check(trace, LABELS)
        # A spatial arm: its own numbers of joints and parameters.
        puma = os.path.join(folder, "puma.h5")
        done = common.run([common.aic_sim(), os.path.join(common.SOURCE_DIR, "configs", "puma",
                                                          "test1_free_space.yaml"), "-o", puma,
                           "--quiet", "--set", "simulation.duration=0.05"])
        self.assertEqual(done.returncode, 0, done.stderr)
        import h5py
        with h5py.File(puma, "r") as f:
            r = f["/summary/final_dynamic_estimate"].shape[0]
            p = f["/summary/final_kinematic_estimate"].shape[0]
        self.check(puma, {"joint": ["q1", "q2", "q3"],
                          "kinematic_parameter": [f"theta_k{i}" for i in range(1, p + 1)],
                          "dynamic_parameter": [f"theta_d{i}" for i in range(1, r + 1)]})


if __name__ == "__main__":
    unittest.main()
