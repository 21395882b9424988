#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>

#include "aic/io/text.hpp"
#include "aic/io/trace.hpp"
#include "aic/runner/runner.hpp"
#include "aic/simulation/lockstep.hpp"
#include "aic/simulation/trace.hpp"
#include "lockstep_kernels.hpp"

namespace aic::runner {
namespace {

// The instruction set of the lanes (lockstep_kernels.hpp): the widest the processor has, or the
// one AIC_LOCKSTEP_ISA names (sse2, avx2, avx512), to compare them.
enum class LaneIsa { kSse2, kAvx2, kAvx512 };
LaneIsa lane_isa() {
  static const LaneIsa isa = [] {
    __builtin_cpu_init();
    const bool avx2 = __builtin_cpu_supports("avx2");
    const bool avx512 = __builtin_cpu_supports("avx512f");
    const char* forced = std::getenv("AIC_LOCKSTEP_ISA");
    if (forced != nullptr && *forced != '\0') {
      const std::string name(forced);
      if (name == "sse2") return LaneIsa::kSse2;
      if (name == "avx2" && avx2) return LaneIsa::kAvx2;
      if (name == "avx512" && avx512) return LaneIsa::kAvx512;
      throw std::runtime_error("AIC_LOCKSTEP_ISA=" + name + ": " +
                               (name == "avx2" || name == "avx512"
                                    ? "this processor has no " + name
                                    : std::string("not one of sse2, avx2, avx512")));
    }
#ifdef AIC_LANES_BASELINE_ONLY
    (void)avx512, (void)avx2;
    return LaneIsa::kSse2;  // lockstep_kernels.hpp
#else
    return avx512 ? LaneIsa::kAvx512 : (avx2 ? LaneIsa::kAvx2 : LaneIsa::kSse2);
#endif
  }();
  return isa;
}

template <class Arm>
void run_lanes(detail::LockstepLoops<Arm> loops, detail::LockstepStates<Arm> initial,
               const simulation::LockstepPlan& plan, simulation::LockstepHost<Arm>& host) {
  switch (lane_isa()) {
    case LaneIsa::kAvx512:
      return detail::lockstep_avx512(loops, initial, plan, host);
    case LaneIsa::kAvx2:
      return detail::lockstep_avx2(loops, initial, plan, host);
    case LaneIsa::kSse2:
      break;
  }
  detail::lockstep_sse2(loops, initial, plan, host);
}

// Where the logged samples go: a row of the trace file (when one is written), then each
// channel's array in memory (when the traces are kept). Allocates nothing per sample: the arrays
// hold the most rows the run can log from the start.
class TraceSink {
 public:
  TraceSink(io::TraceWriter* writer, TraceArrays* arrays, std::size_t row_size,
            std::size_t capacity)
      : writer_(writer), arrays_(arrays), scratch_(writer ? 0 : row_size), capacity_(capacity) {
    if (arrays_ == nullptr) return;
    arrays_->values.resize(arrays_->channels.size());
    for (std::size_t c = 0; c < arrays_->channels.size(); ++c)
      arrays_->values[c].resize(capacity_ * arrays_->channels[c].columns);
  }
  std::span<double> row() { return writer_ ? writer_->next_row() : std::span<double>(scratch_); }
  void keep(std::span<const double> row) {
    if (arrays_ == nullptr) return;
    if (arrays_->rows == capacity_) throw std::logic_error("run logged more rows than it can");
    std::size_t i = 0;
    for (std::size_t c = 0; c < arrays_->channels.size(); ++c) {
      const std::size_t columns = arrays_->channels[c].columns;
      std::copy_n(
          row.begin() + static_cast<std::ptrdiff_t>(i), columns,
          arrays_->values[c].begin() + static_cast<std::ptrdiff_t>(arrays_->rows * columns));
      i += columns;
    }
    ++arrays_->rows;
  }
  // The arrays cut to the rows logged (no reallocation).
  void finish() {
    if (arrays_ == nullptr) return;
    for (std::size_t c = 0; c < arrays_->channels.size(); ++c)
      arrays_->values[c].resize(arrays_->rows * arrays_->channels[c].columns);
  }

 private:
  io::TraceWriter* writer_;
  TraceArrays* arrays_;
  std::vector<double> scratch_;
  std::size_t capacity_;
};

// Sends every logged sample to the sink. `loop`: the closed loop whose signals fill a row (for a
// sampled run, the continuous parts it samples); any loop type whose states and signals
// simulation::fill_trace_row takes can be observed.
template <model::ArmModel Arm, class Physics>
class TraceObserver {
  using Loop = simulation::ClosedLoop<Arm, Physics>;

 public:
  TraceObserver(const Loop& loop, TraceSink& sink, const ProgressCallback& progress,
                double duration, bool time_series, bool sampled)
      : loop_(loop),
        sink_(sink),
        progress_(progress),
        duration_(duration),
        time_series_(time_series),
        sampled_(sampled) {}
  template <class State, class Signals>
  void sample(const State& s, const Signals& sig) {
    if (!time_series_) return;
    const std::span<double> row = sink_.row();
    simulation::fill_trace_row(loop_, s, sig, row, sampled_);
    sink_.keep(row);
  }
  void progress(double t) {
    if (progress_) progress_(t, duration_);
  }

 private:
  const Loop& loop_;
  TraceSink& sink_;
  const ProgressCallback& progress_;
  double duration_;
  bool time_series_;
  bool sampled_;
};

// Every decimation-th step and the last state.
std::size_t expected_rows(const io::Scenario& scenario) {
  return static_cast<std::size_t>(
      simulation::step_count(scenario.simulation.duration, scenario.simulation.time_step) /
          scenario.output.decimation +
      2);
}

io::WriterOptions writer_options(const io::Scenario& scenario, bool background) {
  io::WriterOptions options;
  options.compression_level = scenario.output.compression;
  options.background = background;
  options.expected_rows = expected_rows(scenario);
  return options;
}

// The root attributes and column axes of a trace file, before its first row.
void start_trace(io::TraceWriter& writer, const TraceArrays& traces, const io::Scenario& scenario,
                 const std::string& created_utc) {
  if (!traces.channels.empty()) writer.add_dimension_scales("/time", traces.axes);
  writer.set_attribute("format", std::string("aic-trace"));
  writer.set_attribute("format_version", simulation::kTraceFormatVersion);
  writer.set_attribute("software_version", software_version());
  writer.set_attribute("source_revision", source_revision());
  writer.set_attribute("scenario", io::to_yaml(scenario));
  writer.set_attribute("created_utc", created_utc);
}

// /summary with its labelled axes, the verdict as the root attribute `verdict`, the status.
void finish_trace(io::TraceWriter& writer, const RunOutput& run) {
  writer.write_summary(run.result.summary, run.summary_axes);
  writer.set_attribute("verdict", to_string(run.verdict));
  writer.close(simulation::to_string(run.result.status), run.result.message);
}

// The labelled axes of /summary's vector metrics, the labels those of the trace's groups
// (simulation::trace_column_axes): θ̂k's entries per kinematic parameter, θ̂d's per dynamic
// parameter, the torques' per joint. A metric absent, or of another length, gets none.
template <model::ArmModel Arm>
std::vector<io::ColumnAxis> summary_axes(const Arm& arm,
                                         const std::vector<simulation::Metric>& summary) {
  std::map<std::string, std::vector<std::string>> labels;  // dimension -> labels
  for (const auto& axis : simulation::trace_column_axes(arm)) labels[axis.dimension] = axis.labels;
  const std::pair<const char*, const char*> metrics[] = {
      {"final_kinematic_estimate", "kinematic_parameter"},
      {"kinematic_estimate_error", "kinematic_parameter"},
      {"final_dynamic_estimate", "dynamic_parameter"},
      {"max_abs_dynamic_estimate", "dynamic_parameter"},
      {"max_abs_dynamic_estimate_time", "dynamic_parameter"},
      {"max_torque_command", "joint"},
      {"max_torque", "joint"}};
  std::vector<io::ColumnAxis> axes;
  for (const auto& [name, dimension] : metrics) {
    for (const simulation::Metric& m : summary) {
      if (m.name == name && !m.scalar && m.values.size() == labels[dimension].size()) {
        axes.push_back({std::string("/summary/") + name, dimension, labels[dimension]});
      }
    }
  }
  return axes;
}

// Runs `loop` from (q0, q̇0): the one place a loop type meets the run loop; a loop type of its
// own (another plant) is run by a call of this.
template <class Loop, class JointVector, class Observer>
simulation::RunResult run_loop(Loop& loop, const JointVector& q0, const JointVector& qd0,
                               const simulation::RunOptions& run, Observer& observer,
                               const std::atomic<bool>* stop) {
  return simulation::simulate(loop, loop.initial_state(q0, qd0), run, observer, stop);
}

template <model::ArmModel Arm>
simulation::SensorParameters<Arm> sensor_parameters(const io::Sensors& s) {
  simulation::SensorParameters<Arm> p;
  p.encoder_counts = s.encoder_counts.value_or(0);
  p.velocity_by_difference = s.joint_velocity == io::VelocitySensor::difference;
  p.velocity_noise = s.velocity_noise.value_or(0.0);
  if (s.force_noise)
    p.force_noise = fixed_vector<Arm::kTask>(*s.force_noise, "sensors.force_noise");
  if (s.force_bias) p.force_bias = fixed_vector<Arm::kTask>(*s.force_bias, "sensors.force_bias");
  p.force_resolution = s.force_resolution.value_or(0.0);
  p.seed = static_cast<std::uint64_t>(s.seed.value_or(1));
  return p;
}

// The loop of the scenario's plant: the closed form's, or MuJoCo's.
template <bool kMujoco, model::ArmModel Arm>
auto build_loop(const Arm& arm, const io::Scenario& scenario) {
  if constexpr (kMujoco) {
    return build_mujoco_loop(arm, scenario);
  } else {
    return build_closed_loop(arm, scenario);
  }
}

// Everything of one run but its integration: its output (scenario, created_utc, channels), its
// trace file and in-memory arrays when asked, and the observer that fills them. Not movable: the
// sink and the observer point into it.
template <model::ArmModel Arm, class Physics>
class PointRun {
 public:
  using Loop = simulation::ClosedLoop<Arm, Physics>;
  PointRun(const Arm& arm, const Loop& loop, const io::Scenario& scenario,
           const RunRequest& request)
      : arm_(arm),
        out_(start_output(arm, scenario)),
        writer_(open_writer(out_, scenario, request)),
        sink_(writer_.get(), request.keep_traces ? &out_.traces : nullptr, row_size(out_.traces),
              expected_rows(scenario)),
        observer_(loop, sink_, request.progress, scenario.simulation.duration,
                  scenario.output.content == io::OutputContent::traces,
                  scenario.controller.sample_period.has_value()),
        keep_traces_(request.keep_traces) {}
  PointRun(const PointRun&) = delete;
  PointRun& operator=(const PointRun&) = delete;

  TraceObserver<Arm, Physics>& observer() { return observer_; }
  // Whether the observer has anything to do: samples for traces, or progress to report.
  bool observed(const RunRequest& request) const {
    return !out_.traces.channels.empty() || static_cast<bool>(request.progress);
  }
  simulation::RunOptions options() const {
    simulation::RunOptions run;
    run.duration = out_.scenario.simulation.duration;
    run.time_step = out_.scenario.simulation.time_step;
    run.decimation = out_.scenario.output.decimation;
    return run;
  }

  // The run's output, its trace file closed with the summary and the verdict.
  RunOutput finish(simulation::RunResult result) {
    out_.result = std::move(result);
    sink_.finish();
    if (!keep_traces_) {
      out_.traces.channels.clear();
      out_.traces.axes.clear();
    }
    // The verdict of the scenario's criteria, its metrics in the summary.
    out_.verdict = judge(out_.scenario.verdict, out_.result);
    for (auto& m : verdict_metrics(out_.verdict)) out_.result.summary.push_back(std::move(m));
    out_.summary_axes = summary_axes(arm_, out_.result.summary);
    if (writer_) {
      finish_trace(*writer_, out_);
      out_.output = writer_->final_path();
    }
    return std::move(out_);
  }

 private:
  static RunOutput start_output(const Arm& arm, const io::Scenario& scenario) {
    RunOutput out;
    out.scenario = scenario;
    out.created_utc = io::utc_now();
    // Summary only: a file without channels, holding the root attributes and /summary.
    if (scenario.output.content == io::OutputContent::traces) {
      const bool sampled = scenario.controller.sample_period.has_value();
      out.traces.channels = simulation::trace_channels(arm, sampled, !Physics::kClosedForm);
      out.traces.axes = simulation::trace_column_axes(arm, sampled);
    }
    return out;
  }
  static std::unique_ptr<io::TraceWriter> open_writer(const RunOutput& out,
                                                      const io::Scenario& scenario,
                                                      const RunRequest& request) {
    if (!request.output) return nullptr;
    auto writer =
        std::make_unique<io::TraceWriter>(*request.output, out.traces.channels,
                                          writer_options(scenario, request.write_in_background));
    start_trace(*writer, out.traces, scenario, out.created_utc);
    return writer;
  }
  static std::size_t row_size(const TraceArrays& traces) {
    std::size_t size = 0;
    for (const auto& c : traces.channels) size += c.columns;
    return size;
  }

  const Arm& arm_;
  RunOutput out_;
  std::unique_ptr<io::TraceWriter> writer_;
  TraceSink sink_;
  TraceObserver<Arm, Physics> observer_;
  bool keep_traces_;
};

template <bool kMujoco, model::ArmModel Arm>
RunOutput run_model(const Arm& arm, const io::Scenario& scenario, const RunRequest& request) {
  // Everything that can reject the scenario happens before the output file exists.
  const auto loop = build_loop<kMujoco>(arm, scenario);
  using Physics = typename std::remove_cvref_t<decltype(loop)>::PlantPart;
  const typename Arm::JointVector q0 = initial_joint_position(arm, scenario);
  const typename Arm::JointVector qd0 =
      fixed_vector<Arm::kJoints>(scenario.arm.initial.joint_velocity, "arm.initial.joint_velocity");

  PointRun<Arm, Physics> point(arm, loop, scenario, request);
  const simulation::RunOptions run = point.options();
  if (const auto& period = scenario.controller.sample_period) {
    simulation::SampledLoop<Arm, Physics> digital(
        loop, run.time_step, std::llround(*period / run.time_step),
        scenario.controller.sample_delay.value_or(0), sensor_parameters<Arm>(scenario.sensors),
        kinematic_discretization(scenario));
    return point.finish(run_loop(digital, q0, qd0, run, point.observer(), request.stop));
  }
  return point.finish(run_loop(loop, q0, qd0, run, point.observer(), request.stop));
}

// The scenarios of one lockstep family on the closed form of `arm`, lockstep_lanes() at a time.
template <simulation::LockstepArm Arm>
std::vector<RunOutput> run_lockstep_model(const Arm& arm, std::span<const io::Scenario> scenarios,
                                          std::span<const RunRequest> requests) {
  using Loop = simulation::ClosedLoop<Arm>;
  using Observer = TraceObserver<Arm, simulation::PhysicalPlant<Arm>>;
  using Run = PointRun<Arm, simulation::PhysicalPlant<Arm>>;
  using Point = simulation::LockstepPoint<Arm, Observer>;
  // Every scenario built (and so checked) before any file exists; the loops do not move.
  std::vector<Loop> loops;
  loops.reserve(scenarios.size());
  std::vector<typename Loop::State> initial;
  for (const io::Scenario& scenario : scenarios) {
    validate_scenario(scenario);
    loops.push_back(build_closed_loop(arm, scenario));
    initial.push_back(
        loops.back().initial_state(initial_joint_position(arm, scenario),
                                   fixed_vector<Arm::kJoints>(scenario.arm.initial.joint_velocity,
                                                              "arm.initial.joint_velocity")));
  }
  const auto lanes = static_cast<std::size_t>(lockstep_lanes());
  std::vector<RunOutput> outputs;
  for (std::size_t first = 0; first < loops.size(); first += lanes) {
    const std::size_t last = std::min(loops.size(), first + lanes);
    std::vector<const Loop*> group;
    for (std::size_t i = first; i < last; ++i) group.push_back(&loops[i]);
    simulation::check_family<Arm>(group, static_cast<int>(lanes));
    const auto wall_start = std::chrono::steady_clock::now();
    std::vector<std::unique_ptr<Run>> runs;
    std::vector<Point> points;
    for (std::size_t i = first; i < last; ++i) {
      runs.push_back(std::make_unique<Run>(arm, loops[i], scenarios[i], requests[i]));
      Run& run = *runs.back();
      points.push_back(
          {&loops[i], initial[i], run.observed(requests[i]) ? &run.observer() : nullptr});
    }
    const auto plan = simulation::LockstepPlan::of(runs.front()->options(), requests[first].stop);
    simulation::PointsHost<Arm, Observer> host(points, plan);
    run_lanes<Arm>(group, std::span(initial).subspan(first, last - first), plan, host);
    auto results = host.results(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
    for (std::size_t i = first; i < last; ++i) {
      outputs.push_back(runs[i - first]->finish(std::move(results[i - first])));
    }
  }
  return outputs;
}

}  // namespace

std::size_t TraceArrays::index(std::string_view path) const {
  for (std::size_t c = 0; c < channels.size(); ++c)
    if (channels[c].path == path) return c;
  throw std::out_of_range("no trace channel " + std::string(path));
}

int lockstep_lanes() {
  switch (lane_isa()) {
    case LaneIsa::kAvx512:
      return 8;
    case LaneIsa::kAvx2:
      return 4;
    case LaneIsa::kSse2:
      break;
  }
  return 2;
}

std::string lockstep_instruction_set() {
  switch (lane_isa()) {
    case LaneIsa::kAvx512:
      return "avx512";
    case LaneIsa::kAvx2:
      return "avx2";
    case LaneIsa::kSse2:
      break;
  }
  return "sse2";
}

bool lockstep_capable(const io::Scenario& s) {
  return s.arm.model != io::ArmModel::serial && s.plant.type == io::PlantType::closed_form &&
         !s.controller.sample_period.has_value();
}

namespace {

// The scenario with every number a lane holds (simulation/lockstep.hpp) set to one value, so
// that two scenarios of one family compare equal: the arm's parameters, friction values, torque
// limits and initial state; a surface's numbers; the controller's gains, impedance, adaptation,
// filters, estimates and robust values (the bounds' presence stays: it switches the projection
// on); what only a sampled controller reads (sensors); the output's compression and the verdict,
// which are each point's own.
io::Scenario family_of(io::Scenario s) {
  s.arm.kinematic_parameters.clear();
  s.arm.dynamic_parameters.clear();
  s.arm.physical.reset();
  s.arm.friction.viscous.clear();
  s.arm.friction.coulomb_positive.clear();
  s.arm.friction.coulomb_negative.clear();
  s.arm.torque_limits.clear();
  s.arm.initial = {};
  std::visit(
      [](auto& e) {
        if constexpr (requires { e.stiffness; }) {
          using E = std::decay_t<decltype(e)>;
          E blank{};
          blank.law = e.law;
          if constexpr (requires { e.free_side; }) blank.free_side = e.free_side;
          e = blank;
        }
      },
      s.environment);
  auto& c = s.controller;
  c.proportional_gain.clear();
  c.derivative_gain.clear();
  c.impedance = {};
  c.adaptation = {};
  c.kinematic_filter_cutoff = 0.0;
  c.acceleration_filter_time_constant.reset();
  c.initial_estimates = {};
  c.tanh_scale.reset();
  auto& r = c.robust_adaptation;
  for (auto* bound : {&r.dynamic_lower_bound, &r.dynamic_upper_bound, &r.kinematic_lower_bound,
                      &r.kinematic_upper_bound}) {
    if (*bound) (*bound)->clear();
  }
  r.dynamic_leakage.reset();
  r.kinematic_leakage.reset();
  r.dead_zone.reset();
  s.sensors = {};
  s.output.compression = 0;
  s.verdict = {};
  return s;
}

}  // namespace

bool same_lockstep_family(const io::Scenario& a, const io::Scenario& b) {
  return lockstep_capable(a) && lockstep_capable(b) && family_of(a) == family_of(b);
}

std::vector<RunOutput> run_lockstep(std::span<const io::Scenario> scenarios,
                                    std::span<const RunRequest> requests) {
  if (scenarios.size() != requests.size())
    throw std::invalid_argument("run_lockstep: one request per scenario");
  if (scenarios.empty()) return {};
  for (const io::Scenario& s : scenarios) {
    if (!same_lockstep_family(scenarios.front(), s))
      throw std::invalid_argument("run_lockstep: the scenarios are not of one lockstep family");
  }
  return with_arm_model(scenarios.front(), [&](const auto& arm) -> std::vector<RunOutput> {
    using Arm = std::decay_t<decltype(arm)>;
    if constexpr (simulation::LockstepArm<Arm>) {
      return run_lockstep_model(arm, scenarios, requests);
    } else {
      throw std::invalid_argument("run_lockstep: the arm model has no lockstep form");
    }
  });
}

RunOutput run(const io::Scenario& scenario, const RunRequest& request) {
  validate_scenario(scenario);
  return with_arm_model(scenario, [&](const auto& arm) {
    if (scenario.plant.type == io::PlantType::mujoco)
      return run_model<true>(arm, scenario, request);
    return run_model<false>(arm, scenario, request);
  });
}

std::filesystem::path write_trace(const RunOutput& run, const std::filesystem::path& output) {
  const TraceArrays& traces = run.traces;
  if (run.scenario.output.content == io::OutputContent::traces && traces.channels.empty())
    throw io::IoError(output.string() + ": the run kept no traces to write");
  io::TraceWriter writer(output, traces.channels, writer_options(run.scenario, false));
  start_trace(writer, traces, run.scenario, run.created_utc);
  for (std::size_t i = 0; i < traces.rows; ++i) {
    const std::span<double> row = writer.next_row();
    std::size_t k = 0;
    for (std::size_t c = 0; c < traces.channels.size(); ++c) {
      const std::size_t columns = traces.channels[c].columns;
      std::copy_n(traces.values[c].begin() + static_cast<std::ptrdiff_t>(i * columns), columns,
                  row.begin() + static_cast<std::ptrdiff_t>(k));
      k += columns;
    }
  }
  finish_trace(writer, run);
  return writer.final_path();
}

RunReport run_scenario(const io::Scenario& scenario, const std::filesystem::path& output,
                       const std::atomic<bool>* stop, const ProgressCallback& progress,
                       bool write_in_background) {
  RunRequest request;
  request.output = output;
  request.keep_traces = false;
  request.stop = stop;
  request.progress = progress;
  request.write_in_background = write_in_background;
  RunOutput out = run(scenario, request);
  return {std::move(out.result), std::move(out.output), std::move(out.verdict)};
}

}  // namespace aic::runner

namespace aic::runner {

std::string format_summary(const RunReport& report) {
  const auto& r = report.result;
  auto find = [&r](const std::string& name) -> const std::vector<double>* {
    for (const auto& m : r.summary)
      if (m.name == name) return &m.values;
    return nullptr;
  };
  auto vec = [&](const std::string& name) {
    std::string out = "[";
    if (const auto* v = find(name)) {
      for (std::size_t i = 0; i < v->size(); ++i) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%s%.6g", i ? ", " : "", (*v)[i]);
        out += buf;
      }
    }
    return out + "]";
  };
  auto num = [&](const std::string& name) {
    const auto* v = find(name);
    return v && !v->empty() ? (*v)[0] : std::nan("");
  };
  char buf[1024];
  std::string s;
  std::snprintf(buf, sizeof buf, "status: %s%s%s\n", simulation::to_string(r.status),
                r.message.empty() ? "" : ": ", r.message.c_str());
  s += buf;
  s += format_verdict(report.verdict);
  std::snprintf(buf, sizeof buf, "output: %s\n", report.output.string().c_str());
  s += buf;
  std::snprintf(
      buf, sizeof buf, "simulated: %.6g s in %lld RK4 steps; wall time %.3f s (%.3g steps/s)\n",
      r.final_time, static_cast<long long>(r.steps), r.wall_time, num("steps_per_second"));
  s += buf;
  std::snprintf(buf, sizeof buf,
                "RMS impedance error: %.4g m (last quarter %.4g m); RMS tracking error: %.4g m "
                "(last quarter %.4g m)\n",
                num("rms_impedance_error"), num("rms_impedance_error_last_quarter"),
                num("rms_tracking_error"), num("rms_tracking_error_last_quarter"));
  s += buf;
  s += "final kinematic estimate: " + vec("final_kinematic_estimate") + " m; |error| " +
       vec("kinematic_estimate_error") + " m\n";
  s += "final dynamic estimate: " + vec("final_dynamic_estimate") + "\n";
  // The force range is NaN when the end effector never touched anything.
  if (std::isnan(num("min_contact_force")) || std::isnan(num("max_contact_force"))) {
    s += "no contact; ";
  } else {
    std::snprintf(buf, sizeof buf,
                  "contact force after first contact: %.4g to %.4g N; in contact %.1f%% of the "
                  "time; ",
                  num("min_contact_force"), num("max_contact_force"),
                  100.0 * num("contact_fraction"));
    s += buf;
  }
  std::snprintf(buf, sizeof buf, "torque saturated %.1f%% of the time\n",
                100.0 * num("saturation_fraction"));
  s += buf;
  return s;
}

}  // namespace aic::runner
