// The extension module aic._aic: loading a scenario, running it in this process and the run's
// result with its traces as numpy arrays over the run's own buffers. The package aic
// (aic/__init__.py) is the public face: ConfigError with the keys, dicts as scenarios, xarray.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "aic/io/scenario.hpp"
#include "aic/io/trace.hpp"
#include "aic/runner/runner.hpp"
#include "aic/simulation/trace_format.hpp"

namespace py = pybind11;

namespace {

using aic::runner::RunOutput;

// A read-only numpy array over `values` (rows × columns, row-major; 1-D when not
// vector_valued), whose base is `owner`: the array keeps the result that holds the buffer alive.
py::array view(const std::vector<double>& values, std::size_t rows, std::size_t columns,
               bool vector_valued, const py::object& owner) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(rows)};
  std::vector<py::ssize_t> strides{static_cast<py::ssize_t>(columns * sizeof(double))};
  if (vector_valued) {
    shape.push_back(static_cast<py::ssize_t>(columns));
    strides.push_back(static_cast<py::ssize_t>(sizeof(double)));
  }
  py::array array(py::dtype::of<double>(), shape, strides, values.data(), owner);
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}

py::dict summary_of(const RunOutput& out) {
  py::dict summary;
  for (const auto& metric : out.result.summary) {
    if (metric.scalar)
      summary[py::str(metric.name)] = metric.values.empty() ? 0.0 : metric.values.front();
    else
      summary[py::str(metric.name)] =
          py::array_t<double>(static_cast<py::ssize_t>(metric.values.size()), metric.values.data());
  }
  return summary;
}

// What each channel and metric is: the dataset attributes and column axes of the trace file.
py::list channels_of(const RunOutput& out) {
  py::list list;
  for (const auto& c : out.traces.channels) {
    py::dict d;
    d["path"] = c.path;
    d["columns"] = c.columns;
    d["vector_valued"] = c.vector_valued;
    d["units"] = c.units;
    d["description"] = c.description;
    d["dimension"] = py::none();
    d["labels"] = py::none();
    for (const auto& axis : out.traces.axes) {
      if (axis.channel != c.path) continue;
      d["dimension"] = axis.dimension;
      d["labels"] = axis.labels;
    }
    list.append(d);
  }
  return list;
}

py::list metrics_of(const RunOutput& out) {
  py::list list;
  for (const auto& m : out.result.summary) {
    py::dict d;
    d["name"] = m.name;
    d["scalar"] = m.scalar;
    d["units"] = m.units;
    d["description"] = m.description;
    list.append(d);
  }
  return list;
}

// The root attributes of the trace file the run writes.
py::dict attributes_of(const RunOutput& out) {
  py::dict a;
  a["format"] = "aic-trace";
  a["format_version"] = aic::simulation::kTraceFormatVersion;
  a["software_version"] = aic::runner::software_version();
  a["source_revision"] = aic::runner::source_revision();
  a["scenario"] = aic::io::to_yaml(out.scenario);
  a["created_utc"] = out.created_utc;
  a["status"] = aic::simulation::to_string(out.result.status);
  a["status_message"] = out.result.message;
  return a;
}

std::shared_ptr<RunOutput> run(const aic::io::Scenario& scenario) {
  aic::runner::RunRequest request;
  std::atomic<bool> stop{false};
  bool interrupted = false;
  request.stop = &stop;
  // Ctrl-C: Python's handler only flags the signal while the run holds no GIL; look at the flag
  // every 1024 steps and end the run, then raise KeyboardInterrupt (or what the handler raised).
  request.progress = [&](double, double) {
    const py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) {
      interrupted = true;
      stop.store(true);
    }
  };
  std::shared_ptr<RunOutput> out;
  {
    const py::gil_scoped_release released;
    out = std::make_shared<RunOutput>(aic::runner::run(scenario, request));
  }
  if (interrupted) throw py::error_already_set();
  return out;
}

}  // namespace

PYBIND11_MODULE(_aic, m) {
  m.doc() = "aic's C++ core: scenarios, in-process runs and their traces";

  // io::ConfigError becomes aic.ConfigError(problems) (aic/__init__.py names the keys);
  // io::IoError an OSError with the one-line reason.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const aic::io::ConfigError& e) {
      const py::object type = py::module_::import("aic").attr("ConfigError");
      const py::object error = type(e.problems());
      PyErr_SetObject(type.ptr(), error.ptr());
    } catch (const aic::io::IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });

  py::class_<aic::io::Scenario>(m, "Scenario",
                                "A loaded, validated scenario (aic.load); immutable.")
      .def("to_yaml", &aic::io::to_yaml,
           "The fully resolved scenario as YAML, every key explicit (aic-sim --print-config).")
      .def_property_readonly("duration",
                             [](const aic::io::Scenario& s) { return s.simulation.duration; })
      .def_property_readonly("time_step",
                             [](const aic::io::Scenario& s) { return s.simulation.time_step; })
      .def_property_readonly("sampled", [](const aic::io::Scenario& s) {
        return s.controller.sample_period.has_value();
      });

  m.def(
      "load_file",
      [](const std::filesystem::path& file, const std::vector<std::string>& overrides) {
        return aic::io::load_scenario(file, overrides);
      },
      py::arg("file"), py::arg("overrides"));
  m.def(
      "parse",
      [](const std::string& text, const std::string& source,
         const std::vector<std::string>& overrides) {
        return aic::io::parse_scenario(text, source, overrides);
      },
      py::arg("text"), py::arg("source"), py::arg("overrides"));

  py::class_<RunOutput, std::shared_ptr<RunOutput>>(m, "Result",
                                                    "A finished run (aic.run), held in memory.")
      .def_property_readonly("status",
                             [](const RunOutput& o) {
                               return std::string(aic::simulation::to_string(o.result.status));
                             })
      .def_property_readonly("message", [](const RunOutput& o) { return o.result.message; })
      .def_property_readonly("steps", [](const RunOutput& o) { return o.result.steps; })
      .def_property_readonly("final_time", [](const RunOutput& o) { return o.result.final_time; })
      .def_property_readonly("wall_time", [](const RunOutput& o) { return o.result.wall_time; })
      .def_property_readonly("rows", [](const RunOutput& o) { return o.traces.rows; })
      .def_property_readonly("scenario", [](const RunOutput& o) { return o.scenario; })
      .def_property_readonly("summary", &summary_of)
      .def_property_readonly("metrics", &metrics_of)
      .def_property_readonly("channels", &channels_of)
      .def_property_readonly("attributes", &attributes_of)
      .def_property_readonly("traces",
                             [](const py::object& self) {
                               const auto& o = self.cast<const RunOutput&>();
                               py::dict traces;
                               for (std::size_t c = 0; c < o.traces.channels.size(); ++c) {
                                 const auto& ch = o.traces.channels[c];
                                 traces[py::str(ch.path)] =
                                     view(o.traces.values[c], o.traces.rows, ch.columns,
                                          ch.vector_valued, self);
                               }
                               return traces;
                             })
      .def(
          "write",
          [](const RunOutput& o, const std::filesystem::path& path) {
            const py::gil_scoped_release released;
            return aic::runner::write_trace(o, path);
          },
          py::arg("path"),
          "Writes the run's HDF5 trace to `path`: the file aic-sim writes of the scenario.");

  m.def("run", &run, py::arg("scenario"),
        "Runs the scenario in this process (without the GIL) and returns its Result.");
  m.attr("trace_format_version") = aic::simulation::kTraceFormatVersion;
  m.attr("version") = aic::runner::software_version();
}
