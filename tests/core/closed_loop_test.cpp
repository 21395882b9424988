#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <limits>

#include "aic/model/planar2r_horizontal.hpp"
#include "aic/simulation/paper_tests.hpp"
#include "aic/simulation/rk4.hpp"
#include "aic/simulation/run.hpp"
#include "aic/simulation/trace.hpp"

namespace {

using namespace aic;
using Arm = model::Planar2R;
using Loop = simulation::ClosedLoop<Arm>;

struct Recorder {
  std::vector<Loop::Signals> samples;
  void sample(const Loop::State&, const Loop::Signals& s) { samples.push_back(s); }
  void progress(double) {}
};

// Eq. (7) solved for q̈ (physical_plant.hpp), the one place every loop's plant goes through: the
// acceleration satisfies M q̈ = τ − passive, and with a torque affine in q̈, τ = τ_0 + D q̈, it
// satisfies M q̈ = τ_0 + D q̈ − passive; with D = 0 the two forms agree.
TEST(PhysicalPlant, AccelerationSolvesEquation7WithTheTorqueGivenOrAffineInIt) {
  using Plant = simulation::PhysicalPlant<Arm>;
  const Plant plant(simulation::paper::plant(), simulation::paper::test2_ring());
  const Arm::JointVector q{0.3, -1.2}, qd{0.4, -0.7}, torque{20.0, -3.0};
  const auto k = Arm{}.configure(q);
  const Arm::Jacobian jac = Arm{}.jacobian(k, plant.plant().kinematic_parameters);
  const environment::ContactForce contact{Eigen::Vector2d{-4.0, 7.0}, true, true};
  const Arm::JointMatrix m = plant.inertia(k);
  const Arm::JointVector passive = plant.passive_torque(k, qd, jac, contact);
  const Arm::JointVector qdd = Plant::acceleration(m, torque, passive);
  EXPECT_LT((m * qdd - (torque - passive)).norm(), 1e-12 * torque.norm());

  Arm::JointMatrix gain;
  gain << 0.8, -0.1, -0.1, 0.05;
  const Arm::JointVector qdd_affine = Plant::acceleration(m, gain, torque, passive);
  EXPECT_LT((m * qdd_affine - (torque + gain * qdd_affine - passive)).norm(),
            1e-12 * torque.norm());
  EXPECT_EQ(Plant::acceleration(m, Arm::JointMatrix::Zero(), torque, passive), qdd);
}

TEST(ClosedLoop, InitialStateStartsAtTheRequestedPostureWithZeroFilteredKinematics) {
  const Loop loop = simulation::paper::test1();
  const auto q0 = simulation::paper::test1_initial_joints();
  const Loop::State s = loop.initial_state(q0, Arm::JointVector::Zero());
  Loop::State ds;
  Loop::Signals sig;
  loop.evaluate(0.0, s, ds, sig);
  EXPECT_LT((sig.x - Eigen::Vector2d(0.45, -0.45)).norm(), 1e-12);
  EXPECT_LT(sig.q[1], 0.0);  // negative elbow
  // z(0) = 0 and W_k(0) = 0, so the kinematic prediction error starts at zero.
  using L = Loop::ControllerLayout;
  EXPECT_EQ((s.segment<2>(Loop::kController + L::kPositionLowPass) - sig.x).norm(), 0.0);
  EXPECT_EQ(s.segment<4>(Loop::kController + L::kRegressorFilter).norm(), 0.0);
  EXPECT_EQ(sig.law.filtered_acceleration.norm(), 0.0);
}

TEST(ClosedLoop, ExactAccelerationSolvesTheAlgebraicLoopOfTorqueAndAcceleration) {
  auto plant = simulation::paper::plant();
  plant.saturate_torque = false;
  auto c = simulation::paper::test2_controller();
  c.acceleration_source = control::AccelerationSource::kExact;
  const Loop loop(plant, c, simulation::paper::test2_ring(), simulation::paper::test2_path());
  Loop::State s = loop.initial_state({0.2, -1.1}, {0.3, -0.5});
  Loop::State ds;
  Loop::Signals sig;
  loop.evaluate(0.3, s, ds, sig);
  // τ = τ_0 + (M̂ − M̂0) q̈ (eqs. 16, 25) and M q̈ + C q̇ + g + f_r + Jᵀ f_e = τ (eq. 7).
  const auto k = Arm{}.configure(sig.q);
  const auto& th = plant.dynamic_parameters;
  const Arm::JointVector torque =
      sig.law.torque_base + sig.law.acceleration_gain * sig.acceleration;
  EXPECT_LT((torque - sig.torque).norm(), 1e-9 * torque.norm());
  const Arm::JointVector residual =
      Arm{}.inertia(k, th) * sig.acceleration + Arm{}.coriolis_times_velocity(k, sig.qd, th) +
      Arm{}.gravity(k, th) + plant.friction.torque(sig.qd) +
      Arm{}.jacobian(k, plant.kinematic_parameters).transpose() * sig.contact.force - sig.torque;
  EXPECT_LT(residual.norm(), 1e-9 * sig.torque.norm());
  EXPECT_EQ(sig.acceleration_used, sig.acceleration);
}

TEST(ClosedLoop, SaturationClipsTheAppliedTorqueAndKeepsTheCommand) {
  const Loop loop = simulation::paper::test2();
  const Loop::State s =
      loop.initial_state(simulation::paper::test2_initial_joints(), Arm::JointVector::Zero());
  Loop::State ds;
  Loop::Signals sig;
  loop.evaluate(0.0, s, ds, sig);  // a large initial error: the command exceeds the limits
  ASSERT_TRUE(sig.saturated);
  for (int i = 0; i < 2; ++i) {
    EXPECT_LE(std::fabs(sig.torque[i]), loop.plant().torque_limits[i]);
    if (std::fabs(sig.torque_command[i]) > loop.plant().torque_limits[i]) {
      EXPECT_EQ(std::fabs(sig.torque[i]), loop.plant().torque_limits[i]);
    }
  }
}

TEST(ClosedLoop, FrictionActsOnThePlantOnly) {
  auto with = simulation::paper::plant();
  auto without = with;
  without.friction.enabled = false;
  const auto c = simulation::paper::test1_controller();
  const Loop a(with, c, environment::FreeSpace{}, simulation::paper::test1_path());
  const Loop b(without, c, environment::FreeSpace{}, simulation::paper::test1_path());
  const Loop::State s = a.initial_state({0.1, -1.4}, {0.5, -0.2});
  Loop::State da, db;
  Loop::Signals sa, sb;
  a.evaluate(0.2, s, da, sa);
  b.evaluate(0.2, s, db, sb);
  EXPECT_EQ(sa.torque_command, sb.torque_command);  // the controller does not see friction
  EXPECT_GT((sa.acceleration - sb.acceleration).norm(), 1e-3);
}

// The total form of Ĵ̇ q̇ is the time derivative of Ĵ(q(t); θ̂k(t)) along a run: central
// differences over one RK4 step on either side, every 10 ms of Test 2's first 2 s (in contact,
// Γ_k = 5, through the saturated transient), of Ĵ with q̇ held at the instant, and of the whole
// product Ĵ q̇ less Ĵ q̈. The held form misses the θ̂k-rate part, which the differences see.
TEST(ClosedLoop, TotalJacobianRateIsTheTimeDerivativeOfTheEstimatedJacobianAlongARun) {
  auto c = simulation::paper::test2_controller();
  c.jacobian_rate = control::JacobianRate::kTotal;
  const Loop loop(simulation::paper::plant(), c, simulation::paper::test2_ring(),
                  simulation::paper::test2_path());
  constexpr double h = 5e-5;  // Test 2's step
  using L = Loop::ControllerLayout;
  auto estimated_jacobian = [](const Loop::State& s) {
    return Arm{}.jacobian(Arm{}.configure(s.segment<2>(Loop::kJointPosition)),
                          s.segment<2>(Loop::kController + L::kKinematicEstimate));
  };
  simulation::Rk4<Loop::State> rk4;
  auto f = [&loop](double t, const Loop::State& y, Loop::State& dy) { loop.derivative(t, y, dy); };
  Loop::State previous = loop.initial_state(simulation::paper::test2_initial_joints(), {0, 0});
  Loop::State current = previous;
  rk4.step(f, 0.0, current, h);
  double largest_rate_term = 0.0, largest_total_error = 0.0, largest_held_error = 0.0;
  double largest_product_error = 0.0;
  int compared = 0, smooth = 0;
  for (int i = 1; i < 40000; ++i) {  // 2 s
    const double t = i * h;
    Loop::State next = current;
    rk4.step(f, t, next, h);
    if (i % 200 == 0) {
      Loop::State ds;
      Loop::Signals sig;
      loop.evaluate(t, current, ds, sig);
      const Arm::TaskVector difference =
          (estimated_jacobian(next) - estimated_jacobian(previous)) / (2.0 * h) * sig.qd;
      const Arm::TaskVector held = Arm{}.jacobian_derivative_times_velocity(
          Arm{}.configure(sig.q), sig.qd,
          current.segment<2>(Loop::kController + L::kKinematicEstimate));
      const Arm::TaskVector rate_term = Arm{}.kinematic_regressor(Arm{}.configure(sig.q), sig.qd) *
                                        ds.segment<2>(Loop::kController + L::kKinematicEstimate);
      EXPECT_EQ(sig.law.jacobian_rate_times_velocity, held + rate_term) << "t = " << t;
      largest_rate_term = std::max(largest_rate_term, rate_term.norm());
      largest_total_error =
          std::max(largest_total_error, (sig.law.jacobian_rate_times_velocity - difference).norm());
      largest_held_error = std::max(largest_held_error, (held - difference).norm());
      // The same from the difference of the whole product Ĵ(q(t); θ̂k(t)) q̇(t), whose derivative
      // is Ĵ̇ q̇ + Ĵ q̈ with the plant's q̈; where q̈ jumps within the two steps (torque saturation,
      // a Coulomb friction flip, contact onset), a difference of q̇ does not give q̈.
      Loop::State ds_side;
      Loop::Signals before, after;
      loop.evaluate(t - h, previous, ds_side, before);
      loop.evaluate(t + h, next, ds_side, after);
      if ((after.acceleration - before.acceleration).norm() < 0.5 &&
          before.saturated == sig.saturated && sig.saturated == after.saturated) {
        const Arm::TaskVector product_difference =
            (estimated_jacobian(next) * next.segment<2>(Loop::kJointVelocity) -
             estimated_jacobian(previous) * previous.segment<2>(Loop::kJointVelocity)) /
                (2.0 * h) -
            sig.law.estimated_jacobian * sig.acceleration;
        largest_product_error =
            std::max(largest_product_error,
                     (sig.law.jacobian_rate_times_velocity - product_difference).norm());
        ++smooth;
      }
      ++compared;
    }
    previous = current;
    current = next;
  }
  ASSERT_TRUE(current.allFinite());
  ASSERT_EQ(compared, 199);
  ASSERT_GT(largest_rate_term, 0.0);
  EXPECT_LT(largest_total_error, 1e-4 * largest_rate_term)
      << "largest |Y_k θ̂̇k| = " << largest_rate_term;
  EXPECT_GT(largest_held_error, 0.5 * largest_rate_term);
  EXPECT_GT(smooth, 180);                                      // measured 194 of the 199 instants
  EXPECT_LT(largest_product_error, 1e-3 * largest_rate_term);  // measured 7.4e-5 of it
}

// Runs `loop` from Test 1's initial posture with h = 1 ms.
simulation::RunResult run_from_test1_start(const Loop& loop, Recorder& rec, double duration,
                                           std::int64_t decimation,
                                           std::int64_t check_interval = 1024,
                                           const std::atomic<bool>* stop = nullptr) {
  simulation::RunOptions opt;
  opt.duration = duration;
  opt.time_step = 1e-3;
  opt.decimation = decimation;
  opt.check_interval = check_interval;
  return simulation::simulate(
      loop, loop.initial_state(simulation::paper::test1_initial_joints(), {0, 0}), opt, rec, stop);
}

TEST(Simulate, ReportsDivergenceWithTimeAndOffendingQuantityAndKeepsTheLastFiniteSample) {
  auto c = simulation::paper::test1_controller();
  c.proportional_gain << 1e12, 1e12;
  auto plant = simulation::paper::plant();
  plant.saturate_torque = false;
  const Loop loop(plant, c, environment::FreeSpace{}, simulation::paper::test1_path());
  Recorder rec;
  const auto result = run_from_test1_start(loop, rec, 1.0, 1000);
  ASSERT_EQ(result.status, simulation::RunStatus::kDiverged);
  EXPECT_NE(result.message.find("non-finite"), std::string::npos) << result.message;
  EXPECT_NE(result.message.find("t = "), std::string::npos) << result.message;
  EXPECT_NE(result.message.find("; fastest growing before it: "), std::string::npos)
      << result.message;
  // The step's two ends are printed with digits enough to differ.
  const auto from = result.message.find("from t = ") + 9;
  const auto to = result.message.find(" s to t = ", from);
  ASSERT_NE(to, std::string::npos) << result.message;
  const std::string t0 = result.message.substr(from, to - from);
  const std::string t1 =
      result.message.substr(to + 10, result.message.find(' ', to + 10) - to - 10);
  EXPECT_NE(t0, t1) << result.message;
  EXPECT_NEAR(std::stod(t1) - std::stod(t0), 1e-3, 1e-12) << result.message;
  EXPECT_LT(result.final_time, 1.0);
  ASSERT_FALSE(rec.samples.empty());
  EXPECT_NEAR(rec.samples.back().time, result.final_time, 1e-12);
  EXPECT_TRUE(rec.samples.back().q.allFinite());
}

TEST(Simulate, FastestGrowingComponentIsTheLargestGrowthFactorAboveAFloorOfOne) {
  Eigen::Vector3d then(0.5, 1e-9, 100.0), now(0.6, 1e-3, 5000.0);
  EXPECT_EQ(simulation::fastest_growing(then, now), 2);  // ×50; ×1e6 near zero does not count
  now[0] = 60.0;                                         // 60 / max(0.5, 1) = 60 > 50
  EXPECT_EQ(simulation::fastest_growing(then, now), 0);
  EXPECT_EQ(simulation::fastest_growing(now, now), 0);  // a tie goes to the first
  // Shrinking to 1e-3 of itself is not growth.
  EXPECT_EQ(simulation::fastest_growing(Eigen::Vector2d(1e3, 2.0), Eigen::Vector2d(1.0, 2.0)), 1);
}

// The divergence check's test of the state: a finite sum settles it, an overflowing sum of finite
// components does not make them non-finite, and any NaN or infinity anywhere is found.
TEST(Simulate, AllFiniteIsTheComponentWiseTestAtItsEdges) {
  using V = Loop::State;
  const double big = std::numeric_limits<double>::max();
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  V v = V::LinSpaced(-1.0, 1.0);
  EXPECT_TRUE(simulation::all_finite(v));
  v.setConstant(big);  // the sum overflows; every component is finite
  EXPECT_TRUE(simulation::all_finite(v));
  v.setConstant(-big);
  EXPECT_TRUE(simulation::all_finite(v));
  v.setConstant(std::numeric_limits<double>::denorm_min());
  EXPECT_TRUE(simulation::all_finite(v));
  for (const Eigen::Index i : std::array<Eigen::Index, 3>{0, 11, V::SizeAtCompileTime - 1}) {
    for (const double bad : {nan, inf, -inf}) {
      v = V::LinSpaced(-1.0, 1.0);
      v[i] = bad;
      EXPECT_FALSE(simulation::all_finite(v)) << "component " << i << " = " << bad;
      v.setConstant(big);  // with a sum that overflows anyway
      v[i] = bad;
      EXPECT_FALSE(simulation::all_finite(v)) << "component " << i << " = " << bad;
    }
  }
  v = V::Zero();
  v[3] = inf;
  v[4] = -inf;  // their sum is NaN
  EXPECT_FALSE(simulation::all_finite(v));
}

TEST(Simulate, StopsWhenTheStopFlagIsRaisedAndSaysInterrupted) {
  const Loop loop = simulation::paper::test1();
  Recorder rec;
  std::atomic<bool> stop{true};
  const auto result = run_from_test1_start(loop, rec, 10.0, 10, 100, &stop);
  EXPECT_EQ(result.status, simulation::RunStatus::kInterrupted);
  EXPECT_EQ(result.steps, 100);
  EXPECT_NEAR(rec.samples.back().time, 0.1, 1e-12);
}

TEST(Simulate, LogsEveryDecimatedStepAndTheFinalState) {
  const Loop loop = simulation::paper::test1();
  Recorder rec;
  const auto result = run_from_test1_start(loop, rec, 0.105, 10);
  EXPECT_EQ(result.status, simulation::RunStatus::kCompleted);
  EXPECT_EQ(result.steps, 105);
  ASSERT_EQ(rec.samples.size(), 12u);  // t = 0, 0.01, ..., 0.10 and the final 0.105
  EXPECT_NEAR(rec.samples[1].time, 0.01, 1e-15);
  EXPECT_NEAR(rec.samples.back().time, 0.105, 1e-12);
}

// The run loop samples the desired path once for stages at the same time (k2 and k3 of a step; k4
// of a step and the first stage of the next when t + h == (k + 1) h): the same states and signals
// bit for bit as sampling it at every stage. At h = 1 ms both cases occur (t + h is the next
// step's time in about three steps of four, one bit off in the others).
TEST(Simulate, SamplingThePathOnceATimeGivesTheSameRunBitForBit) {
  const Loop loop = simulation::paper::test1();
  const double h = 1e-3;
  const std::int64_t steps = 2000;
  Recorder rec;
  const auto result = run_from_test1_start(loop, rec, static_cast<double>(steps) * h, 1);
  ASSERT_EQ(result.status, simulation::RunStatus::kCompleted);
  ASSERT_EQ(rec.samples.size(), static_cast<std::size_t>(steps + 1));

  Loop::State s = loop.initial_state(simulation::paper::test1_initial_joints(), {0, 0});
  simulation::Rk4<Loop::State> rk4;
  auto every_stage = [&loop](double t, const Loop::State& y, Loop::State& dy) {
    loop.derivative(t, y, dy);  // samples the path itself
  };
  Loop::State k1;
  Loop::Signals sig;
  int reused = 0, resampled = 0;
  for (std::int64_t k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * h;
    loop.evaluate(t, s, k1, sig);
    const auto& logged = rec.samples[static_cast<std::size_t>(k)];
    ASSERT_EQ(logged.time, t) << "step " << k;
    ASSERT_EQ(logged.desired.position, sig.desired.position) << "step " << k;
    ASSERT_EQ(logged.desired.acceleration, sig.desired.acceleration) << "step " << k;
    ASSERT_EQ(logged.q, sig.q) << "step " << k;
    ASSERT_EQ(logged.qd, sig.qd) << "step " << k;
    ASSERT_EQ(logged.torque, sig.torque) << "step " << k;
    ASSERT_EQ(logged.law.impedance_error, sig.law.impedance_error) << "step " << k;
    ASSERT_EQ(logged.law.kinematic_estimate_rate, sig.law.kinematic_estimate_rate) << "step " << k;
    if (k == steps) break;
    (t + h == static_cast<double>(k + 1) * h ? reused : resampled) += 1;
    rk4.step_from(every_stage, t, s, h, k1);
  }
  EXPECT_GT(reused, 1000);
  EXPECT_GT(resampled, 100);
}

}  // namespace

namespace {

// The trace row that fill_trace_row writes is exactly the concatenation of the declared channels,
// for every arm model (the writer sizes its rows from the channels).
template <class Arm>
class TraceRow : public ::testing::Test {};
using TraceArmModels = ::testing::Types<aic::model::Planar2R, aic::model::Planar2RHorizontal>;
TYPED_TEST_SUITE(TraceRow, TraceArmModels);

TYPED_TEST(TraceRow, FillsExactlyTheDeclaredChannelColumnsInOrder) {
  using L = aic::simulation::ClosedLoop<TypeParam>;
  std::size_t columns = 0, kinematic_offset = 0;
  for (const auto& c : aic::simulation::trace_channels(TypeParam{})) {
    if (c.path == "/estimate/kinematic") kinematic_offset = columns;
    columns += static_cast<std::size_t>(c.columns);
  }
  aic::model::Plant<TypeParam> plant;
  plant.kinematic_parameters << 0.45, 0.45;
  plant.dynamic_parameters.setConstant(0.5);
  plant.torque_limits << 150, 15;
  auto c = aic::control::ControllerParameters<TypeParam>();
  c.initial_kinematic_estimate << 0.5, 0.6;
  c.initial_dynamic_estimate.setConstant(0.4);
  const L loop(plant, c, aic::environment::FreeSpace{}, aic::path::SetPoint{{0.4, -0.5}});
  const typename L::State s = loop.initial_state({0.3, -1.0}, {0.0, 0.0});
  typename L::State ds;
  typename L::Signals sig;
  loop.evaluate(0.0, s, ds, sig);
  // One sentinel past the row: it must stay untouched.
  std::vector<double> row(columns + 1, -12345.0);
  aic::simulation::fill_trace_row<TypeParam>(loop, s, sig, std::span<double>(row.data(), columns));
  EXPECT_EQ(row.back(), -12345.0);
  for (std::size_t i = 0; i < columns; ++i) EXPECT_NE(row[i], -12345.0) << "column " << i;
  EXPECT_EQ(row[kinematic_offset], 0.5);
  EXPECT_EQ(row[kinematic_offset + 1], 0.6);
}

}  // namespace
