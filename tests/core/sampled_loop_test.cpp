// The sampled closed loop: zero-order hold, convergence to the continuous loop as T_s → h,
// delay as a shift of the command sequence, divergence reports.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "aic/control/sampled_controller.hpp"
#include "aic/simulation/paper_tests.hpp"
#include "aic/simulation/run.hpp"
#include "aic/simulation/sensors.hpp"

namespace {

using namespace aic;
using Arm = model::Planar2R;
using Loop = simulation::ClosedLoop<Arm>;
using Sampled = simulation::SampledLoop<Arm>;

struct Recorder {
  std::vector<Loop::Signals> samples;
  void sample(const Loop::State&, const Loop::Signals& sig) { samples.push_back(sig); }
  void progress(double) {}
};

constexpr double kStep = 1e-4;

template <class L>
simulation::RunResult run(L& loop, Recorder& rec, double duration, std::int64_t decimation = 1) {
  simulation::RunOptions opt;
  opt.duration = duration;
  opt.time_step = kStep;
  opt.decimation = decimation;
  return simulation::simulate(
      loop, loop.initial_state(simulation::paper::test1_initial_joints(), {0, 0}), opt, rec);
}

// The command the sampled controller computed at the sample whose law `sig` holds.
Arm::JointVector computed_command(const Loop::Signals& sig) {
  return Loop::Controller::command(sig.law, sig.law.filtered_acceleration);
}

TEST(SampledLoop, TorqueIsHeldConstantWithinEverySamplePeriod) {
  const Loop parts = simulation::paper::test1();
  Sampled loop(parts, kStep, 10, 0);
  Recorder rec;
  const auto r = run(loop, rec, 0.2);
  ASSERT_EQ(r.status, simulation::RunStatus::kCompleted) << r.message;
  ASSERT_EQ(rec.samples.size(), 2001u);
  int changes = 0;
  for (std::size_t k = 1; k + 1 < rec.samples.size(); ++k) {
    const bool sample_instant = k % 10 == 0;
    const bool same = rec.samples[k].torque == rec.samples[k - 1].torque;
    if (!sample_instant) {
      ASSERT_TRUE(same) << "step " << k;
    } else if (!same) {
      ++changes;
    }
  }
  EXPECT_EQ(changes, 199);  // a new command at every one of the 199 later samples
}

TEST(SampledLoop, WithNoDelayTheCommandAppliedIsTheOneComputedAtTheSample) {
  const Loop parts = simulation::paper::test1();
  Sampled loop(parts, kStep, 5, 0);
  Recorder rec;
  ASSERT_EQ(run(loop, rec, 0.05).status, simulation::RunStatus::kCompleted);
  for (std::size_t k = 0; k < rec.samples.size(); k += 5)
    ASSERT_EQ(rec.samples[k].torque_command, computed_command(rec.samples[k])) << k;
}

TEST(SampledLoop, DelayShiftsTheCommandSequenceByWholeSamples) {
  const Loop parts = simulation::paper::test1();
  for (std::int64_t d : {1, 3}) {
    Sampled loop(parts, kStep, 5, d);
    Recorder rec;
    ASSERT_EQ(run(loop, rec, 0.1).status, simulation::RunStatus::kCompleted);
    std::vector<Arm::JointVector> computed, applied;
    for (std::size_t k = 0; k + 1 < rec.samples.size(); k += 5) {
      computed.push_back(computed_command(rec.samples[k]));
      applied.push_back(rec.samples[k].torque_command);
    }
    ASSERT_EQ(computed.size(), 200u);
    for (std::size_t i = 0; i < applied.size(); ++i) {
      const std::size_t from =
          i < static_cast<std::size_t>(d) ? 0 : i - static_cast<std::size_t>(d);
      ASSERT_EQ(applied[i], computed[from]) << "d = " << d << ", sample " << i;
    }
    EXPECT_NE(computed[10], computed[9]);  // the shift is visible
  }
}

// On a set point held at rest with frozen adaptation and exact estimates, the plant does not
// move whatever the delay, so the torque sequence with delay d is the d = 0 one shifted.
TEST(SampledLoop, DelayOnAFrozenSetPointIsAShiftOfTheUndelayedSequence) {
  auto c = simulation::paper::test1_controller();
  c.dynamic_adaptation_gain.setZero();
  c.kinematic_adaptation_gain.setZero();
  c.initial_dynamic_estimate = simulation::paper::plant().dynamic_parameters;
  c.initial_kinematic_estimate = simulation::paper::plant().kinematic_parameters;
  const auto q0 = simulation::paper::test1_initial_joints();
  const auto k0 = Arm{}.configure(q0);
  const Arm::TaskVector x0 =
      Arm{}.forward_kinematics(k0, simulation::paper::plant().kinematic_parameters);
  const Loop parts(simulation::paper::plant(), c, environment::FreeSpace{}, path::SetPoint{x0});
  auto sequence = [&](std::int64_t d) {
    Sampled loop(parts, kStep, 10, d);
    Recorder rec;
    EXPECT_EQ(run(loop, rec, 0.05).status, simulation::RunStatus::kCompleted);
    std::vector<Arm::JointVector> out;
    for (std::size_t k = 0; k + 1 < rec.samples.size(); k += 10)
      out.push_back(rec.samples[k].torque);
    return out;
  };
  const auto base = sequence(0);
  ASSERT_GT(base.front().norm(), 1.0);  // gravity is held up
  for (std::int64_t d : {1, 2}) {
    const auto delayed = sequence(d);
    ASSERT_EQ(delayed.size(), base.size());
    for (std::size_t i = static_cast<std::size_t>(d); i < base.size(); ++i)
      EXPECT_EQ(delayed[i], base[i - static_cast<std::size_t>(d)]) << "d = " << d << ", " << i;
  }
}

// Largest joint-position difference from the continuous run over the common instants.
double distance_to_continuous(std::int64_t decimation, const Recorder& continuous,
                              double duration) {
  const Loop parts = simulation::paper::test1();
  Sampled loop(parts, kStep, decimation, 0);
  Recorder rec;
  EXPECT_EQ(run(loop, rec, duration).status, simulation::RunStatus::kCompleted);
  double largest = 0.0;
  for (std::size_t k = 0; k < rec.samples.size(); ++k)
    largest = std::max(largest, (rec.samples[k].q - continuous.samples[k].q).cwiseAbs().maxCoeff());
  return largest;
}

// Zero-order hold and forward Euler are both first order: the distance falls at least as T_s.
TEST(SampledLoop, ApproachesTheContinuousLoopAtFirstOrderInTheSamplePeriod) {
  const double duration = 0.5;
  const Loop continuous_loop = simulation::paper::test1();
  Recorder continuous;
  ASSERT_EQ(run(continuous_loop, continuous, duration).status, simulation::RunStatus::kCompleted);
  const double e16 = distance_to_continuous(16, continuous, duration);
  const double e8 = distance_to_continuous(8, continuous, duration);
  const double e4 = distance_to_continuous(4, continuous, duration);
  const double e2 = distance_to_continuous(2, continuous, duration);
  // Measured (h = 0.1 ms, 0.5 s of Test 1): 2.23 from 16 h to 8 h and 2.10 from 8 h to 4 h
  // (not yet asymptotic), 1.00 from 4 h to 2 h: the first order that zero-order hold and forward
  // Euler predict.
  int pair = 0;
  for (auto [coarse, fine] : {std::pair{e16, e8}, {e8, e4}, {e4, e2}}) {
    const double order = std::log2(coarse / fine);
    RecordProperty("order_" + std::to_string(pair++), std::to_string(order));
    EXPECT_GT(order, 0.8) << coarse << " vs " << fine;
    EXPECT_LT(order, 2.6) << coarse << " vs " << fine;
  }
  const double finest = std::log2(e4 / e2);
  EXPECT_GT(finest, 0.8);
  EXPECT_LT(finest, 1.25);
  EXPECT_LT(e2, 1e-3);
}

// A second run of the same loop object starts from the same discrete state as the first (the
// sensors' random stream, the delay line, the held torque and s_{k+1} are reset by `start`), so
// it gives the same trace, bit for bit; the loop is built from a temporary (it owns its parts).
TEST(SampledLoop, ASecondRunOfTheSameLoopRepeatsTheFirst) {
  simulation::SensorParameters<Arm> sensors;
  sensors.encoder_counts = 1 << 16;
  sensors.velocity_noise = 0.02;
  sensors.force_noise << 0.06, 0.06;
  Sampled loop(simulation::paper::test2(), kStep, 10, 2, sensors);
  simulation::RunOptions opt;
  opt.duration = 0.3;
  opt.time_step = kStep;
  const auto q0 = simulation::paper::test2_initial_joints();
  Recorder first, second;
  ASSERT_EQ(simulation::simulate(loop, loop.initial_state(q0, {0, 0}), opt, first).status,
            simulation::RunStatus::kCompleted);
  ASSERT_EQ(simulation::simulate(loop, loop.initial_state(q0, {0, 0}), opt, second).status,
            simulation::RunStatus::kCompleted);
  ASSERT_EQ(first.samples.size(), second.samples.size());
  std::size_t torque_changes = 0;
  for (std::size_t k = 0; k < first.samples.size(); ++k) {
    ASSERT_EQ(first.samples[k].q, second.samples[k].q) << "sample " << k;
    ASSERT_EQ(first.samples[k].torque, second.samples[k].torque) << "sample " << k;
    ASSERT_EQ(first.samples[k].measured.contact_force, second.samples[k].measured.contact_force)
        << "sample " << k;
    if (k > 0 && first.samples[k].torque != first.samples[k - 1].torque) ++torque_changes;
  }
  EXPECT_GT(torque_changes, 100u);  // the runs did something
  // And a loop built afresh gives it too: the reset state is the one the loop is built with.
  Sampled fresh(simulation::paper::test2(), kStep, 10, 2, sensors);
  Recorder third;
  ASSERT_EQ(simulation::simulate(fresh, fresh.initial_state(q0, {0, 0}), opt, third).status,
            simulation::RunStatus::kCompleted);
  EXPECT_EQ(third.samples.back().q, first.samples.back().q);
}

TEST(SampledLoop, TooLongASamplePeriodReportsDivergenceWithTheTime) {
  auto plant = simulation::paper::plant();
  plant.saturate_torque = false;  // unbounded torque: an unstable loop becomes non-finite
  const Loop parts(plant, simulation::paper::test1_controller(), environment::FreeSpace{},
                   simulation::paper::test1_path());
  Sampled loop(parts, kStep, 100, 1);  // 10 ms and one sample of delay: K_D/M_d = 1000 1/s
  Recorder rec;
  const auto r = run(loop, rec, 2.0, 100);
  ASSERT_EQ(r.status, simulation::RunStatus::kDiverged) << r.message;
  EXPECT_NE(r.message.find("t = "), std::string::npos) << r.message;
  EXPECT_LT(r.final_time, 2.0);
}

TEST(SampledController, ImpedanceFilterUpdateIsTheExactSolutionForAHeldForce) {
  auto c = simulation::paper::test2_controller();
  const control::AdaptiveImpedanceController<Arm> controller(c);
  const double period = 1e-3;
  const control::SampledController<Arm> sampled(controller, period);
  // A critically damped or under-damped axis: compare with the closed form of the step response.
  const double md = c.impedance_inertia[0], bd = c.impedance_damping[0],
               kd = c.impedance_stiffness[0];
  const auto& axis = sampled.impedance_axis(0);
  // From rest with f held: x(T) is the step response of 1/(M s² + B s + K) at T.
  const double wn = std::sqrt(kd / md), zeta = bd / (2.0 * std::sqrt(kd * md));
  double x_exact = 0.0;
  if (zeta < 1.0) {
    const double wd = wn * std::sqrt(1 - zeta * zeta);
    x_exact = (1.0 - std::exp(-zeta * wn * period) *
                         (std::cos(wd * period) + zeta * wn / wd * std::sin(wd * period))) /
              kd;
  } else {
    const double s1 = -wn * (zeta - std::sqrt(zeta * zeta - 1)),
                 s2 = -wn * (zeta + std::sqrt(zeta * zeta - 1));
    x_exact = (1.0 + (s2 * std::exp(s1 * period) - s1 * std::exp(s2 * period)) / (s1 - s2)) / kd;
  }
  EXPECT_NEAR(axis.input[0], x_exact, 1e-12 * std::max(1.0, std::abs(x_exact)) + 1e-15);
  // Starting at x = 1 at rest with f = K_d held is the equilibrium: Φ00 + Γ0 K_d = 1.
  EXPECT_NEAR(axis.transition(0, 0), 1.0 - kd * x_exact, 1e-12);
}

}  // namespace

namespace {

using aic::simulation::NormalSource;
using aic::simulation::SensorParameters;
using aic::simulation::Sensors;

TEST(NormalSource, IsReproducibleAndStandard) {
  NormalSource a(42), b(42), c(43);
  double sum = 0.0, sum_sq = 0.0;
  const int count = 200000;
  bool differs = false;
  for (int i = 0; i < count; ++i) {
    const double x = a.next();
    ASSERT_EQ(x, b.next());
    if (x != c.next()) differs = true;
    sum += x;
    sum_sq += x * x;
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(sum / count, 0.0, 0.01);      // σ of the mean: 0.0022
  EXPECT_NEAR(sum_sq / count, 1.0, 0.015);  // σ of the variance: 0.0032
}

TEST(Sensors, IdealSensorsReadTheTrueSignals) {
  const auto plant = aic::simulation::paper::plant();
  Sensors<Arm> s(SensorParameters<Arm>{}, 1e-3, plant);
  const Arm::JointVector q{0.3, -1.1}, qd{0.2, 0.4};
  const Arm::TaskVector f{1.5, -2.0};
  const auto y = s.sample(plant.arm, q, qd, f);
  EXPECT_EQ(y.q, q);
  EXPECT_EQ(y.qd, qd);
  EXPECT_EQ(y.contact_force, f);
  EXPECT_EQ(y.x, plant.arm.forward_kinematics(plant.arm.configure(q), plant.kinematic_parameters));
}

TEST(Sensors, EncoderAndForceQuantizationAndTheDifferencedVelocity) {
  const auto plant = aic::simulation::paper::plant();
  SensorParameters<Arm> p;
  p.encoder_counts = 1000;
  p.velocity_by_difference = true;
  p.force_bias << 0.1, -0.1;
  p.force_resolution = 0.25;
  const double period = 1e-3;
  Sensors<Arm> s(p, period, plant);
  const double quantum = 2.0 * std::numbers::pi / 1000.0;
  const Arm::JointVector q0{0.3001, -1.1}, q1{0.3101, -1.0995};
  const auto y0 = s.sample(plant.arm, q0, Arm::JointVector::Zero(), Arm::TaskVector{1.0, 1.3});
  const auto y1 = s.sample(plant.arm, q1, Arm::JointVector::Zero(), Arm::TaskVector{1.0, 1.3});
  for (const auto& [y, q] : {std::pair{y0, q0}, std::pair{y1, q1}}) {
    for (int i = 0; i < 2; ++i) {
      EXPECT_DOUBLE_EQ(y.q[i], quantum * std::round(y.q[i] / quantum));
      EXPECT_LE(std::abs(y.q[i] - q[i]), 0.5 * quantum);
    }
  }
  EXPECT_EQ(y0.qd, Arm::JointVector::Zero());  // no previous sample
  EXPECT_EQ(y1.qd, ((y1.q - y0.q) / period).eval());
  EXPECT_EQ(y1.contact_force, (Arm::TaskVector{1.0, 1.25}));  // 1.1 → 1.0, 1.2 → 1.25
}

}  // namespace
