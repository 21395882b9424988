// The three discretizations of the filtered kinematics z and W_k of eq. (5) in the sampled
// controller (control/sampled_controller.hpp): the consistent scheme is the recursion it is
// defined by, the identity W_k θk = z holds to the order each scheme claims along a joint motion
// (measured by halving T_s), and at the scheme's edges.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "aic/control/sampled_controller.hpp"
#include "aic/model/planar2r.hpp"
#include "aic/simulation/paper_tests.hpp"
#include "aic/simulation/run.hpp"

namespace {

using namespace aic;
using Arm = model::Planar2R;
using Controller = control::AdaptiveImpedanceController<Arm>;
using Filters = control::SampledKinematicFilters<Arm>;
using Scheme = control::KinematicDiscretization;
using L = Controller::Layout;

constexpr double kCutoff = 10.0;  // λ of Test 1
const Arm::KinematicParameters kTheta{0.45, 0.45};

// A smooth joint motion away from singular configurations, and its velocity.
Arm::JointVector q_at(double t) {
  return {0.3 + 0.5 * std::sin(2.0 * t), -1.2 + 0.4 * std::sin(3.0 * t + 0.3)};
}
Arm::JointVector qd_at(double t) {
  return {1.0 * std::cos(2.0 * t), 1.2 * std::cos(3.0 * t + 0.3)};
}
Arm::TaskVector x_at(double t) {
  return Arm{}.forward_kinematics(Arm{}.configure(q_at(t)), kTheta);
}
Controller::RegressorFilter y_at(double t) {
  return Arm{}.kinematic_regressor(Arm{}.configure(q_at(t)), qd_at(t));
}

// The filters run along the motion at period T for `duration`: the largest |W_k θk − z_k| after
// t = `settle` (the filters' start has decayed by e^{−λ settle}).
double identity_error(Scheme scheme, double period, double duration = 3.0, double settle = 1.0) {
  const Filters filters(scheme, kCutoff, period);
  Controller::StateBlock s = Controller::StateBlock::Zero();
  s.segment<2>(L::kPositionLowPass) = x_at(0.0);
  filters.start(y_at(0.0), s);
  double largest = 0.0;
  const auto steps = static_cast<long>(std::lround(duration / period));
  Filters::Output out;
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * period;
    const Arm::TaskVector x = x_at(t);
    const Controller::RegressorFilter y = y_at(t);
    filters.output(s, x, y, out);
    if (t >= settle) largest = std::max(largest, (out.regressor * kTheta - out.velocity).norm());
    filters.advance(x, y, s);
  }
  return largest;
}

std::string text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

const char* name(Scheme s) {
  switch (s) {
    case Scheme::kZeroOrderHold:
      return "zoh";
    case Scheme::kConsistent:
      return "consistent";
    case Scheme::kForwardEuler:
      return "euler";
  }
  return "?";
}

// The observed order of W_k θk − z in T_s, from 2 ms, 1 ms and 0.5 ms: 2 for the consistent
// scheme, 1 for zoh and euler (sampled_controller.hpp derives the leading terms).
void expect_order(Scheme scheme, double low, double high) {
  const double e2 = identity_error(scheme, 2e-3);
  const double e1 = identity_error(scheme, 1e-3);
  const double e05 = identity_error(scheme, 5e-4);
  const double coarse = std::log2(e2 / e1), fine = std::log2(e1 / e05);
  ::testing::Test::RecordProperty(std::string(name(scheme)) + "_order_2ms_1ms", text(coarse));
  ::testing::Test::RecordProperty(std::string(name(scheme)) + "_order_1ms_05ms", text(fine));
  ::testing::Test::RecordProperty(std::string(name(scheme)) + "_error_1ms", text(e1));
  EXPECT_GT(coarse, low) << e2 << " " << e1;
  EXPECT_LT(coarse, high) << e2 << " " << e1;
  EXPECT_GT(fine, low) << e1 << " " << e05;
  EXPECT_LT(fine, high) << e1 << " " << e05;
}

TEST(KinematicDiscretization, ConsistentIdentityErrorIsSecondOrderInTheSamplePeriod) {
  expect_order(Scheme::kConsistent, 1.9, 2.1);
}
TEST(KinematicDiscretization, ZeroOrderHoldIdentityErrorIsFirstOrderInTheSamplePeriod) {
  expect_order(Scheme::kZeroOrderHold, 0.95, 1.05);
}
TEST(KinematicDiscretization, ForwardEulerIdentityErrorIsFirstOrderInTheSamplePeriod) {
  expect_order(Scheme::kForwardEuler, 0.95, 1.05);
}

// The leading terms the comment of SampledKinematicFilters derives: with the forcing filtered by
// λ/(s + λ), zoh's W_k θk − z → −(λ T/2) ẋ and euler's → −(T/2) ż, ż = λ/(s + λ) ẍ.
TEST(KinematicDiscretization, ZeroOrderHoldErrorIsMinusHalfLambdaTimesThePeriodTimesTheVelocity) {
  const double period = 1e-4;
  const Filters filters(Scheme::kZeroOrderHold, kCutoff, period);
  Controller::StateBlock s = Controller::StateBlock::Zero();
  s.segment<2>(L::kPositionLowPass) = x_at(0.0);
  filters.start(y_at(0.0), s);
  Filters::Output out;
  double worst = 0.0, scale = 0.0;
  for (long k = 0; k <= 30000; ++k) {
    const double t = static_cast<double>(k) * period;
    filters.output(s, x_at(t), y_at(t), out);
    const Arm::TaskVector predicted = -(kCutoff * period / 2.0) * (y_at(t) * kTheta);
    if (t >= 1.0) {
      worst = std::max(worst, (out.regressor * kTheta - out.velocity - predicted).norm());
      scale = std::max(scale, predicted.norm());
    }
    filters.advance(x_at(t), y_at(t), s);
  }
  EXPECT_LT(worst, 0.02 * scale) << worst << " against " << scale;
}

// The consistent scheme is the recursion it is defined by, z_{k+1} = e z_k + (1 − e)
// (x_{k+1} − x_k)/T, W_{k+1} = e W_k + (1 − e)(Y_k + Y_{k+1})/2 from z_0 = 0, W_0 = 0, here at
// λT = 0.01 and at λT = 20 (e = 2e-9: W_k is the trapezoid's mean, z the difference quotient).
TEST(KinematicDiscretization, ConsistentSchemeIsTheRecursionOverTheSameInterval) {
  for (const double period : {1e-3, 2.0}) {
    const Filters filters(Scheme::kConsistent, kCutoff, period);
    const double e = std::exp(-kCutoff * period);
    Controller::StateBlock s = Controller::StateBlock::Zero();
    s.segment<2>(L::kPositionLowPass) = x_at(0.0);
    filters.start(y_at(0.0), s);
    Arm::TaskVector z = Arm::TaskVector::Zero();
    Controller::RegressorFilter w = Controller::RegressorFilter::Zero();
    Filters::Output out;
    for (int k = 0; k < 200; ++k) {
      const double t = k * period;
      if (k > 0) {
        const double tp = (k - 1) * period;
        z = e * z + (1.0 - e) * (x_at(t) - x_at(tp)) / period;
        w = e * w + (1.0 - e) * (y_at(tp) + y_at(t)) / 2.0;
      }
      filters.output(s, x_at(t), y_at(t), out);
      ASSERT_LT((out.velocity - z).norm(), 1e-12 * (1.0 + z.norm())) << "k = " << k;
      ASSERT_LT((out.regressor - w).norm(), 1e-12 * (1.0 + w.norm())) << "k = " << k;
      filters.advance(x_at(t), y_at(t), s);
    }
  }
}

// At the first sample every scheme starts from W_0 = 0 and z_0 = 0, as the continuous filters
// do, also when the arm is moving (here q̇(0) ≠ 0).
TEST(KinematicDiscretization, EverySchemeStartsFromZeroFilteredKinematics) {
  ASSERT_GT(y_at(0.0).norm(), 0.1);
  for (const Scheme scheme : {Scheme::kZeroOrderHold, Scheme::kConsistent, Scheme::kForwardEuler}) {
    const control::SampledController<Arm> sampled(Controller(simulation::paper::test1_controller()),
                                                  1e-3, scheme);
    const Controller::StateBlock s = sampled.initial_state(
        sampled.controller().initial_state(x_at(0.0), qd_at(0.0)), q_at(0.0), qd_at(0.0));
    Controller::Measurement y{q_at(0.0), qd_at(0.0), x_at(0.0), Arm::TaskVector::Zero()};
    const auto out = sampled.filtered_kinematics(y, s);
    EXPECT_LT(out.velocity.norm(), 1e-15) << name(scheme);
    EXPECT_LT(out.regressor.norm(), 1e-15) << name(scheme);
  }
}

// As λT → 0 the consistent scheme's gains tend to zoh's (the direct weight (1 − e)/2 of Y_k to 0,
// the velocity gain (1 − e)/T to λ), and forward Euler's decay to e^{−λT}; at λT = 1e-9 the
// three agree to 1e-9 relative at one sample.
TEST(KinematicDiscretization, TheSchemesAgreeAsTheSamplePeriodVanishes) {
  const double period = 1e-10;
  Controller::StateBlock s = Controller::StateBlock::Zero();
  s.segment<2>(L::kPositionLowPass) = x_at(0.0) - 1e-3 * Arm::TaskVector::Ones();
  Eigen::Map<Controller::RegressorFilter>(s.data() + L::kRegressorFilter) = 0.5 * y_at(0.0);
  Filters::Output zoh, consistent, euler;
  Filters(Scheme::kZeroOrderHold, kCutoff, period).output(s, x_at(0.0), y_at(0.0), zoh);
  Filters(Scheme::kConsistent, kCutoff, period).output(s, x_at(0.0), y_at(0.0), consistent);
  Filters(Scheme::kForwardEuler, kCutoff, period).output(s, x_at(0.0), y_at(0.0), euler);
  EXPECT_LT((consistent.velocity - zoh.velocity).norm(), 1e-9 * zoh.velocity.norm());
  EXPECT_LT((consistent.regressor - zoh.regressor).norm(), 1e-9 * zoh.regressor.norm());
  EXPECT_EQ(euler.velocity, zoh.velocity);
  EXPECT_EQ(euler.regressor, zoh.regressor);
  EXPECT_NEAR(Filters(Scheme::kForwardEuler, kCutoff, period).decay(),
              Filters(Scheme::kZeroOrderHold, kCutoff, period).decay(), 1e-18);
}

// Forward Euler's filter multiplier is 1 − λT: it decays just inside λT = 2 and not on it (the
// loader refuses λ T_s ≥ 2 for euler).
TEST(KinematicDiscretization, ForwardEulerDecaysOnlyBelowLambdaTimesThePeriodOfTwo) {
  EXPECT_LT(std::abs(Filters(Scheme::kForwardEuler, kCutoff, 0.1999).decay()), 1.0);
  EXPECT_EQ(std::abs(Filters(Scheme::kForwardEuler, kCutoff, 0.2).decay()), 1.0);
  EXPECT_GT(std::abs(Filters(Scheme::kForwardEuler, kCutoff, 0.2001).decay()), 1.0);
}

// Along the closed loop: Test 1 at 1 kHz with ideal sensors for 20 s. The consistent scheme ends
// with |θ̂k − θk| of the order of 5e-7 m, zoh with 2.7e-3 m and euler with 5e-4 m (measured; the
// bounds leave a factor 4).
struct Last {
  Controller::StateBlock block;
  void sample(const simulation::ClosedLoop<Arm>::State& s,
              const simulation::ClosedLoop<Arm>::Signals&) {
    block = s.segment<L::kSize>(simulation::ClosedLoop<Arm>::kController);
  }
  void progress(double) {}
};

double final_kinematic_error(Scheme scheme) {
  // Built from a temporary: the loop owns a copy of its parts.
  simulation::SampledLoop<Arm> loop(simulation::paper::test1(), 1e-4, 10, 0, {}, scheme);
  simulation::RunOptions opt;
  opt.duration = 20.0;
  opt.time_step = 1e-4;
  opt.decimation = 200000;
  Last last;
  const auto r = simulation::simulate(
      loop, loop.initial_state(simulation::paper::test1_initial_joints(), {0, 0}), opt, last);
  EXPECT_EQ(r.status, simulation::RunStatus::kCompleted) << r.message;
  return (last.block.segment<2>(L::kKinematicEstimate) - kTheta).cwiseAbs().maxCoeff();
}

TEST(KinematicDiscretization, Test1At1kHzEndsWithTheKinematicEstimateEachSchemeAllows) {
  const double consistent = final_kinematic_error(Scheme::kConsistent);
  const double zoh = final_kinematic_error(Scheme::kZeroOrderHold);
  const double euler = final_kinematic_error(Scheme::kForwardEuler);
  RecordProperty("consistent", text(consistent));
  RecordProperty("zoh", text(zoh));
  RecordProperty("euler", text(euler));
  EXPECT_LT(consistent, 2e-6);
  EXPECT_GT(zoh, 1e-3);
  EXPECT_LT(zoh, 1e-2);
  EXPECT_GT(euler, 1.2e-4);
  EXPECT_LT(euler, 2e-3);
}

}  // namespace
