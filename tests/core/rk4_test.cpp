#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>

#include "aic/simulation/rk4.hpp"

namespace {

using State = Eigen::Matrix<double, 2, 1>;

// Damped oscillator y'' + 2ζω y' + ω² y = 0 with a closed-form solution.
constexpr double kOmega = 3.0, kZeta = 0.1;
State exact(double t) {
  const double wd = kOmega * std::sqrt(1 - kZeta * kZeta);
  const double a = kZeta * kOmega;
  // y(0) = 1, y'(0) = 0.
  const double y = std::exp(-a * t) * (std::cos(wd * t) + a / wd * std::sin(wd * t));
  const double yd = -std::exp(-a * t) * (kOmega * kOmega / wd) * std::sin(wd * t);
  return {y, yd};
}

double final_error(double h, double duration) {
  aic::simulation::Rk4<State> rk4;
  State y{1.0, 0.0};
  auto f = [](double, const State& s, State& ds) {
    ds << s[1], -2 * kZeta * kOmega * s[1] - kOmega * kOmega * s[0];
  };
  const int steps = static_cast<int>(std::lround(duration / h));
  for (int k = 0; k < steps; ++k) rk4.step(f, k * h, y, h);
  return (y - exact(duration)).norm();
}

TEST(Rk4, ShowsFourthOrderConvergenceOnADampedOscillator) {
  const double e1 = final_error(0.02, 5.0);
  const double e2 = final_error(0.01, 5.0);
  const double e3 = final_error(0.005, 5.0);
  const double order12 = std::log2(e1 / e2);
  const double order23 = std::log2(e2 / e3);
  EXPECT_NEAR(order12, 4.0, 0.15);
  EXPECT_NEAR(order23, 4.0, 0.15);
  EXPECT_LT(e3, 1e-8);
}

TEST(Rk4, IntegratesATimeDependentRightHandSideExactlyForCubics) {
  // y' = 4 t³ has y = t⁴; RK4 is exact for polynomials of degree ≤ 3 in the integrand.
  aic::simulation::Rk4<Eigen::Matrix<double, 1, 1>> rk4;
  Eigen::Matrix<double, 1, 1> y = Eigen::Matrix<double, 1, 1>::Zero();
  auto f = [](double t, const auto&, auto& dy) { dy[0] = 4 * t * t * t; };
  const double h = 0.1;
  for (int k = 0; k < 10; ++k) rk4.step(f, k * h, y, h);
  // Simpson's rule integrates t³ exactly.
  EXPECT_NEAR(y[0], 1.0, 1e-13);
}

}  // namespace
