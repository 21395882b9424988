#pragma once
// The sampled controller with a state of its own, for a loop one writes oneself (another plant,
// another simulator, a robot): construct it from the controller, its sample period and the
// initial state of the arm, then call update(y_k, r_k) at every sample t_k = k T_s. It returns
// the torque command τ_k of eq. (16) and advances its discrete state from s_k to s_{k+1}, as
// simulation::SampledLoop does for the simulator (which runs the pure form, SampledController:
// state in, state out). Accessors give θ̂k, θ̂d, the impedance filter's x_fe, ẋ_fe and the law of
// the last sample; reset() starts it again.

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <string>

#include "aic/control/sampled_controller.hpp"

namespace aic::control {

template <model::ArmModel Arm>
class SteppedController {
 public:
  using Sampled = SampledController<Arm>;
  using Controller = typename Sampled::Controller;
  using Layout = typename Controller::Layout;
  using StateBlock = typename Controller::StateBlock;
  using Measurement = typename Controller::Measurement;
  using Reference = typename Controller::Reference;
  using Law = typename Controller::Law;
  using JointVector = typename Arm::JointVector;
  using TaskVector = typename Arm::TaskVector;
  static constexpr int n = Arm::kJoints;
  static constexpr int m = Arm::kTask;

  // `period`: T_s (s), > 0. The arm starts at joint position q0 with joint velocity q̇0, its end
  // effector at x0 = K(q0; θk) (the true kinematics: the controller's filters of eq. (5) start
  // from it). Throws std::invalid_argument for a period that is not a positive number or an
  // initial state that is not finite.
  SteppedController(const Controller& controller, double period, const TaskVector& x0,
                    const JointVector& q0, const JointVector& qd0,
                    KinematicDiscretization kinematics = KinematicDiscretization::kConsistent)
      : sampled_(controller, checked_period(period), kinematics) {
    reset(x0, q0, qd0);
  }

  // s_0 again, for the arm at (x0, q0, q̇0): the initial estimates, no impedance offset, the
  // filters of eq. (5) at their start.
  void reset(const TaskVector& x0, const JointVector& q0, const JointVector& qd0) {
    require_finite(x0, "x0");
    require_finite(q0, "q0");
    require_finite(qd0, "qd0");
    state_ = sampled_.initial_state(controller().initial_state(x0, qd0), q0, qd0);
    torque_command_.setZero();
    samples_ = 0;
  }

  // One sample: the law from the measurement y_k and the reference r_k with the state s_k, then
  // s_{k+1}. Returns τ_k (before any saturation, which is the plant's). Throws
  // std::invalid_argument naming the field of a measurement or reference that is not finite;
  // the state is then unchanged.
  const JointVector& update(const Measurement& y, const Reference& ref) {
    require_finite(y.q, "measurement.q");
    require_finite(y.qd, "measurement.qd");
    require_finite(y.x, "measurement.x");
    require_finite(y.contact_force, "measurement.contact_force");
    require_finite(ref.position, "reference.position");
    require_finite(ref.velocity, "reference.velocity");
    require_finite(ref.acceleration, "reference.acceleration");
    const StateBlock current = state_;
    sampled_.update(y, ref, current, law_, torque_command_, state_);
    ++samples_;
    return torque_command_;
  }

  // The state s_k the next update reads (s_0 before the first), and its parts.
  const StateBlock& state() const { return state_; }
  auto kinematic_estimate() const { return controller().kinematic_estimate(state_); }
  auto dynamic_estimate() const { return controller().dynamic_estimate(state_); }
  TaskVector impedance_offset() const {
    return state_.template segment<m>(Layout::kImpedanceOffset);
  }
  TaskVector impedance_offset_rate() const {
    return state_.template segment<m>(Layout::kImpedanceOffsetRate);
  }
  // The law of the last update; throws std::logic_error before the first (or after a reset).
  const Law& law() const {
    if (samples_ == 0) throw std::logic_error("the controller's law: no sample since the start");
    return law_;
  }
  // The command of the last update (zero before the first).
  const JointVector& torque_command() const { return torque_command_; }
  long long samples() const { return samples_; }
  double period() const { return sampled_.period(); }
  const Controller& controller() const { return sampled_.controller(); }
  const Sampled& sampled() const { return sampled_; }

 private:
  static double checked_period(double period) {
    if (!(period > 0.0) || !std::isfinite(period))
      throw std::invalid_argument("sample period: must be a finite number > 0, got " +
                                  std::to_string(period));
    return period;
  }
  template <class V>
  static void require_finite(const V& v, const char* name) {
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i]))
        throw std::invalid_argument(std::string(name) + "[" + std::to_string(i) +
                                    "]: must be finite, got " + std::to_string(v[i]));
    }
  }

  Sampled sampled_;
  StateBlock state_;
  Law law_;
  JointVector torque_command_ = JointVector::Zero();
  long long samples_ = 0;
};

}  // namespace aic::control
