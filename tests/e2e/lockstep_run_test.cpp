// runner::run_lockstep against runner::run: every shipped continuous scenario, made a family of
// points by varying its numbers, gives in a lockstep group the traces, summary, status, message
// and verdict it gives alone, bit for bit. ctest runs these tests once per instruction set of
// the lanes (AIC_LOCKSTEP_ISA=sse2, avx2, avx512; skipped where the processor lacks one).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "aic/io/scenario.hpp"
#include "aic/io/trace.hpp"
#include "aic/runner/runner.hpp"

namespace {

namespace fs = std::filesystem;
using aic::runner::RunOutput;
using aic::runner::RunRequest;

fs::path scratch(const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / ("aic_lockstep_" + std::to_string(getpid()));
  fs::create_directories(folder);
  return folder / name;
}

// The lanes of this process, or a skip when AIC_LOCKSTEP_ISA names a set the processor lacks.
#define LANES_OR_SKIP(lanes)               \
  int lanes = 0;                           \
  try {                                    \
    lanes = aic::runner::lockstep_lanes(); \
  } catch (const std::runtime_error& e) {  \
    GTEST_SKIP() << e.what();              \
  }

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void expect_same(const RunOutput& alone, const RunOutput& lane, const std::string& what) {
  EXPECT_EQ(aic::simulation::to_string(alone.result.status),
            aic::simulation::to_string(lane.result.status))
      << what;
  EXPECT_EQ(alone.result.message, lane.result.message) << what;
  EXPECT_EQ(alone.result.steps, lane.result.steps) << what;
  EXPECT_EQ(aic::runner::to_string(alone.verdict), aic::runner::to_string(lane.verdict)) << what;
  ASSERT_EQ(alone.result.summary.size(), lane.result.summary.size()) << what;
  for (std::size_t i = 0; i < alone.result.summary.size(); ++i) {
    const auto& a = alone.result.summary[i];
    const auto& b = lane.result.summary[i];
    EXPECT_EQ(a.name, b.name) << what;
    if (a.name == "wall_time" || a.name == "steps_per_second") continue;  // the group's
    ASSERT_EQ(a.values.size(), b.values.size()) << what << " " << a.name;
    for (std::size_t c = 0; c < a.values.size(); ++c) {
      EXPECT_TRUE(std::bit_cast<std::uint64_t>(a.values[c]) ==
                      std::bit_cast<std::uint64_t>(b.values[c]) ||
                  (std::isnan(a.values[c]) && std::isnan(b.values[c])))
          << what << " " << a.name << "[" << c << "]: " << a.values[c] << " alone, " << b.values[c]
          << " in a lane";
    }
  }
  ASSERT_EQ(alone.traces.channels.size(), lane.traces.channels.size()) << what;
  EXPECT_EQ(alone.traces.rows, lane.traces.rows) << what;
  for (std::size_t c = 0; c < alone.traces.channels.size(); ++c) {
    EXPECT_TRUE(same_bits(alone.traces.values[c], lane.traces.values[c]))
        << what << " " << alone.traces.channels[c].path;
  }
}

// The scenario's family: `count` points with the gains, the arm's inertia, the initial position
// and (on a surface) the surface's stiffness varied.
std::vector<aic::io::Scenario> family(const fs::path& file, int count, double duration) {
  std::vector<aic::io::Scenario> out;
  const auto base =
      aic::io::load_scenario(file, {"simulation.duration=" + std::to_string(duration)});
  for (int i = 0; i < count; ++i) {
    aic::io::Scenario s = base;
    for (double& k : s.controller.proportional_gain) k *= 1.0 + 0.04 * i;
    for (double& k : s.controller.derivative_gain) k += 50.0 * i;
    if (!s.arm.dynamic_parameters.empty()) s.arm.dynamic_parameters[0] *= 1.0 + 0.02 * i;
    if (s.arm.initial.task_position) (*s.arm.initial.task_position)[0] += 0.002 * i;
    if (auto* ring = std::get_if<aic::environment::Ring>(&s.environment)) {
      ring->stiffness *= 1.0 + 0.1 * i;
    }
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<fs::path> continuous_configs() {
  std::vector<fs::path> files;
  for (const char* folder : {"configs/paper", "configs/baselines", "configs/examples"})
    for (const auto& entry : fs::directory_iterator(fs::path(AIC_SOURCE_DIR) / folder))
      if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(RunLockstep, EveryShippedContinuousScenarioInAGroupAsAlone) {
  LANES_OR_SKIP(lanes);
  int groups = 0;
  for (const fs::path& file : continuous_configs()) {
    // One point more than a group holds: a full group, then one of a single point.
    const auto points = family(file, lanes + 1, 0.3);
    if (!aic::runner::lockstep_capable(points[0])) continue;
    ++groups;
    const std::vector<RunRequest> requests(points.size());
    const auto together = aic::runner::run_lockstep(points, requests);
    ASSERT_EQ(together.size(), points.size()) << file;
    for (std::size_t i = 0; i < points.size(); ++i) {
      expect_same(aic::runner::run(points[i], RunRequest{}), together[i],
                  file.filename().string() + " point " + std::to_string(i) + " (" +
                      aic::runner::lockstep_instruction_set() + ")");
    }
  }
  EXPECT_GE(groups, 10) << "the shipped continuous scenarios were not found";
}

TEST(RunLockstep, WrittenFilesAreTheFilesOfRunsAlone) {
  LANES_OR_SKIP(lanes);
  const auto points = family(fs::path(AIC_SOURCE_DIR) / "configs/paper/test2_ring_contact.yaml",
                             std::min(lanes, 3), 0.2);
  std::vector<RunRequest> requests(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    requests[i].output = scratch("lane" + std::to_string(i) + ".h5");
    requests[i].keep_traces = false;
  }
  const auto together = aic::runner::run_lockstep(points, requests);
  for (std::size_t i = 0; i < points.size(); ++i) {
    RunRequest alone;
    alone.output = scratch("alone" + std::to_string(i) + ".h5");
    alone.keep_traces = false;
    aic::runner::run(points[i], alone);
    EXPECT_TRUE(together[i].traces.channels.empty());
    EXPECT_EQ(together[i].output, *requests[i].output);
    const aic::io::TraceFile a(*alone.output), b(*requests[i].output);
    EXPECT_EQ(a.attribute("status"), b.attribute("status"));
    EXPECT_EQ(a.attribute("verdict"), b.attribute("verdict"));
    EXPECT_EQ(a.attribute("scenario"), b.attribute("scenario"));
    for (const char* path : {"/time", "/joint/position", "/contact/force", "/estimate/dynamic",
                             "/summary/rms_impedance_error", "/summary/contact_fraction"}) {
      EXPECT_TRUE(same_bits(a.read(path).values, b.read(path).values)) << path << " point " << i;
    }
  }
}

TEST(RunLockstep, FamiliesAreTheSameScenarioButForItsNumbers) {
  const auto base =
      aic::io::load_scenario(fs::path(AIC_SOURCE_DIR) / "configs/paper/test1_physical_arm.yaml");
  auto other = base;
  other.controller.proportional_gain[1] += 1.0;
  other.arm.physical->link_masses[0] *= 1.1;
  other.arm.friction.viscous[0] = 0.0;
  other.arm.initial.task_position = std::vector<double>{0.5, -0.4};
  other.output.compression = 4;
  other.verdict = {};
  EXPECT_TRUE(aic::runner::same_lockstep_family(base, other));
  auto changed = base;
  changed.simulation.time_step *= 1.0 + 1e-12;
  EXPECT_FALSE(aic::runner::same_lockstep_family(base, changed)) << "the time step";
  changed = base;
  changed.controller.potential = aic::control::Potential::kTanhPd;
  EXPECT_FALSE(aic::runner::same_lockstep_family(base, changed)) << "the potential";
  changed = base;
  changed.arm.saturate_torque = false;
  EXPECT_FALSE(aic::runner::same_lockstep_family(base, changed)) << "saturation";
  changed = base;
  changed.output.decimation += 1;
  EXPECT_FALSE(aic::runner::same_lockstep_family(base, changed)) << "the decimation";
  changed = base;
  std::get<aic::path::Lissajous>(changed.path).amplitude += 1e-9;
  EXPECT_FALSE(aic::runner::same_lockstep_family(base, changed)) << "the path";
  // A sampled controller, a serial arm and a MuJoCo plant run alone.
  changed = base;
  changed.controller.sample_period = 1e-3;
  EXPECT_FALSE(aic::runner::lockstep_capable(changed));
  changed = base;
  changed.plant.type = aic::io::PlantType::mujoco;
  EXPECT_FALSE(aic::runner::lockstep_capable(changed));
  changed = base;
  changed.arm.model = aic::io::ArmModel::serial;
  EXPECT_FALSE(aic::runner::lockstep_capable(changed));
  EXPECT_TRUE(aic::runner::lockstep_capable(base));
}

TEST(RunLockstep, RefusesOtherFamiliesAndBadScenariosBeforeAnyFileExists) {
  LANES_OR_SKIP(lanes);
  (void)lanes;
  const fs::path paper = fs::path(AIC_SOURCE_DIR) / "configs/paper";
  auto points = family(paper / "test1_physical_arm.yaml", 2, 0.1);
  std::vector<RunRequest> requests(2);
  requests[0].output = scratch("refused0.h5");
  requests[1].output = scratch("refused1.h5");
  auto mixed = points;
  mixed[1].controller.potential = aic::control::Potential::kTanhPd;
  EXPECT_THROW(aic::runner::run_lockstep(mixed, requests), std::invalid_argument);
  auto bad = points;
  bad[1].controller.impedance.inertia[0] = 0.0;
  EXPECT_THROW(aic::runner::run_lockstep(bad, requests), aic::io::ConfigError);
  EXPECT_FALSE(fs::exists(*requests[0].output));
  EXPECT_FALSE(fs::exists(*requests[1].output));
  EXPECT_THROW(aic::runner::run_lockstep(points, std::vector<RunRequest>(1)),
               std::invalid_argument);
  EXPECT_TRUE(aic::runner::run_lockstep({}, {}).empty());
}

}  // namespace
