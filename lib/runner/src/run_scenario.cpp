#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "aic/io/text.hpp"
#include "aic/io/trace.hpp"
#include "aic/runner/runner.hpp"
#include "aic/simulation/trace.hpp"

namespace aic::runner {
namespace {

// Streams every logged sample into the trace file.
template <model::ArmModel Arm>
class TraceObserver {
  using Loop = simulation::ClosedLoop<Arm>;

 public:
  TraceObserver(const Loop& loop, io::TraceWriter& writer, const ProgressCallback& progress,
                double duration, bool time_series, bool sampled)
      : loop_(loop),
        writer_(writer),
        progress_(progress),
        duration_(duration),
        time_series_(time_series),
        sampled_(sampled) {}
  void sample(const typename Loop::State& s, const typename Loop::Signals& sig) {
    if (time_series_) simulation::fill_trace_row(loop_, s, sig, writer_.next_row(), sampled_);
  }
  void progress(double t) {
    if (progress_) progress_(t, duration_);
  }

 private:
  const Loop& loop_;
  io::TraceWriter& writer_;
  const ProgressCallback& progress_;
  double duration_;
  bool time_series_;
  bool sampled_;
};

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

template <model::ArmModel Arm>
RunReport run_model(const Arm& arm, const io::Scenario& scenario,
                    const std::filesystem::path& output, const std::atomic<bool>* stop,
                    const ProgressCallback& progress, bool write_in_background) {
  // Everything that can reject the scenario happens before the output file exists.
  const simulation::ClosedLoop<Arm> loop = build_closed_loop(arm, scenario);
  const typename Arm::JointVector q0 = initial_joint_position(arm, scenario);
  const typename Arm::JointVector qd0 =
      fixed_vector<Arm::kJoints>(scenario.arm.initial.joint_velocity, "arm.initial.joint_velocity");

  io::WriterOptions options;
  options.compression_level = scenario.output.compression;
  options.background = write_in_background;
  // Every decimation-th step and the last state.
  options.expected_rows = static_cast<std::size_t>(
      simulation::step_count(scenario.simulation.duration, scenario.simulation.time_step) /
          scenario.output.decimation +
      2);
  // Summary only: a file without channels, holding the root attributes and /summary.
  const bool time_series = scenario.output.content == io::OutputContent::traces;
  const bool sampled = scenario.controller.sample_period.has_value();
  io::TraceWriter writer(
      output,
      time_series ? simulation::trace_channels(arm, sampled) : std::vector<simulation::Channel>{},
      options);
  if (time_series)
    writer.add_dimension_scales("/time", simulation::trace_column_axes(arm, sampled));
  writer.set_attribute("format", std::string("aic-trace"));
  writer.set_attribute("format_version", simulation::kTraceFormatVersion);
  writer.set_attribute("software_version", software_version());
  writer.set_attribute("source_revision", source_revision());
  writer.set_attribute("scenario", io::to_yaml(scenario));
  writer.set_attribute("created_utc", io::utc_now());

  simulation::RunOptions run;
  run.duration = scenario.simulation.duration;
  run.time_step = scenario.simulation.time_step;
  run.decimation = scenario.output.decimation;
  TraceObserver<Arm> observer(loop, writer, progress, run.duration, time_series, sampled);
  RunReport report;
  if (const auto& period = scenario.controller.sample_period) {
    simulation::SampledLoop<Arm> digital(loop, run.time_step, std::llround(*period / run.time_step),
                                         scenario.controller.sample_delay.value_or(0),
                                         sensor_parameters<Arm>(scenario.sensors),
                                         kinematic_discretization(scenario));
    report.result =
        simulation::simulate(digital, digital.initial_state(q0, qd0), run, observer, stop);
  } else {
    report.result = simulation::simulate(loop, loop.initial_state(q0, qd0), run, observer, stop);
  }

  report.verdict = judge(scenario.verdict, report.result);
  for (auto& m : verdict_metrics(report.verdict)) report.result.summary.push_back(std::move(m));
  writer.write_summary(report.result.summary, summary_axes(arm, report.result.summary));
  writer.set_attribute("verdict", to_string(report.verdict));
  writer.close(simulation::to_string(report.result.status), report.result.message);
  report.output = writer.final_path();
  return report;
}

}  // namespace

RunReport run_scenario(const io::Scenario& scenario, const std::filesystem::path& output,
                       const std::atomic<bool>* stop, const ProgressCallback& progress,
                       bool write_in_background) {
  validate_scenario(scenario);
  return with_arm_model(scenario, [&](const auto& arm) {
    return run_model(arm, scenario, output, stop, progress, write_in_background);
  });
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
