#pragma once
// From a validated scenario to a finished trace file.

#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "aic/chain/serial_arm.hpp"
#include "aic/control/sampled_controller.hpp"
#include "aic/io/scenario.hpp"
#include "aic/model/planar2r.hpp"
#include "aic/model/planar2r_horizontal.hpp"
#include "aic/mujoco/plant.hpp"
#include "aic/runner/verdict.hpp"
#include "aic/simulation/closed_loop.hpp"
#include "aic/simulation/run.hpp"

namespace aic::runner {

std::string software_version();
std::string source_revision();

// The `count` values of a scenario's list `key` as a vector of type V: a fixed-size vector (count
// its size) or one of a run-time count with a compile-time maximum (an arm's parameter vectors,
// count the arm's r or p). The loader checks every length against the arm's dimensions; a
// Scenario built in code may not have been through it: then this throws io::ConfigError naming
// the key, the length expected and the one found.
template <class V>
V sized_vector(const std::vector<double>& values, int count, const std::string& key) {
  if (values.size() != static_cast<std::size_t>(count)) {
    throw io::ConfigError({key + ": expected a list of " + std::to_string(count) +
                           " numbers, got " + std::to_string(values.size()) + " values"});
  }
  V out(count);
  for (int i = 0; i < count; ++i) out[i] = values[static_cast<std::size_t>(i)];
  return out;
}

// The same for a list of a fixed length N.
template <int N>
Eigen::Matrix<double, N, 1> fixed_vector(const std::vector<double>& values,
                                         const std::string& key) {
  return sized_vector<Eigen::Matrix<double, N, 1>>(values, N, key);
}

// The closed loop a scenario describes, for the arm model that `scenario.arm.model` names
// (`arm`, from with_arm_model; instantiated for model::Planar2R, model::Planar2RHorizontal,
// chain::SerialArm<2> and chain::SerialArm<3>).
// The plant and the controller each hold a copy of `arm`.
template <model::ArmModel Arm>
simulation::ClosedLoop<Arm> build_closed_loop(const Arm& arm, const io::Scenario& scenario);

// The same with a MuJoCo plant (plant.type mujoco, docs/mujoco.md): the model file compiled with
// the environment's geometry. Throws io::ConfigError naming plant.model for a model MuJoCo
// refuses or that does not fit the arm.
template <model::ArmModel Arm>
simulation::ClosedLoop<Arm, mujoco::Plant<Arm>> build_mujoco_loop(const Arm& arm,
                                                                  const io::Scenario& scenario);

// How the scenario's sampled controller discretizes the filters of eq. (5)
// (controller.kinematic_discretization; absent: consistent).
control::KinematicDiscretization kinematic_discretization(const io::Scenario& scenario);

// q(0) of the scenario: its joint position, or the inverse kinematics of its task position with
// its elbow choice. Throws io::ConfigError when out of reach.
template <model::ArmModel Arm>
typename Arm::JointVector initial_joint_position(const Arm& arm, const io::Scenario& scenario);

// The generic model of a serial arm's description (arm.model serial) of N joints, derived from
// the chain the loader read. Throws io::ConfigError when the scenario holds no loaded
// description, or one of another number of joints.
template <int N>
chain::SerialArm<N> serial_arm(const io::Scenario& scenario);

// The number of joints of a serial arm's loaded description (0 when none is loaded).
std::size_t serial_joints(const io::Scenario& scenario);

// The scenario's environment and path as the closed loop of an m-dimensional task takes them.
// Throws io::ConfigError when they are written for another dimension (the loader refuses that).
template <int M>
environment::BasicEnvironment<M> task_environment(const io::Scenario& scenario);
template <int M>
path::BasicDesiredPath<M> task_path(const io::Scenario& scenario);

// Calls f(arm) with the arm model object the scenario names: the closed forms are empty structs,
// a serial arm's model (of 2 or 3 joints) is derived from its description here. This is the one
// place where the run-time choice of a model becomes a type: adding a model means a line here
// and one in io's list of models.
template <class F>
decltype(auto) with_arm_model(const io::Scenario& scenario, F&& f) {
  switch (scenario.arm.model) {
    case io::ArmModel::planar2r_horizontal:
      return f(model::Planar2RHorizontal{});
    case io::ArmModel::serial:
      if (serial_joints(scenario) == 3) return f(serial_arm<3>(scenario));
      return f(serial_arm<2>(scenario));
    case io::ArmModel::planar2r:
      break;
  }
  return f(model::Planar2R{});
}

// io::validate of the scenario: every value's check and every rule relating values, as the
// loader applies them to a file. Throws io::ConfigError listing the problems, "key: message".
void validate_scenario(const io::Scenario& scenario);

// validate_scenario, then everything that only the physics can reject (an initial task position
// out of reach), checked without running. Throws io::ConfigError.
void check_scenario(const io::Scenario& scenario);

struct RunReport {
  simulation::RunResult result;  // its summary holds the verdict's metrics (verdict_metrics)
  std::filesystem::path output;
  VerdictResult verdict;  // the scenario's verdict criteria judged on the run
};

// Called about every 1024 steps with the simulated time reached.
using ProgressCallback = std::function<void(double time, double duration)>;

// The traces of a run held in memory: the channels of its HDF5 trace (paths, column counts,
// units, descriptions: simulation/trace.hpp), their labelled column axes, and each channel's
// values, `rows` × columns in row-major order (a 1-D channel: `rows` values), as the trace's
// datasets hold them. Empty (no channels) for a run of output.content summary.
struct TraceArrays {
  std::vector<simulation::Channel> channels;
  std::vector<simulation::ColumnAxis> axes;
  std::vector<std::vector<double>> values;  // values[c] belongs to channels[c]
  std::size_t rows = 0;

  // The index of the channel of that path ("/error/impedance"); throws std::out_of_range.
  std::size_t index(std::string_view path) const;
  // That channel's values; throws std::out_of_range.
  const std::vector<double>& operator[](std::string_view path) const { return values[index(path)]; }
};

// What to do with a run's trace besides returning its summary.
struct RunRequest {
  // Write the HDF5 trace to this file as well (through a temporary file beside it).
  std::optional<std::filesystem::path> output;
  // Hold the traces in memory (RunOutput::traces), allocated before the first step from the
  // number of rows the run can log (every decimation-th step, and the last state).
  bool keep_traces = true;
  const std::atomic<bool>* stop = nullptr;  // set to end the run early (status interrupted)
  ProgressCallback progress;                // see ProgressCallback
  // The file's rows are written on a thread of their own (io::WriterOptions::background).
  bool write_in_background = false;
};

struct RunOutput {
  io::Scenario scenario;         // the scenario that ran
  simulation::RunResult result;  // status, message, summary metrics, steps, wall time
  TraceArrays traces;            // empty unless RunRequest::keep_traces
  std::string created_utc;       // when the run started: the trace file's created_utc
  std::filesystem::path output;  // the file written (RunRequest::output), else empty
  // The scenario's verdict criteria judged on the run (its metrics are in result.summary), and
  // the labelled axes of the summary's vector metrics (the trace's /summary dimension scales).
  VerdictResult verdict;
  std::vector<simulation::ColumnAxis> summary_axes;
};

// The one wiring of a scenario into a run, continuous or sampled with its sensors, that aic-sim,
// aic-batch and the Python module use: validate_scenario, build the loop, run it, and keep its
// traces in memory and/or write them to a file as `request` says. Throws io::ConfigError before
// running (and before creating any file) when the scenario fails validate_scenario or cannot be
// built, and io::IoError when the output cannot be written.
RunOutput run(const io::Scenario& scenario, const RunRequest& request);

// Points in lockstep (simulation/lockstep.hpp, docs/lockstep.md): scenarios of one family
// stepped together, each operation on lockstep_lanes() of them at once.
//
// The points a group holds on one core: 8 with AVX-512, 4 with AVX2, 2 otherwise (SSE2), the
// widest the processor has unless the environment variable AIC_LOCKSTEP_ISA names another
// (sse2, avx2, avx512; one the processor lacks, or another name, throws std::runtime_error).
int lockstep_lanes();
// That instruction set's name: "avx512", "avx2" or "sse2".
std::string lockstep_instruction_set();
// Whether a scenario can run in lockstep: the continuous controller on a closed-form arm
// (planar2r, planar2r_horizontal) and the closed-form plant. A sampled controller, a serial arm
// and a MuJoCo plant run alone.
bool lockstep_capable(const io::Scenario& scenario);
// Whether two scenarios can run in one group: both capable, and equal but for the numbers a lane
// holds (the arm's parameters, friction values, torque limits, initial state, a surface's
// numbers, the controller's gains and values; not the path, the time step, the duration, the
// output's content and decimation, or any choice of a model or a law).
bool same_lockstep_family(const io::Scenario& a, const io::Scenario& b);
// Runs scenarios of one family (same_lockstep_family), lockstep_lanes() at a time, each with its
// request: every output is what run(scenario, request) returns, bit for bit (traces, summary,
// status, message, verdict), but for the wall time, which is the group's. The group stops when
// the first request's `stop` is set. Throws io::ConfigError before running (and before creating
// any file) when a scenario fails validate_scenario or cannot be built, std::invalid_argument
// when the scenarios are not of one family, and io::IoError when an output cannot be written.
std::vector<RunOutput> run_lockstep(std::span<const io::Scenario> scenarios,
                                    std::span<const RunRequest> requests);

// Writes the HDF5 trace of an in-memory run (RunRequest::keep_traces, or a run of
// output.content summary) to `output`: the same file as the run would have written, the same
// attributes (created_utc the run's) and data. Throws io::IoError.
std::filesystem::path write_trace(const RunOutput& run, const std::filesystem::path& output);

// Runs the scenario and writes its trace to `output` (through a temporary file beside it), its
// verdict in /summary (verdict_metrics) and as the root attribute `verdict` ("pass", "fail" or
// "no criteria").
// Throws io::ConfigError before creating any file when the scenario fails validate_scenario or
// cannot be built, and
// io::IoError when the output cannot be written. `write_in_background`: the trace's rows are
// written on a thread of their own (io::WriterOptions::background), for a program that runs one
// scenario and may use a second core; the file is the same.
RunReport run_scenario(const io::Scenario& scenario, const std::filesystem::path& output,
                       const std::atomic<bool>* stop, const ProgressCallback& progress,
                       bool write_in_background = false);

}  // namespace aic::runner

namespace aic::runner {

// A few lines for the terminal: status, verdict, final estimates, RMS errors, force range, wall
// time and steps per second.
std::string format_summary(const RunReport& report);

}  // namespace aic::runner
