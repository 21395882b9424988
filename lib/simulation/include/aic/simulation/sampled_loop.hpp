#pragma once
// The sampled closed loop: the same parts as the continuous loop (physical plant, reference,
// sensors, controller) composed the way a robot's control computer runs them, a
// read / update / write cycle every sample period T_s = N h:
//
// - read: at t_k = k T_s the sensors sample the plant (sensors.hpp: ideal, or quantized and
//   noisy; the task position is x = K(q_m; θk) of the sampled q);
// - update: the controller evaluates its law on the samples and advances its own discrete state
//   once (control/sampled_controller.hpp);
// - write: the command computed at t_k is applied, saturated, from t_{k+d} on (d samples of
//   computation delay) and held constant until the next one (zero-order hold). Before the first
//   command arrives (the first d samples) the command computed at t_0 is held.
//
// Between samples the plant, friction and contact stay continuous: RK4 at h integrates the plant
// with the held torque. The state has the continuous loop's layout, so traces, summaries and
// divergence reports read it the same way; its controller block holds s_k over [t_k, t_{k+1}).

#include <cstdint>
#include <vector>

#include "aic/control/sampled_controller.hpp"
#include "aic/simulation/closed_loop.hpp"
#include "aic/simulation/sensors.hpp"

namespace aic::simulation {

template <model::ArmModel Arm>
class SampledLoop {
 public:
  using ArmModel = Arm;
  using Continuous = ClosedLoop<Arm>;
  using State = typename Continuous::State;
  using Signals = typename Continuous::Signals;
  using Controller = typename Continuous::Controller;
  using ControllerLayout = typename Continuous::ControllerLayout;
  using JointVector = typename Arm::JointVector;
  static constexpr int n = Continuous::n;
  static constexpr int m = Continuous::m;
  static constexpr int r = Continuous::r;
  static constexpr int p = Continuous::p;
  static constexpr int kController = Continuous::kController;
  static constexpr int kJointPosition = Continuous::kJointPosition;
  static constexpr int kJointVelocity = Continuous::kJointVelocity;

  // `decimation`: T_s / h, a whole number ≥ 1; `delay`: whole samples ≥ 0.
  SampledLoop(const Continuous& parts, double time_step, std::int64_t decimation,
              std::int64_t delay, const SensorParameters<Arm>& sensors = {})
      : parts_(parts),
        sensors_(sensors, time_step * static_cast<double>(decimation), parts.plant()),
        sampled_(parts.controller(), time_step * static_cast<double>(decimation)),
        decimation_(decimation),
        delay_(delay),
        pipeline_(static_cast<std::size_t>(delay + 1), JointVector::Zero()) {}

  const Continuous& continuous() const { return parts_; }
  const model::Plant<Arm>& plant() const { return parts_.plant(); }
  const control::SampledController<Arm>& sampled_controller() const { return sampled_; }
  std::int64_t decimation() const { return decimation_; }
  std::int64_t delay() const { return delay_; }
  double period() const { return sampled_.period(); }

  State initial_state(const JointVector& q0, const JointVector& qd0) const {
    return parts_.initial_state(q0, qd0);
  }

  // Called by `simulate` before step `step`: at a sample instant runs read / update / write.
  void before_step(std::int64_t step, double t, State& s) {
    if (step % decimation_ != 0) return;
    auto block = s.template segment<ControllerLayout::kSize>(kController);
    if (started_) block = next_;  // s_k, advanced at the previous sample

    // Read.
    const Reading here = read(s);
    measured_ = sensors_.sample(here.q, here.qd, here.contact.force);
    const typename Controller::Measurement& y = measured_;
    const path::PathSample desired = path::sample(parts_.desired_path(), t);

    // Update.
    const typename Controller::StateBlock current = block;
    JointVector command;
    sampled_.update(y, Continuous::reference(desired), current, law_, command, next_);
    acceleration_used_ = law_.filtered_acceleration;

    // Write: a pipeline of d + 1 commands; the oldest is applied.
    if (!started_) {
      for (auto& c : pipeline_) c = command;
      started_ = true;
    }
    pipeline_[static_cast<std::size_t>(head_)] = command;
    head_ = (head_ + 1) % (delay_ + 1);
    command_ = pipeline_[static_cast<std::size_t>(head_)];
    saturated_ = parts_.physical_plant().saturate(command_, torque_);
  }

  // The plant's derivative with the held torque; the controller's block does not move between
  // samples. Fills the instant's signals (the law is the last sample's).
  void evaluate(double t, const State& s, State& ds, Signals& sig) const {
    const Reading here = read(s);
    sig.time = t;
    sig.q = here.q;
    sig.qd = here.qd;
    sig.x = here.x;
    sig.xd = here.xd;
    sig.contact = here.contact;
    sig.desired = path::sample(parts_.desired_path(), t);
    sig.law = law_;
    sig.measured = measured_;
    sig.torque_command = command_;
    sig.torque = torque_;
    sig.saturated = saturated_;
    sig.acceleration_used = acceleration_used_;
    sig.acceleration = joint_acceleration(here);
    ds.template segment<n>(kJointPosition) = sig.qd;
    ds.template segment<n>(kJointVelocity) = sig.acceleration;
    ds.template segment<ControllerLayout::kSize>(kController).setZero();
  }

  void derivative(double t, const State& s, State& ds) const {
    (void)t;
    const Reading here = read(s);
    ds.template segment<n>(kJointPosition) = here.qd;
    ds.template segment<n>(kJointVelocity) = joint_acceleration(here);
    ds.template segment<ControllerLayout::kSize>(kController).setZero();
  }

  double lyapunov(const State& s, const Signals& sig) const { return parts_.lyapunov(s, sig); }
  double lyapunov_rate_claimed(const State& s, const Signals& sig) const {
    return parts_.lyapunov_rate_claimed(s, sig);
  }
  static std::string state_name(int i) { return Continuous::state_name(i); }

 private:
  // The plant at a state, as a sample, the signals and the derivative all read it.
  struct Reading {
    JointVector q, qd;
    typename Arm::Configuration k;
    typename Arm::Jacobian jac;
    typename Arm::TaskVector x, xd;
    environment::ContactForce contact;
  };
  Reading read(const State& s) const {
    Reading reading;
    reading.q = s.template segment<n>(kJointPosition);
    reading.qd = s.template segment<n>(kJointVelocity);
    parts_.physical_plant().observe(reading.q, reading.qd, reading.k, reading.jac, reading.x,
                                    reading.xd, reading.contact);
    return reading;
  }
  // q̈ under the held torque.
  JointVector joint_acceleration(const Reading& here) const {
    const auto& plant = parts_.physical_plant();
    return plant.inertia(here.k).inverse() *
           (torque_ - plant.passive_torque(here.k, here.qd, here.jac, here.contact));
  }

  const Continuous& parts_;
  Sensors<Arm> sensors_;
  control::SampledController<Arm> sampled_;
  std::int64_t decimation_;
  std::int64_t delay_;
  std::vector<JointVector> pipeline_;  // sized once, at construction
  std::int64_t head_ = 0;
  bool started_ = false;
  typename Controller::StateBlock next_ = Controller::StateBlock::Zero();
  typename Controller::Law law_{};
  typename Controller::Measurement measured_{};
  JointVector command_ = JointVector::Zero();
  JointVector torque_ = JointVector::Zero();
  JointVector acceleration_used_ = JointVector::Zero();
  bool saturated_ = false;
};

}  // namespace aic::simulation
