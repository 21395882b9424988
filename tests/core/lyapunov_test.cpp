// The stability theorem where its assumptions hold: exact acceleration, exact kinematics
// (θ̂k(0) = θk, Γ_k = 0), no friction, no saturation, free space, and adaptation gains small
// enough that M − M̂ + M̂0 stays positive definite. Then V of eq. (31) never increases and
// dV/dt equals −ξ̃ᵀ∇U_P(ξ̃) − ζ̂ᵀ(K_D − M_d)ζ̂ (eq. 32).
#include <gtest/gtest.h>

#include "aic/simulation/paper_tests.hpp"
#include "lyapunov_check.hpp"

namespace {

using namespace aic;
using Arm = model::Planar2R;
using Loop = simulation::ClosedLoop<Arm>;

Loop ideal_loop(control::Potential potential) {
  auto plant = simulation::paper::plant();
  plant.friction.enabled = false;
  plant.saturate_torque = false;
  auto c = simulation::paper::test1_controller();
  c.potential = potential;
  c.acceleration_source = control::AccelerationSource::kExact;
  c.initial_kinematic_estimate = plant.kinematic_parameters;
  c.kinematic_adaptation_gain.setZero();
  // Test 1's Γ_d divided by 100 (θd1 by 1000). With the paper's gains the initial transient drives
  // θ̂d to where M − M̂ + M̂0 is indefinite, and the exact algebraic loop has no solution.
  c.dynamic_adaptation_gain << 2.0, 0.00007, 0.008, 2.0, 0.015;
  return {plant, c, environment::FreeSpace{}, simulation::paper::test1_path()};
}

using Trajectory = test_support::Trajectory<Loop>;
using test_support::check_rate;

Trajectory run(const Loop& loop, double duration, double h) {
  return test_support::run_recording_lyapunov(loop, simulation::paper::test1_initial_joints(),
                                              duration, h);
}

class IdealCaseLyapunov : public ::testing::TestWithParam<control::Potential> {};

TEST_P(IdealCaseLyapunov, VNeverIncreasesAndItsRateMatchesEquation32) {
  const double h = 1e-4;
  const Trajectory tr = run(ideal_loop(GetParam()), 4.0, h);
  ASSERT_GT(tr.min_loop_eigenvalue, 0.0) << "M - M_hat + M_hat0 lost positive definiteness";
  const double v0 = tr.v.front();
  ASSERT_GT(v0, 0.0);
  const auto [worst_increase, worst_rate_error, rate_scale, integral] = check_rate(tr, h);
  for (std::size_t k = 1; k + 1 < tr.v.size(); ++k) EXPECT_LE(tr.claimed[k], 0.0);
  // Integration error only: far below the decrease that V actually shows.
  EXPECT_LT(worst_increase, 1e-9 * v0);
  // Pointwise, a central difference of V is only second-order accurate against poles near
  // 1000 rad/s; over the run, V(T) − V(0) equals the integral of eq. (32) to trapezoid accuracy.
  EXPECT_LT(worst_rate_error, 5e-3 * rate_scale);
  EXPECT_NEAR(tr.v.back() - v0, integral, 1e-4 * v0);
  // The error part of V decays; the parameter part settles where Φ_d θ̃d = 0, not at zero.
  EXPECT_LT(tr.v.back(), 0.5 * v0);
  EXPECT_LT(tr.final_impedance_error, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Potentials, IdealCaseLyapunov,
                         ::testing::Values(control::Potential::kPd, control::Potential::kTanhPd),
                         [](const ::testing::TestParamInfo<control::Potential>& p) {
                           return p.param == control::Potential::kPd ? "Pd" : "TanhPd";
                         });

// The robust options off by default: the test above runs the paper's laws.
TEST(IdealCaseLyapunovOptions, TheTestAboveRunsThePaperLaws) {
  const Loop loop = ideal_loop(control::Potential::kPd);
  const auto& c = loop.controller().parameters();
  EXPECT_FALSE(c.robust.any());
  EXPECT_EQ(c.tanh_scale, 1.0);
}

// Projection onto a box that holds θd (Ioannou and Sun 1996, ch. 8) keeps the theorem: it only
// adds non-positive terms to V̇, and the clamp after a step moves θ̂ towards θd. The box holds θd
// and θ̂d(0) and is active: without it θ̂d1 passes 2.4, θ̂d3 rises to 0.176 (away from θd3 =
// 0.102) and θ̂d4 falls below 29.97 (away from θd4 = 38.5) within 4 s.
TEST(IdealCaseLyapunovOptions, VNeverIncreasesWithProjectionActive) {
  const Loop plain = ideal_loop(control::Potential::kPd);
  auto c = plain.controller().parameters();
  c.robust.dynamic.project = true;
  c.robust.dynamic.lower << 1.0, 0.05, 0.05, 29.97, 0.5;
  c.robust.dynamic.upper << 2.4, 0.2, 0.16, 40.0, 2.0;
  const Loop loop(plain.plant(), c, environment::FreeSpace{}, simulation::paper::test1_path());
  const double h = 1e-4;
  const Trajectory tr = run(loop, 4.0, h);
  ASSERT_GT(tr.min_loop_eigenvalue, 0.0);
  const double v0 = tr.v.front();
  EXPECT_LT(check_rate(tr, h).worst_increase, 1e-9 * v0);
  EXPECT_LT(tr.v.back(), 0.5 * v0);
  // The box is reached (the clamp holds the estimates on it), never left.
  EXPECT_EQ(tr.max_dynamic_estimate[0], 2.4);
  EXPECT_EQ(tr.max_dynamic_estimate[2], 0.16);
  EXPECT_EQ(tr.min_dynamic_estimate[3], 29.97);
  EXPECT_TRUE((tr.min_dynamic_estimate.array() >= c.robust.dynamic.lower.array()).all());
  EXPECT_TRUE((tr.max_dynamic_estimate.array() <= c.robust.dynamic.upper.array()).all());
}

// The Tanh(P)D potential with a scale s: V of (31) uses U_P = Σ K_P s² ln cosh(ξ̃/s), whose
// gradient is the ∇U_P of (19), so the theorem holds for every s.
TEST(IdealCaseLyapunovOptions, VNeverIncreasesWithAScaledTanhPotential) {
  const Loop plain = ideal_loop(control::Potential::kTanhPd);
  auto c = plain.controller().parameters();
  c.tanh_scale = 0.01;
  const Loop loop(plain.plant(), c, environment::FreeSpace{}, simulation::paper::test1_path());
  const double h = 1e-4;
  const Trajectory tr = run(loop, 4.0, h);
  ASSERT_GT(tr.min_loop_eigenvalue, 0.0);
  const double v0 = tr.v.front();
  const auto [worst_increase, worst_rate_error, rate_scale, integral] = check_rate(tr, h);
  EXPECT_LT(worst_increase, 1e-9 * v0);
  // Pointwise the central difference of V is coarser than with s = 1 m (U_P curves on the scale
  // of 1 cm; measured 0.9 % of the largest rate); over the run, V(T) − V(0) is the integral of
  // eq. (32) to trapezoid accuracy.
  EXPECT_LT(worst_rate_error, 2e-2 * rate_scale);
  EXPECT_NEAR(tr.v.back() - v0, integral, 1e-4 * v0);
  // The P force saturates at K_P s = 150 N: V falls more slowly than with the printed form.
  EXPECT_LT(tr.v.back(), 0.9 * v0);
}

TEST(Lyapunov, IsPositiveAwayFromTheEquilibriumAndZeroAtIt) {
  const Loop loop = ideal_loop(control::Potential::kPd);
  Loop::State s =
      loop.initial_state(simulation::paper::test1_initial_joints(), Arm::JointVector::Zero());
  Loop::State ds;
  Loop::Signals sig;
  loop.evaluate(0.0, s, ds, sig);
  EXPECT_GT(loop.lyapunov(s, sig), 0.0);
  // Start exactly on the path with matching velocity and exact estimates: V = 0.
  auto c = loop.controller().parameters();
  c.initial_dynamic_estimate = loop.plant().dynamic_parameters;
  const Loop exact(loop.plant(), c, environment::FreeSpace{},
                   path::SetPoint{Eigen::Vector2d{0.45, -0.45}});
  s = exact.initial_state(simulation::paper::test1_initial_joints(), Arm::JointVector::Zero());
  exact.evaluate(0.0, s, ds, sig);
  EXPECT_NEAR(exact.lyapunov(s, sig), 0.0, 1e-20);
}

}  // namespace
