// The robust adaptation options (control/robust_adaptation.hpp) at their edges, and the scale of
// the Tanh(P)D potential (control/potential.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "aic/control/robust_adaptation.hpp"
#include "aic/simulation/paper_tests.hpp"
#include "aic/simulation/rk4.hpp"
#include "aic/simulation/run.hpp"
#include "aic/simulation/sampled_loop.hpp"

namespace {

using namespace aic;
using Arm = model::Planar2R;
using Loop = simulation::ClosedLoop<Arm>;
using Controller = Loop::Controller;
using Layout = Controller::Layout;
using Vector1 = Eigen::Matrix<double, 1, 1>;

// ---- projection of the rate, one parameter at the edges of [l, u] = [-1, 2] ----

double projected(double estimate, double rate) {
  control::RobustLaw<1> law;
  law.project = true;
  law.lower << -1.0;
  law.upper << 2.0;
  Vector1 r;
  r << rate;
  control::robust_rate<1>(law, Vector1::Ones(), Vector1::Constant(estimate), Vector1::Zero(), r);
  return r[0];
}

TEST(Projection, RateIsThePaperLawStrictlyInsideAndZeroOnlyAtABoundPointingOut) {
  const double eps = 1e-12;
  // Strictly inside, either direction: unchanged.
  EXPECT_EQ(projected(0.5, 3.0), 3.0);
  EXPECT_EQ(projected(0.5, -3.0), -3.0);
  // Upper bound: just inside, on, just outside.
  EXPECT_EQ(projected(2.0 - eps, 3.0), 3.0);
  EXPECT_EQ(projected(2.0, 3.0), 0.0);
  EXPECT_EQ(projected(2.0 + eps, 3.0), 0.0);
  EXPECT_EQ(projected(2.0, -3.0), -3.0);  // pointing in: unchanged
  EXPECT_EQ(projected(2.0 + eps, -3.0), -3.0);
  // Lower bound: the same.
  EXPECT_EQ(projected(-1.0 + eps, -3.0), -3.0);
  EXPECT_EQ(projected(-1.0, -3.0), 0.0);
  EXPECT_EQ(projected(-1.0 - eps, -3.0), 0.0);
  EXPECT_EQ(projected(-1.0, 3.0), 3.0);
  EXPECT_EQ(projected(-1.0 - eps, 3.0), 3.0);
}

TEST(Projection, ClampPutsAnEstimateBackOnItsBoundAndKeepsNaN) {
  control::RobustLaw<3> law;
  law.project = true;
  law.lower << -1.0, -1.0, -1.0;
  law.upper << 2.0, 2.0, 2.0;
  Eigen::Vector3d e(2.0 + 1e-9, -1.0 - 1e-9, 1.5);
  control::clamp_estimate<3>(law, e);
  EXPECT_EQ(e, Eigen::Vector3d(2.0, -1.0, 1.5));
  e << std::numeric_limits<double>::quiet_NaN(), 2.0, -1.0;
  control::clamp_estimate<3>(law, e);
  EXPECT_TRUE(std::isnan(e[0]));
  EXPECT_EQ(e[1], 2.0);
  EXPECT_EQ(e[2], -1.0);
  law.project = false;
  e << 5.0, -5.0, 0.0;
  control::clamp_estimate<3>(law, e);
  EXPECT_EQ(e, Eigen::Vector3d(5.0, -5.0, 0.0));
}

// ---- the controller's rates with and without the options, at one state of Test 2 ----

struct Point {
  Controller::Measurement y;
  Controller::Reference ref;
  Controller::StateBlock s;
};

// A state of Test 2 away from its start (everything moving, in contact): 2 s of the paper's run,
// computed once.
Point compute_test2_point() {
  const Loop loop = simulation::paper::test2();
  Loop::State s = loop.initial_state(simulation::paper::test2_initial_joints(), {0, 0});
  simulation::Rk4<Loop::State> rk4;
  auto f = [&loop](double t, const Loop::State& x, Loop::State& dx) { loop.derivative(t, x, dx); };
  const double h = 5e-5;
  for (int k = 0; k < 40000; ++k) rk4.step(f, k * h, s, h);
  Loop::State ds;
  Loop::Signals sig;
  loop.evaluate(2.0, s, ds, sig);
  EXPECT_TRUE(sig.contact.inside);
  return {{sig.q, sig.qd, sig.x, sig.contact.force},
          Loop::reference(sig.desired),
          s.segment<Layout::kSize>(Loop::kController)};
}

const Point& test2_point() {
  static const Point point = compute_test2_point();
  return point;
}

struct Rates {
  Controller::StateBlock ds;
  Controller::Law law;
};

Rates rates_of(const control::ControllerParameters<Arm>& c, const Point& pt) {
  const Controller controller(c);
  Rates out;
  const Controller::StateView view(pt.s.data());
  controller.torque(pt.y, pt.ref, view, out.law);
  controller.rates(pt.y, view, out.law, out.law.filtered_acceleration,
                   Controller::RateView(out.ds.data()));
  return out;
}

Eigen::Matrix<double, 5, 1> dynamic_rate(const Rates& r) {
  return r.ds.segment<5>(Layout::kDynamicEstimate);
}
Eigen::Vector2d kinematic_rate(const Rates& r) {
  return r.ds.segment<2>(Layout::kKinematicEstimate);
}

TEST(RobustAdaptation, OffByDefault) {
  const control::ControllerParameters<Arm> c;
  EXPECT_FALSE(c.robust.any());
  EXPECT_EQ(c.tanh_scale, 1.0);
}

TEST(RobustAdaptation, ProjectionWithTheEstimateStrictlyInsideIsThePaperLawBitForBit) {
  const Point& pt = test2_point();
  const auto paper = simulation::paper::test2_controller();
  auto c = paper;
  c.robust.dynamic.project = c.robust.kinematic.project = true;
  const Eigen::Matrix<double, 5, 1> th_d = pt.s.segment<5>(Layout::kDynamicEstimate);
  const Eigen::Vector2d th_k = pt.s.segment<2>(Layout::kKinematicEstimate);
  c.robust.dynamic.lower = th_d.array() - 1e-9;
  c.robust.dynamic.upper = th_d.array() + 1e-9;
  c.robust.kinematic.lower = th_k.array() - 1e-12;
  c.robust.kinematic.upper = th_k.array() + 1e-12;
  const Rates a = rates_of(paper, pt), b = rates_of(c, pt);
  EXPECT_EQ(a.ds, b.ds);
  EXPECT_EQ(a.law.torque_base, b.law.torque_base);
  // The rates do move the estimate (the test is not vacuous).
  EXPECT_GT(dynamic_rate(a).cwiseAbs().minCoeff(), 0.0);
  EXPECT_GT(kinematic_rate(a).cwiseAbs().minCoeff(), 0.0);
}

TEST(RobustAdaptation, ProjectionOnABoundStopsOnlyTheComponentsPointingOut) {
  const Point& pt = test2_point();
  const auto paper = simulation::paper::test2_controller();
  const Rates a = rates_of(paper, pt);
  auto c = paper;
  c.robust.dynamic.project = c.robust.kinematic.project = true;
  const Eigen::Matrix<double, 5, 1> th_d = pt.s.segment<5>(Layout::kDynamicEstimate);
  const Eigen::Vector2d th_k = pt.s.segment<2>(Layout::kKinematicEstimate);
  // Every estimate on its bound on the side its rate points to: everything stops.
  c.robust.dynamic.lower = th_d.array() - 1.0;
  c.robust.dynamic.upper = th_d.array() + 1.0;
  c.robust.kinematic.lower = th_k.array() - 1.0;
  c.robust.kinematic.upper = th_k.array() + 1.0;
  for (int i = 0; i < 5; ++i) {
    (dynamic_rate(a)[i] > 0 ? c.robust.dynamic.upper : c.robust.dynamic.lower)[i] = th_d[i];
  }
  for (int i = 0; i < 2; ++i) {
    (kinematic_rate(a)[i] > 0 ? c.robust.kinematic.upper : c.robust.kinematic.lower)[i] = th_k[i];
  }
  const Rates out = rates_of(c, pt);
  EXPECT_TRUE(dynamic_rate(out).isZero(0.0));
  EXPECT_TRUE(kinematic_rate(out).isZero(0.0));
  // On the bounds on the other side: the rates point inside and stay the paper's.
  for (int i = 0; i < 5; ++i) {
    c.robust.dynamic.lower[i] = th_d[i] - 1.0;
    c.robust.dynamic.upper[i] = th_d[i] + 1.0;
    (dynamic_rate(a)[i] > 0 ? c.robust.dynamic.lower : c.robust.dynamic.upper)[i] = th_d[i];
  }
  for (int i = 0; i < 2; ++i) {
    c.robust.kinematic.lower[i] = th_k[i] - 1.0;
    c.robust.kinematic.upper[i] = th_k[i] + 1.0;
    (kinematic_rate(a)[i] > 0 ? c.robust.kinematic.lower : c.robust.kinematic.upper)[i] = th_k[i];
  }
  const Rates in = rates_of(c, pt);
  EXPECT_EQ(dynamic_rate(in), dynamic_rate(a));
  EXPECT_EQ(kinematic_rate(in), kinematic_rate(a));
}

TEST(RobustAdaptation, LeakageSubtractsSigmaGammaTimesTheDistanceFromTheInitialEstimate) {
  const Point& pt = test2_point();
  const auto paper = simulation::paper::test2_controller();
  auto c = paper;
  c.robust.dynamic.leakage = 0.02;
  c.robust.kinematic.leakage = 0.5;
  const Rates a = rates_of(paper, pt), b = rates_of(c, pt);
  const Eigen::Matrix<double, 5, 1> th_d = pt.s.segment<5>(Layout::kDynamicEstimate);
  const Eigen::Vector2d th_k = pt.s.segment<2>(Layout::kKinematicEstimate);
  const Eigen::Matrix<double, 5, 1> expected_d =
      dynamic_rate(a) -
      0.02 * paper.dynamic_adaptation_gain.cwiseProduct(th_d - paper.initial_dynamic_estimate);
  const Eigen::Vector2d expected_k =
      kinematic_rate(a) -
      0.5 * paper.kinematic_adaptation_gain.cwiseProduct(th_k - paper.initial_kinematic_estimate);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(dynamic_rate(b)[i], expected_d[i], 1e-12 * (1.0 + std::fabs(expected_d[i])));
  }
  EXPECT_TRUE(kinematic_rate(b).isApprox(expected_k, 1e-12));
  EXPECT_GT((dynamic_rate(b) - dynamic_rate(a)).cwiseAbs().minCoeff(), 0.0);
  // At θ̂ = θ̂0 the leakage has nothing to pull.
  Point at_start = pt;
  at_start.s.segment<5>(Layout::kDynamicEstimate) = paper.initial_dynamic_estimate;
  EXPECT_EQ(dynamic_rate(rates_of(c, at_start)), dynamic_rate(rates_of(paper, at_start)));
}

TEST(RobustAdaptation, DeadZoneStopsTheErrorDrivenTermsJustInsideAndIsThePaperLawJustOutside) {
  const Point& pt = test2_point();
  const auto paper = simulation::paper::test2_controller();
  const Rates a = rates_of(paper, pt);
  const double e = (a.law.impedance_error + a.law.impedance_error_rate).norm();
  ASSERT_GT(e, 0.0);
  auto c = paper;
  // Just outside the zone (‖ξ̃ + ζ̂‖ slightly above d_0): the paper's law, bit for bit.
  c.robust.dead_zone = e * (1.0 - 1e-9);
  const Rates outside = rates_of(c, pt);
  EXPECT_TRUE(outside.law.adapting);
  EXPECT_EQ(outside.ds, a.ds);
  // On and just inside: (17) stops; (18) keeps only its prediction-error term.
  const Controller::StateView view(pt.s.data());
  const Eigen::Map<const Controller::RegressorFilter> w_k(pt.s.data() + Layout::kRegressorFilter);
  const Eigen::Vector2d th_k = pt.s.segment<2>(Layout::kKinematicEstimate);
  const Eigen::Vector2d z =
      Controller(paper).kinematic_filter().rate(pt.y.x, pt.s.segment<2>(Layout::kPositionLowPass));
  const Eigen::Vector2d prediction_only = paper.kinematic_adaptation_gain.cwiseProduct(
      -(w_k.transpose() * paper.kinematic_filter_weight.cwiseProduct(w_k * th_k - z)));
  for (double d0 : {e, e * (1.0 + 1e-9)}) {
    c.robust.dead_zone = d0;
    const Rates inside = rates_of(c, pt);
    EXPECT_FALSE(inside.law.adapting);
    EXPECT_TRUE(dynamic_rate(inside).isZero(0.0));
    EXPECT_TRUE(kinematic_rate(inside).isApprox(prediction_only, 1e-12));
    // Only the adaptation changes: the torque and the filters are those of the paper's law.
    EXPECT_EQ(inside.law.torque_base, a.law.torque_base);
    EXPECT_EQ(inside.ds.segment<Layout::kSize - Layout::kImpedanceOffset>(Layout::kImpedanceOffset),
              a.ds.segment<Layout::kSize - Layout::kImpedanceOffset>(Layout::kImpedanceOffset));
  }
  // In contact the ε-driven term Φ_eᵀ M_d ε of (18) is not zero: the dead zone changes θ̂̇k.
  EXPECT_GT((prediction_only - kinematic_rate(a)).norm(), 1e-3 * kinematic_rate(a).norm());
}

// ---- projection along runs: every estimate stays inside its bounds ----

control::ControllerParameters<Arm> bounded_test2() {
  auto c = simulation::paper::test2_controller();
  c.robust.dynamic.project = c.robust.kinematic.project = true;
  // Tight bounds around θ̂(0) that the paper's law leaves within the first 0.1 s.
  c.robust.dynamic.lower << 1.0, 0.05, 0.05, 20.0, 0.5;
  c.robust.dynamic.upper << 4.0, 0.25, 0.3, 40.0, 2.0;
  c.robust.kinematic.lower << 0.4, 0.4;
  c.robust.kinematic.upper << 0.55, 0.62;
  return c;
}

struct BoundsObserver {
  const control::ControllerParameters<Arm>* c;
  int samples = 0, outside = 0, on_bound = 0;
  void sample(const Loop::State& s, const Loop::Signals&) {
    ++samples;
    const auto th_d = s.segment<5>(Loop::kController + Layout::kDynamicEstimate);
    const auto th_k = s.segment<2>(Loop::kController + Layout::kKinematicEstimate);
    for (int i = 0; i < 5; ++i) {
      outside += th_d[i] < c->robust.dynamic.lower[i] || th_d[i] > c->robust.dynamic.upper[i];
      on_bound += th_d[i] == c->robust.dynamic.lower[i] || th_d[i] == c->robust.dynamic.upper[i];
    }
    for (int i = 0; i < 2; ++i) {
      outside += th_k[i] < c->robust.kinematic.lower[i] || th_k[i] > c->robust.kinematic.upper[i];
    }
  }
  void progress(double) {}
};

TEST(RobustAdaptation, ProjectionKeepsEveryEstimateInsideItsBoundsInTheContinuousLoop) {
  const auto c = bounded_test2();
  const Loop loop(simulation::paper::plant(), c, simulation::paper::test2_ring(),
                  simulation::paper::test2_path());
  BoundsObserver obs{&c};
  simulation::RunOptions opt;
  opt.duration = 1.0;
  opt.time_step = 5e-5;
  const auto result = simulation::simulate(
      loop, loop.initial_state(simulation::paper::test2_initial_joints(), {0, 0}), opt, obs);
  EXPECT_EQ(result.status, simulation::RunStatus::kCompleted) << result.message;
  EXPECT_EQ(obs.samples, 20001);
  EXPECT_EQ(obs.outside, 0);
  EXPECT_GT(obs.on_bound, 1000);  // the bounds are active: the test is not vacuous
}

TEST(RobustAdaptation, ProjectionKeepsEveryEstimateInsideItsBoundsInTheSampledLoop) {
  const auto c = bounded_test2();
  const Loop parts(simulation::paper::plant(), c, simulation::paper::test2_ring(),
                   simulation::paper::test2_path());
  simulation::SampledLoop<Arm> loop(parts, 5e-5, 5, 0);  // 4 kHz
  BoundsObserver obs{&c};
  simulation::RunOptions opt;
  opt.duration = 1.0;
  opt.time_step = 5e-5;
  const auto result = simulation::simulate(
      loop, loop.initial_state(simulation::paper::test2_initial_joints(), {0, 0}), opt, obs);
  EXPECT_EQ(result.status, simulation::RunStatus::kCompleted) << result.message;
  EXPECT_EQ(obs.outside, 0);
  EXPECT_GT(obs.on_bound, 1000);
  // Without the clamp, forward Euler steps past the bounds: the same run without projection
  // leaves the box.
  auto free = c;
  free.robust.dynamic.project = free.robust.kinematic.project = false;
  const Loop free_parts(simulation::paper::plant(), free, simulation::paper::test2_ring(),
                        simulation::paper::test2_path());
  simulation::SampledLoop<Arm> free_loop(free_parts, 5e-5, 5, 0);
  BoundsObserver free_obs{&c};
  (void)simulation::simulate(
      free_loop, free_loop.initial_state(simulation::paper::test2_initial_joints(), {0, 0}), opt,
      free_obs);
  EXPECT_GT(free_obs.outside, 1000);
}

// ---- σ-modification on a noisy sampled run: bounded where the paper's law drifts ----

// Test 2 at 4 kHz with the realistic sensors of configs/digital/ (20-bit encoder differenced,
// force noise 0.06 N and resolution 1/16 N), 16 s: the largest distance of θ̂d from θ̂d(0) over
// the second half, per parameter.
Eigen::Matrix<double, 5, 1> noisy_test2_distance_from_prior(double leakage) {
  auto c = simulation::paper::test2_controller();
  c.robust.dynamic.leakage = leakage;
  const Loop parts(simulation::paper::plant(), c, simulation::paper::test2_ring(),
                   simulation::paper::test2_path());
  simulation::SensorParameters<Arm> sensors;
  sensors.encoder_counts = 1 << 20;
  sensors.velocity_by_difference = true;
  sensors.force_noise << 0.06, 0.06;
  sensors.force_resolution = 0.0625;
  simulation::SampledLoop<Arm> loop(parts, 5e-5, 5, 0, sensors);
  struct Observer {
    Eigen::Matrix<double, 5, 1> prior, distance = Eigen::Matrix<double, 5, 1>::Zero();
    void sample(const Loop::State& s, const Loop::Signals& sig) {
      if (sig.time < 8.0) return;
      const auto th_d = s.segment<5>(Loop::kController + Layout::kDynamicEstimate);
      distance = distance.cwiseMax((th_d - prior).cwiseAbs());
    }
    void progress(double) {}
  } obs{c.initial_dynamic_estimate};
  simulation::RunOptions opt;
  opt.duration = 16.0;
  opt.time_step = 5e-5;
  opt.decimation = 20;
  const auto result = simulation::simulate(
      loop, loop.initial_state(simulation::paper::test2_initial_joints(), {0, 0}), opt, obs);
  EXPECT_EQ(result.status, simulation::RunStatus::kCompleted) << result.message;
  return obs.distance;
}

TEST(RobustAdaptation, LeakageKeepsTheDynamicEstimateNearItsPriorWhereThePaperLawDrifts) {
  const auto paper = noisy_test2_distance_from_prior(0.0);
  const auto leaky = noisy_test2_distance_from_prior(0.05);
  // The pass criterion: every θ̂d,i within 5 of θ̂d(0) over 8-16 s. The paper's law fails it
  // (θ̂d1 wanders about −100 after its transient, θ̂d3 drifts down steadily).
  RecordProperty("leakage_max_distance", std::to_string(leaky.maxCoeff()));
  RecordProperty("paper_max_distance", std::to_string(paper.maxCoeff()));
  EXPECT_LT(leaky.maxCoeff(), 5.0) << leaky.transpose();
  EXPECT_GT(paper.maxCoeff(), 5.0) << paper.transpose();
}

// ---- the Tanh(P)D potential's scale ----

TEST(TanhPotential, GradientIsTheFiniteDifferenceOfThePotentialForEveryScale) {
  const Eigen::Vector2d kp(15000.0, 9000.0);
  for (double s : {0.003, 0.01, 0.1, 1.0, 10.0}) {
    for (const Eigen::Vector2d& xi : {Eigen::Vector2d(0.004, -0.02), Eigen::Vector2d(-0.3, 0.07)}) {
      const Eigen::Vector2d g =
          control::potential_gradient<2>(control::Potential::kTanhPd, kp, xi, s);
      for (int i = 0; i < 2; ++i) {
        const double d = 1e-6 * s;
        Eigen::Vector2d a = xi, b = xi;
        a[i] += d;
        b[i] -= d;
        const double fd = (control::potential_value<2>(control::Potential::kTanhPd, kp, a, s) -
                           control::potential_value<2>(control::Potential::kTanhPd, kp, b, s)) /
                          (2.0 * d);
        EXPECT_NEAR(g[i], fd, 1e-6 * kp[i] * s) << "s = " << s << ", i = " << i;
      }
      EXPECT_GE(control::potential_value<2>(control::Potential::kTanhPd, kp, xi, s), 0.0);
      EXPECT_LE(g.cwiseAbs().maxCoeff(), kp.maxCoeff() * s);  // saturates at K_P s
    }
  }
}

TEST(TanhPotential, LargeScaleTendsToPdAndUnitScaleIsThePrintedFormBitForBit) {
  const Eigen::Vector2d kp(15000.0, 15000.0);
  const Eigen::Vector2d xi(0.03, -0.11);
  const Eigen::Vector2d pd = control::potential_gradient<2>(control::Potential::kPd, kp, xi);
  const double pd_value = control::potential_value<2>(control::Potential::kPd, kp, xi);
  double previous = std::numeric_limits<double>::infinity();
  for (double s : {1.0, 10.0, 100.0, 1000.0}) {
    const Eigen::Vector2d g =
        control::potential_gradient<2>(control::Potential::kTanhPd, kp, xi, s);
    const double err = (g - pd).norm() / pd.norm();
    EXPECT_LT(err, previous);
    previous = err;
    // tanh(y) = y − y³/3 + ...: the relative gap is about (ξ̃/s)²/3.
    EXPECT_LT(err, 0.5 * (0.11 / s) * (0.11 / s));
    // U_P too, up to s = 100 m: beyond, the rounding of ln cosh near 0 (K_P s² ε) exceeds the gap.
    if (s <= 100.0) {
      const double u = control::potential_value<2>(control::Potential::kTanhPd, kp, xi, s);
      EXPECT_NEAR(u, pd_value, 0.5 * (0.11 / s) * (0.11 / s) * pd_value);
    }
  }
  EXPECT_LT(previous, 1e-8);
  // s = 1 m: K_P tanh(ξ̃) and Σ K_P ln cosh(ξ̃) exactly as printed.
  const Eigen::Vector2d g1 =
      control::potential_gradient<2>(control::Potential::kTanhPd, kp, xi, 1.0);
  for (int i = 0; i < 2; ++i) EXPECT_EQ(g1[i], kp[i] * std::tanh(xi[i]));
  EXPECT_EQ(control::potential_value<2>(control::Potential::kTanhPd, kp, xi, 1.0),
            kp[0] * control::log_cosh(xi[0]) + kp[1] * control::log_cosh(xi[1]));
}

}  // namespace
