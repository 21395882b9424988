#pragma once
// The machinery of the stability tests (lyapunov_test.cpp, closed_loop_3d_test.cpp): a run of a
// continuous closed loop with RK4 that records V of eq. (31), the right-hand side of eq. (32)
// and the smallest eigenvalue of M − M̂ + M̂0 (the exact-acceleration loop's matrix), and the
// checks of V's rate against eq. (32).
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <vector>

#include "aic/simulation/closed_loop.hpp"
#include "aic/simulation/rk4.hpp"

namespace aic::test_support {

template <class Loop>
struct Trajectory {
  using Arm = typename Loop::ArmModel;
  std::vector<double> v, claimed;
  double min_loop_eigenvalue = 1e300;
  double final_impedance_error = 0.0;
  typename Arm::DynamicParameters min_dynamic_estimate, max_dynamic_estimate;
  typename Arm::KinematicParameters final_kinematic_estimate;
  typename Arm::DynamicParameters final_dynamic_estimate;
  typename Loop::Signals last;  // the signals at the end of the run
};

// Nothing to watch: the default of run_recording_lyapunov's `watch`.
struct NoWatch {
  template <class Signals>
  void operator()(const Signals& /*sig*/) const {}
};

// `watch(sig)` sees the signals of every step's start.
template <class Loop, class Watch = NoWatch>
Trajectory<Loop> run_recording_lyapunov(const Loop& loop, const typename Loop::JointVector& q0,
                                        double duration, double h, Watch watch = {}) {
  using Arm = typename Loop::ArmModel;
  using State = typename Loop::State;
  Trajectory<Loop> out;
  const int p = loop.arm().dynamic_parameter_count();
  out.min_dynamic_estimate = Arm::DynamicParameters::Constant(p, 1e300);
  out.max_dynamic_estimate = Arm::DynamicParameters::Constant(p, -1e300);
  State s = loop.initial_state(q0, Loop::JointVector::Zero());
  simulation::Rk4<State> rk4;
  State ds;
  typename Loop::Signals sig;
  auto f = [&loop](double t, const State& y, State& dy) { loop.derivative(t, y, dy); };
  const int steps = static_cast<int>(std::lround(duration / h));
  for (int k = 0; k <= steps; ++k) {
    const double t = k * h;
    loop.evaluate(t, s, ds, sig);
    watch(sig);
    out.v.push_back(loop.lyapunov(s, sig));
    out.claimed.push_back(loop.lyapunov_rate_claimed(s, sig));
    const auto cfg = loop.plant().arm.configure(sig.q);
    const typename Arm::JointMatrix m =
        loop.physical_plant().inertia(cfg) - sig.law.acceleration_gain;
    out.min_loop_eigenvalue = std::min(
        out.min_loop_eigenvalue,
        Eigen::SelfAdjointEigenSolver<typename Arm::JointMatrix>(m).eigenvalues().minCoeff());
    if (k < steps) {
      rk4.step_from(f, t, s, h, ds);
      loop.after_step(s);  // the projection's clamp; nothing with the robust options off
    }
    const auto block = s.template segment<Loop::ControllerLayout::kSize>(Loop::kController);
    const typename Arm::DynamicParameters th = loop.controller().dynamic_estimate(block);
    out.min_dynamic_estimate = out.min_dynamic_estimate.cwiseMin(th);
    out.max_dynamic_estimate = out.max_dynamic_estimate.cwiseMax(th);
    if (k == steps) {
      out.final_kinematic_estimate = loop.controller().kinematic_estimate(block);
      out.final_dynamic_estimate = th;
    }
  }
  out.final_impedance_error = sig.law.impedance_error.norm();
  out.last = sig;
  return out;
}

// V along a trajectory against eq. (32): the largest one-step rise of V, the largest gap between
// a central difference of V and the claimed rate (and that rate's largest magnitude), and the
// trapezoid integral of the claimed rate over the run.
struct RateCheck {
  double worst_increase = 0.0, worst_rate_error = 0.0, rate_scale = 0.0, integral = 0.0;
};

template <class Loop>
RateCheck check_rate(const Trajectory<Loop>& tr, double h) {
  RateCheck c;
  for (std::size_t k = 0; k + 1 < tr.v.size(); ++k) {
    c.worst_increase = std::max(c.worst_increase, tr.v[k + 1] - tr.v[k]);
    c.integral += 0.5 * h * (tr.claimed[k] + tr.claimed[k + 1]);
  }
  for (std::size_t k = 1; k + 1 < tr.v.size(); ++k) {
    const double numeric = (tr.v[k + 1] - tr.v[k - 1]) / (2 * h);
    c.worst_rate_error = std::max(c.worst_rate_error, std::fabs(numeric - tr.claimed[k]));
    c.rate_scale = std::max(c.rate_scale, std::fabs(tr.claimed[k]));
  }
  return c;
}

}  // namespace aic::test_support
