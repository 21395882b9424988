#pragma once
// Scalar metrics of a run, accumulated at every integration step (so they do not depend on the
// output decimation). Names, units and meanings are those of docs/hdf5-format.md.

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "aic/simulation/closed_loop.hpp"

namespace aic::simulation {

struct Metric {
  std::string name;
  std::vector<double> values;
  bool scalar = true;
  std::string units;
  std::string description;
};

template <model::ArmModel Arm>
class SummaryAccumulator {
 public:
  using Loop = ClosedLoop<Arm>;
  static constexpr int r = Arm::kKinematicParameters;
  static constexpr int p = Arm::kDynamicParameters;

  // `duration` is the run's planned end time: the last quarter starts at 0.75 · duration.
  explicit SummaryAccumulator(double duration) : last_quarter_start_(0.75 * duration) {}

  // Account for the step [t, t + h] with the signals at its start (left Riemann sum).
  void add_step(const typename Loop::Signals& sig, double h) {
    const double xi2 = sig.law.impedance_error.squaredNorm();
    const double xt2 = (sig.desired.position - sig.x).squaredNorm();
    time_ += h;
    xi_sq_ += xi2 * h;
    xt_sq_ += xt2 * h;
    if (sig.time >= last_quarter_start_) {
      quarter_time_ += h;
      xi_sq_quarter_ += xi2 * h;
      xt_sq_quarter_ += xt2 * h;
      max_xi_quarter_ = std::fmax(max_xi_quarter_, std::sqrt(xi2));
    }
    const double f = sig.contact.force.norm();
    if (sig.contact.in_contact) {
      contact_time_ += h;
      touched_ = true;
    }
    if (touched_) {
      max_force_ = std::fmax(max_force_, f);
      min_force_ = std::fmin(min_force_, f);
    }
    if (sig.saturated) saturated_time_ += h;
  }

  std::vector<Metric> metrics(const typename Loop::State& final_state, const Loop& loop,
                              double final_time, double steps, double wall_time) const {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    auto rms = [](double integral, double span) {
      return span > 0 ? std::sqrt(integral / span) : nan;
    };
    const auto c = Loop::kController;
    using L = typename Loop::ControllerLayout;
    const Eigen::Matrix<double, r, 1> th_k =
        final_state.template segment<r>(c + L::kKinematicEstimate);
    const Eigen::Matrix<double, p, 1> th_d =
        final_state.template segment<p>(c + L::kDynamicEstimate);
    const Eigen::Matrix<double, r, 1> err_k = (th_k - loop.plant().kinematic_parameters).cwiseAbs();
    auto vec = [](const auto& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
    std::vector<Metric> out;
    out.push_back({"rms_impedance_error",
                   {rms(xi_sq_, time_)},
                   true,
                   "m",
                   "sqrt(mean |xi|^2) over the whole run"});
    out.push_back({"rms_impedance_error_last_quarter",
                   {rms(xi_sq_quarter_, quarter_time_)},
                   true,
                   "m",
                   "sqrt(mean |xi|^2) over the last quarter of the run"});
    out.push_back({"rms_tracking_error",
                   {rms(xt_sq_, time_)},
                   true,
                   "m",
                   "sqrt(mean |x_d - x|^2) over the whole run"});
    out.push_back({"rms_tracking_error_last_quarter",
                   {rms(xt_sq_quarter_, quarter_time_)},
                   true,
                   "m",
                   "sqrt(mean |x_d - x|^2) over the last quarter"});
    out.push_back({"max_impedance_error_last_quarter",
                   {quarter_time_ > 0 ? max_xi_quarter_ : nan},
                   true,
                   "m",
                   "max |xi| over the last quarter"});
    out.push_back({"final_kinematic_estimate", vec(th_k), false, "m",
                   "kinematic estimate theta_k_hat at the end"});
    out.push_back({"final_dynamic_estimate", vec(th_d), false, "mixed",
                   "dynamic estimate theta_d_hat at the end"});
    out.push_back({"kinematic_estimate_error", vec(err_k), false, "m",
                   "abs(theta_k_hat - theta_k) at the end"});
    out.push_back({"kinematic_estimate_error_norm",
                   {err_k.norm()},
                   true,
                   "m",
                   "|theta_k_hat - theta_k| at the end"});
    out.push_back({"max_contact_force",
                   {touched_ ? max_force_ : nan},
                   true,
                   "N",
                   "max |f_e| after first contact"});
    out.push_back({"min_contact_force",
                   {touched_ ? min_force_ : nan},
                   true,
                   "N",
                   "min |f_e| after first contact"});
    out.push_back({"contact_fraction",
                   {time_ > 0 ? contact_time_ / time_ : nan},
                   true,
                   "1",
                   "fraction of the run's time in contact"});
    out.push_back({"saturation_fraction",
                   {time_ > 0 ? saturated_time_ / time_ : nan},
                   true,
                   "1",
                   "fraction of the run's time with a torque saturated"});
    out.push_back({"final_time", {final_time}, true, "s", "simulated time reached"});
    out.push_back({"steps", {steps}, true, "1", "RK4 steps taken"});
    out.push_back({"wall_time", {wall_time}, true, "s", "wall-clock time of the run"});
    out.push_back({"steps_per_second",
                   {wall_time > 0 ? steps / wall_time : nan},
                   true,
                   "1/s",
                   "RK4 steps per wall-clock second"});
    return out;
  }

 private:
  double last_quarter_start_;
  double time_ = 0, xi_sq_ = 0, xt_sq_ = 0;
  double quarter_time_ = 0, xi_sq_quarter_ = 0, xt_sq_quarter_ = 0, max_xi_quarter_ = 0;
  double contact_time_ = 0, saturated_time_ = 0;
  bool touched_ = false;
  double max_force_ = 0, min_force_ = std::numeric_limits<double>::infinity();
};

}  // namespace aic::simulation
