#pragma once
// Scalar metrics of a run, accumulated at every integration step (so they do not depend on the
// output decimation). Names, units and meanings are those of docs/hdf5-format.md.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "aic/simulation/closed_loop.hpp"
#include "aic/simulation/trace_format.hpp"  // Metric

namespace aic::simulation {

template <model::ArmModel Arm>
class SummaryAccumulator {
 public:
  using Loop = ClosedLoop<Arm>;
  using KinematicParameters = typename Arm::KinematicParameters;
  using DynamicParameters = typename Arm::DynamicParameters;

  // `duration` is the run's planned end time: the last quarter starts at 0.75 · duration.
  // The plant's θk is what ‖θ̂k − θk‖ is measured against; its arm gives the counts r and p.
  SummaryAccumulator(double duration, const model::Plant<Arm>& plant)
      : last_quarter_start_(0.75 * duration),
        kinematic_parameters_(plant.kinematic_parameters),
        max_dynamic_(DynamicParameters::Constant(plant.dynamic_parameters.size(), -1.0)),
        max_dynamic_time_(DynamicParameters::Zero(plant.dynamic_parameters.size())) {}

  // Account for the step [t, t + h] with the state and signals at its start (left Riemann sum).
  // Contact means penetration (inside the surface), for the unilateral and the bilateral law.
  // For points in lockstep every branch that differs per point is a select (model/scalar.hpp),
  // so that each lane accumulates what the point alone would.
  void add_step(const typename Loop::State& s, const typename Loop::Signals& sig, double h) {
    using model::select;
    const S hs(h);
    const S xi2 = sig.law.impedance_error.squaredNorm();
    const S xt2 = (sig.desired.position.template cast<S>() - sig.x).squaredNorm();
    time_ += h;
    xi_sq_ += xi2 * hs;
    xt_sq_ += xt2 * hs;
    if (sig.time >= last_quarter_start_) {
      quarter_time_ += h;
      xi_sq_quarter_ += xi2 * hs;
      xt_sq_quarter_ += xt2 * hs;
      max_xi_quarter_ = model::fmax(max_xi_quarter_, model::sqrt(xi2));
    }
    const Mask in = sig.contact.inside;
    if (model::any(in) || model::any(inside_)) {
      const S now(sig.time);
      contact_time_ = select(in, S(contact_time_ + hs), contact_time_);
      interval_start_ = select(in && !inside_, now, interval_start_);
      longest_contact_ =
          select(in, model::fmax(longest_contact_, S(S(sig.time + h) - interval_start_)),
                 longest_contact_);
      last_lost_ = select(!in && inside_, now, last_lost_);
      touched_ = touched_ || in;
      inside_ = in;
    }
    if (model::any(touched_)) {
      const S f = sig.contact.force.norm();
      max_force_ = select(touched_, model::fmax(max_force_, f), max_force_);
      min_force_ = select(touched_, model::fmin(min_force_, f), min_force_);
    }
    saturated_time_ = select(sig.saturated, S(saturated_time_ + hs), saturated_time_);
    if (sig.contact.points > 0) {
      points_time_ += h * sig.contact.points;
      normal_integral_ += h * sig.contact.normal;
      friction_integral_ += h * sig.contact.friction;
      max_points_ = std::max(max_points_, sig.contact.points);
    }

    using L = typename Loop::ControllerLayout;
    const auto c = Loop::kController;
    // ‖θ̂k − θk‖ = √(its square), kept when the square grew past the largest one so far: the
    // square root is monotonic, so no larger norm is missed, and the norm kept is the same.
    const Eigen::Index rc = kinematic_parameters_.size();
    const S ek2 = (s.template segment<Arm::kKinematicParameters>(c + L::kKinematicEstimate, rc) -
                   kinematic_parameters_)
                      .squaredNorm();
    const Mask grew = ek2 > max_kinematic_error_squared_;
    if (model::any(grew)) {
      max_kinematic_error_squared_ = select(grew, ek2, max_kinematic_error_squared_);
      const S ek = model::sqrt(ek2);
      const Mask larger = grew && ek > max_kinematic_error_;
      max_kinematic_error_ = select(larger, ek, max_kinematic_error_);
      max_kinematic_error_time_ = select(larger, S(sig.time), max_kinematic_error_time_);
    }
    for (Eigen::Index i = 0; i < max_dynamic_.size(); ++i) {
      const S d = model::fabs(S(s[c + L::kDynamicEstimate + i]));
      const Mask larger = d > max_dynamic_[i];
      max_dynamic_[i] = select(larger, d, S(max_dynamic_[i]));
      max_dynamic_time_[i] = select(larger, S(sig.time), S(max_dynamic_time_[i]));
    }
    // Eigen's cwiseMax, (a < b) ? b : a, element by element.
    for (int i = 0; i < Arm::kJoints; ++i) {
      const S command = model::fabs(S(sig.torque_command[i]));
      const S applied = model::fabs(S(sig.torque[i]));
      max_torque_command_[i] =
          select(max_torque_command_[i] < command, command, S(max_torque_command_[i]));
      max_torque_[i] = select(max_torque_[i] < applied, applied, S(max_torque_[i]));
    }
  }

  // The accumulator of lane j of points in lockstep, as the point alone would have it, into
  // `out` (an accumulator of the point's arm, of its parameter counts).
  template <model::ArmModel One>
  void lane(int j, SummaryAccumulator<One>& out) const {
    using model::lane;
    out.last_quarter_start_ = last_quarter_start_;
    out.time_ = time_;
    out.xi_sq_ = lane(xi_sq_, j);
    out.xt_sq_ = lane(xt_sq_, j);
    out.quarter_time_ = quarter_time_;
    out.xi_sq_quarter_ = lane(xi_sq_quarter_, j);
    out.xt_sq_quarter_ = lane(xt_sq_quarter_, j);
    out.max_xi_quarter_ = lane(max_xi_quarter_, j);
    out.contact_time_ = lane(contact_time_, j);
    out.saturated_time_ = lane(saturated_time_, j);
    out.points_time_ = points_time_;
    out.normal_integral_ = normal_integral_;
    out.friction_integral_ = friction_integral_;
    out.max_points_ = max_points_;
    out.touched_ = lane(touched_, j);
    out.max_force_ = lane(max_force_, j);
    out.min_force_ = lane(min_force_, j);
    out.inside_ = lane(inside_, j);
    out.interval_start_ = lane(interval_start_, j);
    out.longest_contact_ = lane(longest_contact_, j);
    out.last_lost_ = lane(last_lost_, j);
    for (Eigen::Index i = 0; i < kinematic_parameters_.size(); ++i)
      out.kinematic_parameters_[i] = lane(kinematic_parameters_[i], j);
    out.max_kinematic_error_ = lane(max_kinematic_error_, j);
    out.max_kinematic_error_time_ = lane(max_kinematic_error_time_, j);
    out.max_kinematic_error_squared_ = lane(max_kinematic_error_squared_, j);
    for (Eigen::Index i = 0; i < max_dynamic_.size(); ++i) {
      out.max_dynamic_[i] = lane(max_dynamic_[i], j);
      out.max_dynamic_time_[i] = lane(max_dynamic_time_[i], j);
    }
    for (int i = 0; i < Arm::kJoints; ++i) {
      out.max_torque_command_[i] = lane(max_torque_command_[i], j);
      out.max_torque_[i] = lane(max_torque_[i], j);
    }
  }

  // `loop`: the continuous loop of the run, of any plant part.
  template <class AnyLoop>
  std::vector<Metric> metrics(const typename Loop::State& final_state, const AnyLoop& loop,
                              double final_time, double steps, double wall_time) const {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    auto rms = [](double integral, double span) {
      return span > 0 ? std::sqrt(integral / span) : nan;
    };
    const auto c = Loop::kController;
    using L = typename Loop::ControllerLayout;
    const KinematicParameters th_k =
        loop.controller().kinematic_estimate(final_state.template segment<L::kSize>(c));
    const DynamicParameters th_d =
        loop.controller().dynamic_estimate(final_state.template segment<L::kSize>(c));
    // Zeroed over its whole storage first: GCC cannot see that a dynamic-sized vector's norm reads
    // only the entries written (-Wmaybe-uninitialized); for a fixed size this is the assignment.
    KinematicParameters err_k =
        model::zero_parameters<KinematicParameters>(Arm::kMaxKinematicParameters);
    err_k = (th_k - loop.plant().kinematic_parameters).cwiseAbs();
    const std::string units(model::dynamic_parameter_units(loop.arm()));
    // ‖θ̂k − θk‖, a NaN written as the one quiet NaN: the compiler may square the differences
    // without their absolute value (the same number), which leaves a NaN's sign bit to the build.
    const double err_k_norm = err_k.norm();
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
    out.push_back({"final_dynamic_estimate", vec(th_d), false, units,
                   "dynamic estimate theta_d_hat at the end"});
    out.push_back({"kinematic_estimate_error", vec(err_k), false, "m",
                   "abs(theta_k_hat - theta_k) at the end"});
    out.push_back({"kinematic_estimate_error_norm",
                   {std::isnan(err_k_norm) ? nan : err_k_norm},
                   true,
                   "m",
                   "|theta_k_hat - theta_k| at the end"});
    out.push_back({"max_kinematic_estimate_error_norm",
                   {time_ > 0 ? max_kinematic_error_ : nan},
                   true,
                   "m",
                   "max |theta_k_hat - theta_k| over the run"});
    out.push_back({"max_kinematic_estimate_error_time",
                   {time_ > 0 ? max_kinematic_error_time_ : nan},
                   true,
                   "s",
                   "first time of max |theta_k_hat - theta_k|"});
    const bool stepped = time_ > 0;
    auto or_nan = [&](const auto& v) {
      std::vector<double> out_values = vec(v);
      if (!stepped) out_values.assign(out_values.size(), nan);
      return out_values;
    };
    out.push_back({"max_abs_dynamic_estimate", or_nan(max_dynamic_), false, units,
                   "max abs(theta_d_hat_i) over the run, per i"});
    out.push_back({"max_abs_dynamic_estimate_time", or_nan(max_dynamic_time_), false, "s",
                   "first time of max abs(theta_d_hat_i), per i"});
    out.push_back({"max_torque_command", or_nan(max_torque_command_), false, "N m",
                   "max abs(tau_i) commanded, eq. (16), per joint"});
    out.push_back({"max_torque", or_nan(max_torque_), false, "N m",
                   "max abs(tau_i) applied (after saturation), per joint"});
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
                   "fraction of the run's time in contact (penetration > 0)"});
    out.push_back({"contact_last_lost_time",
                   {touched_ && last_lost_ >= 0 ? last_lost_ : nan},
                   true,
                   "s",
                   "last time contact was lost (NaN if never touched or never lost)"});
    out.push_back({"longest_contact_interval",
                   {touched_ ? longest_contact_ : nan},
                   true,
                   "s",
                   "longest unbroken time in contact (penetration > 0)"});
    out.push_back({"saturation_fraction",
                   {time_ > 0 ? saturated_time_ / time_ : nan},
                   true,
                   "1",
                   "fraction of the run's time with a torque saturated"});
    if constexpr (!AnyLoop::PlantPart::kClosedForm) {
      // A MuJoCo plant's contacts (mujoco/plant.hpp).
      const bool any = contact_time_ > 0;
      out.push_back({"mean_contact_points",
                     {any ? points_time_ / contact_time_ : nan},
                     true,
                     "1",
                     "mean number of contact points on the tip while in contact (MuJoCo plant)"});
      out.push_back({"max_contact_points",
                     {static_cast<double>(max_points_)},
                     true,
                     "1",
                     "most contact points on the tip at once (MuJoCo plant)"});
      out.push_back({"mean_normal_force",
                     {any ? normal_integral_ / contact_time_ : nan},
                     true,
                     "N",
                     "mean of the contacts' summed normal force while in contact (MuJoCo plant)"});
      out.push_back({"mean_friction_force",
                     {any ? friction_integral_ / contact_time_ : nan},
                     true,
                     "N",
                     "mean of the contacts' summed friction force while in contact (MuJoCo "
                     "plant)"});
    }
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
  template <model::ArmModel>
  friend class SummaryAccumulator;
  using S = model::scalar_t<Arm>;  // double, or the lanes of points in lockstep
  using Mask = model::mask_t<S>;
  // The time and its sums are the same for every point in lockstep (the same h, the same t).
  double last_quarter_start_;
  double time_ = 0, quarter_time_ = 0;
  S xi_sq_ = 0, xt_sq_ = 0;
  S xi_sq_quarter_ = 0, xt_sq_quarter_ = 0, max_xi_quarter_ = 0;
  S contact_time_ = 0, saturated_time_ = 0;
  double points_time_ = 0, normal_integral_ = 0, friction_integral_ = 0;  // MuJoCo's contacts
  int max_points_ = 0;
  Mask touched_ = Mask(false);
  S max_force_ = 0, min_force_ = std::numeric_limits<double>::infinity();
  Mask inside_ = Mask(false);
  S interval_start_ = 0, longest_contact_ = 0, last_lost_ = -1;
  KinematicParameters kinematic_parameters_;
  S max_kinematic_error_ = -1, max_kinematic_error_time_ = 0;
  S max_kinematic_error_squared_ = -1;  // the square of the largest norm so far
  DynamicParameters max_dynamic_;       // −1 until the first step
  DynamicParameters max_dynamic_time_;  // 0 until the first step
  using JointVector = typename Arm::JointVector;
  JointVector max_torque_command_ = JointVector::Zero(), max_torque_ = JointVector::Zero();
};

}  // namespace aic::simulation
