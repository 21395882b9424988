// An arm model whose numbers of parameters are known only at run time (r, p = Eigen::Dynamic with
// a maximum) runs the same loops as a fixed-size one: Planar2R behind the dynamic-sized adaptor
// of dynamic_sized.hpp gives the paper's Test 1 and Test 2, continuous and sampled with sensors,
// bit for bit as Planar2R itself. Each run lasts one period of its path: 2π s of Test 1's
// Lissajous curve (ω = 3 and 2 rad/s, eq. 39), 8 s of Test 2's circle (ω = π/4 rad/s, eq. 41):
// the approach, the first contact and a whole revolution on the ring.
#include "dynamic_sized.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "aic/simulation/paper_tests.hpp"
#include "aic/simulation/run.hpp"
#include "aic/simulation/sampled_loop.hpp"
#include "aic/simulation/trace.hpp"

namespace {

using namespace aic;
using test_models::DynamicSized2R;
using Fixed = model::Planar2R;
using FixedLoop = simulation::ClosedLoop<Fixed>;
using DynamicLoop = simulation::ClosedLoop<DynamicSized2R>;

static_assert(model::ArmModel<DynamicSized2R>);
static_assert(!model::ExactInertiaCheck<DynamicSized2R>);
// The controller block keeps room for the maximum counts: the same layout as Planar2R's.
static_assert(DynamicLoop::kStateSize == FixedLoop::kStateSize);

// Every logged instant's state and a few signals, in one row.
template <class Loop>
struct Recorder {
  const Loop* loop;
  bool sampled;  // the loop fills sig.measured (a continuous loop leaves it unset)
  std::vector<std::vector<double>> rows;
  void sample(const typename Loop::State& s, const typename Loop::Signals& sig) {
    std::vector<double> row(s.data(), s.data() + s.size());
    auto put = [&row](const auto& v) {
      for (Eigen::Index i = 0; i < v.size(); ++i) row.push_back(v[i]);
    };
    row.push_back(sig.time);
    put(sig.x);
    put(sig.acceleration_used);
    put(sig.acceleration);
    put(sig.torque_command);
    put(sig.torque);
    put(sig.contact.force);
    put(sig.law.impedance_error);
    put(sig.law.kinematic_estimate_rate);
    if (sampled) {
      put(sig.measured.q);
      put(sig.measured.contact_force);
    }
    row.push_back(loop->lyapunov(s, sig));
    rows.push_back(std::move(row));
  }
  void progress(double) {}
};

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

template <class FixedRun, class DynamicRun>
void expect_bit_identical(const FixedRun& fixed, const DynamicRun& dynamic) {
  EXPECT_EQ(fixed.result.status, dynamic.result.status);
  EXPECT_EQ(fixed.result.steps, dynamic.result.steps);
  ASSERT_EQ(fixed.result.summary.size(), dynamic.result.summary.size());
  for (std::size_t i = 0; i < fixed.result.summary.size(); ++i) {
    const auto& a = fixed.result.summary[i];
    const auto& b = dynamic.result.summary[i];
    ASSERT_EQ(a.name, b.name);
    if (a.name == "wall_time" || a.name == "steps_per_second") continue;
    EXPECT_EQ(a.units, b.units) << a.name;
    ASSERT_EQ(a.values.size(), b.values.size()) << a.name;
    for (std::size_t j = 0; j < a.values.size(); ++j)
      EXPECT_TRUE(same_bits(a.values[j], b.values[j]))
          << a.name << "[" << j << "]: " << a.values[j] << " vs " << b.values[j];
  }
  ASSERT_EQ(fixed.rows.size(), dynamic.rows.size());
  ASSERT_GT(fixed.rows.size(), 100u);
  int differing = 0;
  for (std::size_t k = 0; k < fixed.rows.size(); ++k) {
    ASSERT_EQ(fixed.rows[k].size(), dynamic.rows[k].size());
    for (std::size_t j = 0; j < fixed.rows[k].size(); ++j)
      if (!same_bits(fixed.rows[k][j], dynamic.rows[k][j])) {
        if (++differing <= 5)
          ADD_FAILURE() << "row " << k << ", column " << j << ": " << fixed.rows[k][j] << " vs "
                        << dynamic.rows[k][j];
      }
  }
  EXPECT_EQ(differing, 0);
}

template <class Loop>
struct Run {
  simulation::RunResult result;
  std::vector<std::vector<double>> rows;
};

template <class LoopRef>
Run<std::remove_const_t<LoopRef>> run(LoopRef& loop, const typename LoopRef::State& start,
                                      double duration, double h) {
  using Loop = std::remove_const_t<LoopRef>;
  Recorder<Loop> recorder{&loop, Loop::kHooks.before_step, {}};
  simulation::RunOptions options;
  options.duration = duration;
  options.time_step = h;
  options.decimation = 200;
  Run<Loop> out;
  out.result = simulation::simulate(loop, start, options, recorder);
  out.rows = std::move(recorder.rows);
  return out;
}

constexpr double kTest1Period = 2.0 * std::numbers::pi;  // s
constexpr double kTest2Period = 8.0;                     // s

struct PaperTest {
  FixedLoop loop;
  Fixed::JointVector q0;
  double duration, h;
};

// 1: Test 1; 2: Test 2; 3: Test 2 with every robust option of the adaptation laws on
// (projection onto bounds, σ-modification, dead zone).
PaperTest paper_test(int which) {
  namespace paper = simulation::paper;
  if (which == 1)
    return {paper::test1(), paper::test1_initial_joints(), kTest1Period, paper::kTest1TimeStep};
  if (which == 3) {
    auto c = paper::test2_controller();
    c.robust.dynamic.project = c.robust.kinematic.project = true;
    c.robust.dynamic.lower << 1.0, 0.05, 0.05, 20.0, 0.5;
    c.robust.dynamic.upper << 4.0, 0.25, 0.3, 40.0, 2.0;
    c.robust.kinematic.lower << 0.4, 0.4;
    c.robust.kinematic.upper << 0.55, 0.62;
    c.robust.dynamic.leakage = 0.01;
    c.robust.kinematic.leakage = 0.1;
    c.robust.dead_zone = 1e-3;
    return {FixedLoop(paper::plant(), c, paper::test2_ring(), paper::test2_path()),
            paper::test2_initial_joints(), kTest2Period, paper::kTest2TimeStep};
  }
  return {paper::test2(), paper::test2_initial_joints(), kTest2Period, paper::kTest2TimeStep};
}

class DynamicSized : public ::testing::TestWithParam<int> {};

TEST_P(DynamicSized, ContinuousLoopGivesTheFixedSizeResultsBitForBit) {
  const PaperTest t = paper_test(GetParam());
  const DynamicLoop dynamic = test_models::dynamic_sized(t.loop);
  const auto a = run(t.loop, t.loop.initial_state(t.q0, {0, 0}), t.duration, t.h);
  const auto b = run(dynamic, dynamic.initial_state(t.q0, {0, 0}), t.duration, t.h);
  EXPECT_EQ(a.result.status, simulation::RunStatus::kCompleted);
  expect_bit_identical(a, b);
}

TEST_P(DynamicSized, SampledLoopWithSensorsGivesTheFixedSizeResultsBitForBit) {
  const PaperTest t = paper_test(GetParam());
  simulation::SensorParameters<Fixed> sensors;
  sensors.encoder_counts = 1 << 20;
  sensors.velocity_noise = 0.01;
  sensors.force_noise << 0.06, 0.06;
  sensors.force_bias << 0.01, -0.02;
  sensors.force_resolution = 0.0625;
  sensors.seed = 7;
  // 5 kHz with one sample of delay in Test 1, 4 kHz in Test 2.
  const std::int64_t decimation = GetParam() == 1 ? 2 : 5;
  const std::int64_t delay = GetParam() == 1 ? 1 : 0;
  simulation::SampledLoop<Fixed> fixed(t.loop, t.h, decimation, delay, sensors);
  simulation::SampledLoop<DynamicSized2R> dynamic(test_models::dynamic_sized(t.loop), t.h,
                                                  decimation, delay,
                                                  test_models::dynamic_sized(sensors));
  const auto a = run(fixed, fixed.initial_state(t.q0, {0, 0}), t.duration, t.h);
  const auto b = run(dynamic, dynamic.initial_state(t.q0, {0, 0}), t.duration, t.h);
  EXPECT_EQ(a.result.status, simulation::RunStatus::kCompleted);
  expect_bit_identical(a, b);
}

INSTANTIATE_TEST_SUITE_P(PaperTests, DynamicSized, ::testing::Values(1, 2, 3),
                         [](const auto& test) {
                           return test.param == 3 ? std::string("Test2Robust")
                                                  : "Test" + std::to_string(test.param);
                         });

// The trace of a dynamic-sized model has the columns of its run-time counts.
TEST(DynamicSizedTrace, ChannelsHaveTheRunTimeCountsOfColumns) {
  const auto fixed = simulation::trace_channels(Fixed{});
  const auto dynamic = simulation::trace_channels(DynamicSized2R{});
  ASSERT_EQ(fixed.size(), dynamic.size());
  for (std::size_t i = 0; i < fixed.size(); ++i) {
    EXPECT_EQ(fixed[i].path, dynamic[i].path);
    EXPECT_EQ(fixed[i].columns, dynamic[i].columns) << fixed[i].path;
  }
}

// Parameter vectors whose length is not the arm's count are refused when the loop is built.
TEST(DynamicSizedLoop, ParameterVectorsOfAnotherLengthAreRefused) {
  const FixedLoop f = simulation::paper::test1();
  auto c = test_models::dynamic_sized(f.controller().parameters());
  c.initial_dynamic_estimate.resize(4);
  EXPECT_THROW(
      DynamicLoop(test_models::dynamic_sized(f.plant()), c, f.environment(), f.desired_path()),
      std::invalid_argument);
  auto plant = test_models::dynamic_sized(f.plant());
  plant.kinematic_parameters.resize(1);
  EXPECT_THROW(DynamicLoop(plant, test_models::dynamic_sized(f.controller().parameters()),
                           f.environment(), f.desired_path()),
               std::invalid_argument);
  // Just right: the converted parameters build.
  EXPECT_NO_THROW(test_models::dynamic_sized(f));
}

}  // namespace
