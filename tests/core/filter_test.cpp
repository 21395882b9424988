// Each filter of the controller against its transfer function: the controller block is
// integrated on its own, with measurements given as functions of time.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <functional>

#include "aic/control/adaptive_impedance.hpp"
#include "aic/model/planar2r.hpp"
#include "aic/simulation/rk4.hpp"

namespace {

using Arm = aic::model::Planar2R;
using Controller = aic::control::AdaptiveImpedanceController<Arm>;
using L = Controller::Layout;
using Block = Controller::StateBlock;

Controller::Parameters parameters() {
  Controller::Parameters p;
  p.proportional_gain << 100, 100;
  p.derivative_gain << 20, 20;
  p.impedance_inertia << 2, 2;
  p.impedance_damping << 50, 50;
  p.impedance_stiffness << 150, 150;
  p.kinematic_filter_cutoff = 10.0;
  p.acceleration_filter_time_constant = 1.0 / 60.0;
  p.initial_kinematic_estimate << 0.45, 0.45;
  p.initial_dynamic_estimate << 2.351, 0.084, 0.102, 38.465, 1.825;
  // Zero adaptation gains: the estimates stay put while the filters are tested.
  return p;
}

// The desired path holds still at the measured position: only the filters move.
Controller::Reference at_rest(const Controller::Measurement& m) {
  return {m.x, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
}

// Integrates the controller block from `s` over [0, duration] with the measurement y(t).
Block integrate(const Controller& c, Block s,
                const std::function<Controller::Measurement(double)>& y, double duration,
                double h = 1e-4) {
  aic::simulation::Rk4<Block> rk4;
  auto f = [&](double t, const Block& x, Block& dx) {
    const auto m = y(t);
    Controller::Law law;
    c.torque(m, at_rest(m), Controller::StateView(x.data()), law);
    c.rates(m, Controller::StateView(x.data()), law, law.filtered_acceleration,
            Controller::RateView(dx.data()));
  };
  const int steps = static_cast<int>(std::lround(duration / h));
  for (int k = 0; k < steps; ++k) rk4.step(f, k * h, s, h);
  return s;
}

Controller::Measurement still(const Eigen::Vector2d& force) {
  Controller::Measurement m;
  m.q << 0.3, -1.2;
  m.qd.setZero();
  m.x << 0.4, -0.5;
  m.contact_force = force;
  return m;
}

TEST(ImpedanceFilter, StepResponseMatchesTheOverdampedSecondOrderClosedForm) {
  const Controller c(parameters());
  const Eigen::Vector2d force{3.0, -1.5};
  const Block s0 = c.initial_state(still(force).x, Eigen::Vector2d::Zero());
  // F(s) = 1/(M_d s² + B_d s + K_d) with M=2, B=50, K=150: real poles.
  const double M = 2, B = 50, K = 150;
  const double disc = std::sqrt(B * B - 4 * M * K);
  const double p1 = (-B + disc) / (2 * M), p2 = (-B - disc) / (2 * M);
  for (double t : {0.01, 0.05, 0.2, 1.0}) {
    const Block s = integrate(
        c, s0, [&](double) { return still(force); }, t);
    const double unit = (1.0 + (p2 * std::exp(p1 * t) - p1 * std::exp(p2 * t)) / (p1 - p2)) / K;
    const double unit_rate = (p1 * p2 * (std::exp(p1 * t) - std::exp(p2 * t)) / (p1 - p2)) / K;
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(s[L::kImpedanceOffset + i], force[i] * unit, 1e-10) << "t = " << t;
      EXPECT_NEAR(s[L::kImpedanceOffsetRate + i], force[i] * unit_rate, 1e-9) << "t = " << t;
    }
  }
}

// The two forms of eq. (11) that impedance_filter.hpp gives, the acceleration the continuous
// controller integrates and each axis's state-space form that the sampled controller
// discretizes, are the same equation: A [x_fe; ẋ_fe] + b f_e = [ẋ_fe; ẍ_fe], with B_d, K_d zero
// (Test 1, free space), at Test 2's values and per axis apart.
TEST(ImpedanceFilter, StateSpaceFormOfEachAxisIsTheAccelerationOfTheFilter) {
  using Filter = aic::control::ImpedanceFilter<2>;
  const Eigen::Vector2d offset{0.012, -0.003}, rate{-0.2, 0.05}, force{3.0, -1.5};
  for (const auto& [inertia, damping, stiffness] :
       {std::array{Eigen::Vector2d{2.0, 2.0}, Eigen::Vector2d{0.0, 0.0}, Eigen::Vector2d{0.0, 0.0}},
        std::array{Eigen::Vector2d{2.0, 2.0}, Eigen::Vector2d{50.0, 50.0},
                   Eigen::Vector2d{150.0, 150.0}},
        std::array{Eigen::Vector2d{1.5, 3.0}, Eigen::Vector2d{20.0, 70.0},
                   Eigen::Vector2d{90.0, 400.0}}}) {
    const Filter filter(inertia, damping, stiffness);
    const Eigen::Vector2d acceleration = filter.acceleration(force, offset, rate);
    for (int i = 0; i < 2; ++i) {
      const Filter::Axis axis = filter.axis(i);
      const Eigen::Vector2d d = axis.a * Eigen::Vector2d{offset[i], rate[i]} + axis.b * force[i];
      EXPECT_EQ(d[0], rate[i]) << "axis " << i;
      EXPECT_NEAR(d[1], acceleration[i], 1e-12 * std::abs(acceleration[i])) << "axis " << i;
      EXPECT_EQ(axis.a(0, 0), 0.0);
      EXPECT_EQ(axis.a(0, 1), 1.0);
      EXPECT_EQ(axis.b[0], 0.0);
    }
    EXPECT_EQ(filter.inverse_inertia(), Eigen::Vector2d(inertia.cwiseInverse()));
  }
}

TEST(FilteredKinematics, ZIsTheFirstOrderFilteredTaskVelocityForARamp) {
  // x(t) = x0 + v t  ⇒  z = λ s/(λ+s) x = v (1 − e^{−λ t}) with z(0) = 0.
  const Controller c(parameters());
  const Eigen::Vector2d x0{0.4, -0.5}, v{0.3, -0.2};
  auto y = [&](double t) {
    auto m = still(Eigen::Vector2d::Zero());
    m.x = x0 + v * t;
    return m;
  };
  const Block s0 = c.initial_state(x0, Eigen::Vector2d::Zero());
  const double lambda = 10.0;
  for (double t : {0.05, 0.3, 1.0}) {
    const Block s = integrate(c, s0, y, t);
    const Eigen::Vector2d z = lambda * (y(t).x - s.segment<2>(L::kPositionLowPass));
    EXPECT_LT((z - v * (1 - std::exp(-lambda * t))).norm(), 1e-10) << "t = " << t;
  }
}

TEST(FilteredKinematics, RegressorFilterIsTheFirstOrderFilteredYk) {
  // Constant Y_k(q, q̇) input: W_k(t) = Y_k (1 − e^{−λ t}).
  const Controller c(parameters());
  auto y = [](double) {
    auto m = still(Eigen::Vector2d::Zero());
    m.qd << 0.7, -0.4;
    return m;
  };
  const Block s0 = c.initial_state(y(0).x, y(0).qd);
  const auto yk = Arm{}.kinematic_regressor(Arm{}.configure(y(0).q), y(0).qd);
  for (double t : {0.05, 0.5}) {
    const Block s = integrate(c, s0, y, t);
    const Eigen::Map<const Eigen::Matrix2d> w(s.data() + L::kRegressorFilter);
    EXPECT_LT((w - yk * (1 - std::exp(-10.0 * t))).norm(), 1e-10) << "t = " << t;
  }
}

TEST(AccelerationFilter, AlphaIsTheFilteredDerivativeOfAVelocityRamp) {
  // q̇(t) = a t  ⇒  α = s/(λ_a s + 1) q̇ = a (1 − e^{−t/λ_a}), α(0) = 0.
  const Controller c(parameters());
  const Eigen::Vector2d a{2.0, -3.0};
  auto y = [&](double t) {
    auto m = still(Eigen::Vector2d::Zero());
    m.qd = a * t;
    return m;
  };
  const Block s0 = c.initial_state(y(0).x, y(0).qd);
  const double tau = 1.0 / 60.0;
  for (double t : {0.005, 0.02, 0.1}) {
    const Block s = integrate(c, s0, y, t);
    Controller::Law law;
    c.torque(y(t), at_rest(y(t)), Controller::StateView(s.data()), law);
    EXPECT_LT((law.filtered_acceleration - a * (1 - std::exp(-t / tau))).norm(), 1e-8)
        << "t = " << t;
  }
}

}  // namespace
