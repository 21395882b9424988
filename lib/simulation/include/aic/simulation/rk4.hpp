#pragma once
// Classic fixed-step fourth-order Runge-Kutta for fixed-size Eigen states. The workspace is
// owned by the integrator, so a step allocates nothing.

#include <utility>

#include <Eigen/Core>

namespace aic::simulation {

template <class State>
class Rk4 {
 public:
  // Advances y from t to t + h given k1 = f(t, y) (already evaluated by the caller, who may
  // want the signals of that evaluation). f(t, y, dy) writes dy = f(t, y).
  template <class F>
  void step_from(F&& f, double t, State& y, double h, const State& k1) {
    // The state's scalar: double, or the lanes of points in lockstep (model/scalar.hpp), each
    // lane stepped as the point alone.
    using Scalar = typename State::Scalar;
    const double half = 0.5 * h;
    const Scalar half_s(half), h_s(h), two(2.0);
    tmp_ = y + half_s * k1;
    f(t + half, tmp_, k2_);
    tmp_ = y + half_s * k2_;
    f(t + half, tmp_, k3_);
    tmp_ = y + h_s * k3_;
    f(t + h, tmp_, k4_);
    y += Scalar(h / 6.0) * (k1 + two * k2_ + two * k3_ + k4_);
  }

  template <class F>
  void step(F&& f, double t, State& y, double h) {
    f(t, y, k1_);
    step_from(std::forward<F>(f), t, y, h, k1_);
  }

 private:
  State k1_, k2_, k3_, k4_, tmp_;
};

}  // namespace aic::simulation
