// The extension module aic._aic: loading a scenario, running it in this process and the run's
// result with its traces as numpy arrays over the run's own buffers. The package aic
// (aic/__init__.py) is the public face: ConfigError with the keys, dicts as scenarios, xarray.
#include <pthread.h>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "aic/control/stepped_controller.hpp"
#include "aic/io/scenario.hpp"
#include "aic/io/trace.hpp"
#include "aic/runner/batch.hpp"
#include "aic/runner/runner.hpp"
#include "aic/simulation/rk4.hpp"
#include "aic/simulation/sensors.hpp"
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
  a["verdict"] = aic::runner::to_string(out.verdict);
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

py::dict metrics_dict(const std::vector<aic::simulation::Metric>& metrics) {
  py::dict summary;
  for (const auto& metric : metrics) {
    if (metric.scalar)
      summary[py::str(metric.name)] = metric.values.empty() ? 0.0 : metric.values.front();
    else
      summary[py::str(metric.name)] = py::cast(metric.values);
  }
  return summary;
}

// The scenarios on `jobs` threads of the batch engine (runner::run_scenarios), run by a thread of
// its own while this one, the interpreter's, waits without the GIL: every 0.1 s, or when a run
// ends, it takes the GIL to look at Python's signals and to call progress(number of runs that
// ended since the last call). Ctrl-C (or an exception from progress) sets the engine's stop flag:
// no run starts, the running ones end as interrupted, the engine's threads are joined, and then
// the exception (KeyboardInterrupt) is raised. Returns one dict per scenario, in their order.
py::list run_batch(const std::vector<aic::io::Scenario>& scenarios, unsigned jobs,
                   const py::object& progress) {
  if (jobs < 1) throw py::value_error("jobs: must be an integer ≥ 1, got 0");
  std::atomic<bool> stop{false};
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<std::optional<aic::runner::ScenarioOutcome>> outcomes(scenarios.size());
  std::size_t finished = 0;
  bool ended = false;
  std::exception_ptr failure;
  std::thread engine;
  {
    const py::gil_scoped_release released;
    engine = std::thread([&] {
      // The engine's threads are named so (lib/runner/src/batch.cpp): the host can tell them.
      ::pthread_setname_np(::pthread_self(), "aic-batch");
      try {
        aic::runner::run_scenarios(scenarios, jobs, &stop,
                                   [&](std::size_t i, aic::runner::ScenarioOutcome&& o) {
                                     const std::lock_guard<std::mutex> lock(mutex);
                                     outcomes[i] = std::move(o);
                                     ++finished;
                                     changed.notify_all();
                                   });
      } catch (...) {
        failure = std::current_exception();
      }
      const std::lock_guard<std::mutex> lock(mutex);
      ended = true;
      changed.notify_all();
    });
  }
  // Whatever ends this function, the engine's threads have ended before it returns or throws.
  struct Join {
    std::atomic<bool>& stop;
    std::thread& engine;
    ~Join() {
      stop.store(true);
      const py::gil_scoped_release released;
      engine.join();
    }
  } join{stop, engine};
  std::size_t reported = 0;
  for (;;) {
    std::size_t now = 0;
    bool over = false;
    {
      const py::gil_scoped_release released;
      std::unique_lock<std::mutex> lock(mutex);
      changed.wait_for(lock, std::chrono::milliseconds(100),
                       [&] { return ended || finished != reported; });
      now = finished;
      over = ended;
    }
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (now != reported && !progress.is_none()) progress(now - reported);
    reported = now;
    if (over) break;
  }
  if (failure) std::rethrow_exception(failure);
  py::list rows;
  for (auto& o : outcomes) {
    // The engine ended without an exception or a stop: every scenario has its outcome.
    if (!o) throw std::logic_error("run_batch: a scenario ended without an outcome");
    py::dict row;
    row["status"] = o->status;
    row["message"] = o->message;
    if (o->started) {
      row["steps"] = o->result.steps;
      row["final_time"] = o->result.final_time;
      row["verdict"] = aic::runner::to_string(o->verdict);
    }
    row["summary"] = metrics_dict(o->result.summary);
    rows.append(row);
  }
  return rows;
}

// A vector of `size` float64 from Python (a sequence or a 1-D array); throws ValueError naming
// `what` for another length, a value that is not a number, or one that is not finite.
std::vector<double> vector_of(const py::handle& value, std::size_t size, const char* what) {
  py::array_t<double, py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::forcecast>::ensure(value);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != size)
    throw py::value_error(std::string(what) + ": expected " + std::to_string(size) +
                          " numbers, got " + py::str(py::repr(value)).cast<std::string>());
  std::vector<double> out(size);
  for (std::size_t i = 0; i < size; ++i) {
    out[i] = a.at(static_cast<py::ssize_t>(i));
    if (!std::isfinite(out[i]))
      throw py::value_error(std::string(what) + "[" + std::to_string(i) +
                            "]: must be finite, got " + std::to_string(out[i]));
  }
  return out;
}

template <class V>
V fixed(const py::handle& value, const char* what) {
  const std::vector<double> v =
      vector_of(value, static_cast<std::size_t>(V::RowsAtCompileTime), what);
  return Eigen::Map<const V>(v.data());
}

template <class V>
py::array_t<double> numpy_of(const V& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) a.mutable_at(i) = v[i];
  return a;
}

// The stepped controller and the plant of a sampled scenario, for a loop written in Python: the
// controller reads what the scenario's sensors would (ideal: the plant's q, q̇, f_e; x = K(q; θk)),
// the plant integrates (q, q̇) with RK4 at the scenario's time step under a held torque. One
// implementation per arm model, behind these interfaces.
class ControllerBase {
 public:
  virtual ~ControllerBase() = default;
  virtual py::array_t<double> update(double time, const py::handle& q, const py::handle& qd,
                                     const py::handle& contact_force) = 0;
  virtual void reset() = 0;
  virtual py::array_t<double> kinematic_estimate() const = 0;
  virtual py::array_t<double> dynamic_estimate() const = 0;
  virtual py::array_t<double> impedance_offset() const = 0;
  virtual py::array_t<double> impedance_error() const = 0;
  virtual long long samples() const = 0;
  virtual double period() const = 0;
};

class PlantBase {
 public:
  virtual ~PlantBase() = default;
  virtual void step(const py::handle& torque) = 0;
  virtual py::array_t<double> saturate(const py::handle& command) const = 0;
  virtual py::array_t<double> q() const = 0;
  virtual py::array_t<double> qd() const = 0;
  virtual py::array_t<double> contact_force() const = 0;
  virtual double time() const = 0;
  virtual long long steps() const = 0;
  virtual double time_step() const = 0;
};

template <aic::model::ArmModel Arm>
class ArmController : public ControllerBase {
  using Loop = aic::simulation::ClosedLoop<Arm>;
  using Stepped = aic::control::SteppedController<Arm>;

 public:
  ArmController(const Arm& arm, const aic::io::Scenario& scenario)
      : loop_(aic::runner::build_closed_loop(arm, scenario)),
        q0_(aic::runner::initial_joint_position(arm, scenario)),
        qd0_(aic::runner::fixed_vector<Arm::kJoints>(scenario.arm.initial.joint_velocity,
                                                     "arm.initial.joint_velocity")),
        controller_(loop_.controller(), *scenario.controller.sample_period, x(q0_), q0_, qd0_,
                    aic::runner::kinematic_discretization(scenario)) {}

  py::array_t<double> update(double time, const py::handle& q, const py::handle& qd,
                             const py::handle& contact_force) override {
    if (!std::isfinite(time))
      throw py::value_error("time: must be finite, got " + std::to_string(time));
    typename Stepped::Measurement y;
    y.q = fixed<typename Arm::JointVector>(q, "q");
    y.qd = fixed<typename Arm::JointVector>(qd, "qd");
    y.contact_force = fixed<typename Arm::TaskVector>(contact_force, "contact_force");
    y.x = x(y.q);
    const auto desired = aic::path::sample(loop_.desired_path(), time);
    return numpy_of(controller_.update(y, Loop::reference(desired)));
  }
  void reset() override { controller_.reset(x(q0_), q0_, qd0_); }
  py::array_t<double> kinematic_estimate() const override {
    return numpy_of(typename Arm::KinematicParameters(controller_.kinematic_estimate()));
  }
  py::array_t<double> dynamic_estimate() const override {
    return numpy_of(typename Arm::DynamicParameters(controller_.dynamic_estimate()));
  }
  py::array_t<double> impedance_offset() const override {
    return numpy_of(controller_.impedance_offset());
  }
  py::array_t<double> impedance_error() const override {
    return numpy_of(controller_.law().impedance_error);
  }
  long long samples() const override { return controller_.samples(); }
  double period() const override { return controller_.period(); }

 private:
  typename Arm::TaskVector x(const typename Arm::JointVector& q) const {
    const Arm& arm = loop_.physical_plant().arm();
    return arm.forward_kinematics(arm.configure(q), loop_.plant().kinematic_parameters);
  }
  Loop loop_;
  typename Arm::JointVector q0_, qd0_;
  Stepped controller_;
};

template <aic::model::ArmModel Arm>
class ArmPlant : public PlantBase {
  using Loop = aic::simulation::ClosedLoop<Arm>;
  static constexpr int n = Arm::kJoints;
  using State = Eigen::Matrix<double, 2 * n, 1>;

 public:
  ArmPlant(const Arm& arm, const aic::io::Scenario& scenario)
      : loop_(aic::runner::build_closed_loop(arm, scenario)), h_(scenario.simulation.time_step) {
    state_ << aic::runner::initial_joint_position(arm, scenario),
        aic::runner::fixed_vector<n>(scenario.arm.initial.joint_velocity,
                                     "arm.initial.joint_velocity");
  }
  void step(const py::handle& torque) override {
    torque_ = fixed<typename Arm::JointVector>(torque, "torque");
    const double t = static_cast<double>(steps_) * h_;
    rk4_.step([this](double, const State& s, State& ds) { derivative(s, ds); }, t, state_, h_);
    ++steps_;
    if (!state_.allFinite())
      throw std::runtime_error(
          "the plant's state became non-finite at t = " + std::to_string(time()) + " s");
  }
  py::array_t<double> saturate(const py::handle& command) const override {
    typename Arm::JointVector torque;
    loop_.physical_plant().saturate(fixed<typename Arm::JointVector>(command, "command"), torque);
    return numpy_of(torque);
  }
  py::array_t<double> q() const override {
    return numpy_of(typename Arm::JointVector(state_.template head<n>()));
  }
  py::array_t<double> qd() const override {
    return numpy_of(typename Arm::JointVector(state_.template tail<n>()));
  }
  py::array_t<double> contact_force() const override { return numpy_of(observe(state_).force); }
  double time() const override { return static_cast<double>(steps_) * h_; }
  long long steps() const override { return steps_; }
  double time_step() const override { return h_; }

 private:
  struct Observed {
    typename Arm::Configuration k;
    typename Arm::Jacobian jac;
    typename Arm::TaskVector x, xd, force;
    aic::environment::BasicContactForce<Arm::kTask> contact;
  };
  Observed observe(const State& s) const {
    Observed o;
    const typename Arm::JointVector q = s.template head<n>(), qd = s.template tail<n>();
    loop_.physical_plant().observe(q, qd, o.k, o.jac, o.x, o.xd, o.contact);
    o.force = o.contact.force;
    return o;
  }
  // q̇ and q̈ of the plant under the held torque, as simulation::SampledLoop integrates it.
  void derivative(const State& s, State& ds) const {
    const auto& plant = loop_.physical_plant();
    const Observed o = observe(s);
    const typename Arm::JointVector qd = s.template tail<n>();
    ds.template head<n>() = qd;
    ds.template tail<n>() = plant.acceleration(plant.inertia(o.k), torque_,
                                               plant.passive_torque(o.k, qd, o.jac, o.contact));
  }
  Loop loop_;
  double h_;
  State state_;
  typename Arm::JointVector torque_ = Arm::JointVector::Zero();
  aic::simulation::Rk4<State> rk4_;
  long long steps_ = 0;
};

void require_sampled(const aic::io::Scenario& scenario, const char* what) {
  aic::runner::check_scenario(scenario);
  if (!scenario.controller.sample_period)
    throw aic::io::ConfigError({std::string("controller.sample_period: ") + what +
                                " needs a sampled controller (set controller.sample_period)"});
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

  py::class_<ControllerBase, std::unique_ptr<ControllerBase>>(
      m, "Controller",
      "The scenario's sampled controller holding its state, for a loop of one's own.")
      .def(py::init([](const aic::io::Scenario& scenario) {
             require_sampled(scenario, "aic.Controller");
             return aic::runner::with_arm_model(scenario, [&](const auto& arm) {
               using A = std::decay_t<decltype(arm)>;
               return std::unique_ptr<ControllerBase>(new ArmController<A>(arm, scenario));
             });
           }),
           py::arg("scenario"))
      .def("update", &ControllerBase::update, py::arg("time"), py::arg("q"), py::arg("qd"),
           py::arg("contact_force"),
           "One sample at `time` (s): the measured q, q̇ and f_e; returns the torque command.")
      .def("reset", &ControllerBase::reset, "The state at the scenario's start again.")
      .def_property_readonly("kinematic_estimate", &ControllerBase::kinematic_estimate)
      .def_property_readonly("dynamic_estimate", &ControllerBase::dynamic_estimate)
      .def_property_readonly("impedance_offset", &ControllerBase::impedance_offset)
      .def_property_readonly("impedance_error", &ControllerBase::impedance_error)
      .def_property_readonly("samples", &ControllerBase::samples)
      .def_property_readonly("period", &ControllerBase::period);

  py::class_<PlantBase, std::unique_ptr<PlantBase>>(
      m, "Plant", "The scenario's arm, friction and environment, stepped with a held torque.")
      .def(py::init([](const aic::io::Scenario& scenario) {
             aic::runner::check_scenario(scenario);
             return aic::runner::with_arm_model(scenario, [&](const auto& arm) {
               using A = std::decay_t<decltype(arm)>;
               return std::unique_ptr<PlantBase>(new ArmPlant<A>(arm, scenario));
             });
           }),
           py::arg("scenario"))
      .def("step", &PlantBase::step, py::arg("torque"),
           "One RK4 step of simulation.time_step with the torque held.")
      .def("saturate", &PlantBase::saturate, py::arg("command"),
           "The torque the plant applies for a command (its limits, when saturate_torque).")
      .def_property_readonly("q", &PlantBase::q)
      .def_property_readonly("qd", &PlantBase::qd)
      .def_property_readonly("contact_force", &PlantBase::contact_force)
      .def_property_readonly("time", &PlantBase::time)
      .def_property_readonly("steps", &PlantBase::steps)
      .def_property_readonly("time_step", &PlantBase::time_step);

  m.def("run", &run, py::arg("scenario"),
        "Runs the scenario in this process (without the GIL) and returns its Result.");
  m.def("run_batch", &run_batch, py::arg("scenarios"), py::arg("jobs"), py::arg("progress"),
        "Runs the scenarios on `jobs` threads without the GIL; a dict per scenario.");
  m.def("available_cores", &aic::runner::available_cores);
  m.attr("trace_format_version") = aic::simulation::kTraceFormatVersion;
  m.attr("version") = aic::runner::software_version();
}
