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
// The rest of the discrete state (s_{k+1}, the held law, sample and torque, the delay line, the
// sensors' random stream) is one member that `start` returns to its initial value; the run loop
// calls it (loop_hooks.hpp), so every run of the same loop starts alike. The loop owns a copy of
// its continuous parts.

#include <cstdint>
#include <utility>
#include <vector>

#include "aic/control/sampled_controller.hpp"
#include "aic/simulation/closed_loop.hpp"
#include "aic/simulation/loop_hooks.hpp"
#include "aic/simulation/sensors.hpp"

namespace aic::simulation {

template <model::ArmModel Arm, class Physics = PhysicalPlant<Arm>>
class SampledLoop {
 public:
  using ArmModel = Arm;
  using PlantPart = Physics;
  using Continuous = ClosedLoop<Arm, Physics>;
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

  // The run loop's hooks it has (loop_hooks.hpp): the reset of its discrete state and the
  // sample before each step.
  static constexpr LoopHooks kHooks{.start = true, .before_step = true};

  // `decimation`: T_s / h, a whole number ≥ 1; `delay`: whole samples ≥ 0; `kinematics`: how the
  // filters of eq. (5) are discretized (control/sampled_controller.hpp).
  SampledLoop(
      Continuous parts, double time_step, std::int64_t decimation, std::int64_t delay,
      const SensorParameters<Arm>& sensors = {},
      control::KinematicDiscretization kinematics = control::KinematicDiscretization::kConsistent)
      : parts_(std::move(parts)),
        sensor_parameters_(sensors),
        sampled_(parts_.controller(), time_step * static_cast<double>(decimation), kinematics),
        decimation_(decimation),
        delay_(delay),
        discrete_(sensor_parameters_, sampled_.period(), parts_.plant(), delay) {}

  const Continuous& continuous() const { return parts_; }
  const model::Plant<Arm>& plant() const { return parts_.plant(); }
  const control::SampledController<Arm>& sampled_controller() const { return sampled_; }
  std::int64_t decimation() const { return decimation_; }
  std::int64_t delay() const { return delay_; }
  double period() const { return sampled_.period(); }

  // The continuous loop's initial state, with the initial filter states of the sampled
  // controller's scheme in its controller block.
  State initial_state(const JointVector& q0, const JointVector& qd0) const {
    State s = parts_.initial_state(q0, qd0);
    auto block = s.template segment<ControllerLayout::kSize>(kController);
    block = sampled_.initial_state(block, q0, qd0);
    return s;
  }

  // Called by `simulate` before the first step: the discrete state as at construction (no
  // sample taken, the delay line empty, the sensors' random stream at its seed). Allocates
  // nothing: the delay line keeps its size.
  void start() { discrete_.reset(sensor_parameters_, sampled_.period(), parts_.plant()); }

  // Called by `simulate` before step `step`: at a sample instant runs read / update / write.
  void before_step(std::int64_t step, double t, State& s) {
    if (step % decimation_ != 0) return;
    Discrete& d = discrete_;
    auto block = s.template segment<ControllerLayout::kSize>(kController);
    if (d.started) block = d.next;  // s_k, advanced at the previous sample

    // Read.
    const Reading here = read(s);
    d.measured =
        d.sensors.sample(parts_.physical_plant().arm(), here.q, here.qd, here.contact.force);
    const typename Controller::Measurement& y = d.measured;
    const path::BasicPathSample<Arm::kTask> desired = path::sample(parts_.desired_path(), t);

    // Update.
    const typename Controller::StateBlock current = block;
    JointVector command;
    sampled_.update(y, Continuous::reference(desired), current, d.law, command, d.next);
    d.acceleration_used = d.law.filtered_acceleration;

    // Write: a pipeline of d + 1 commands; the oldest is applied.
    if (!d.started) {
      for (auto& c : d.pipeline) c = command;
      d.started = true;
    }
    d.pipeline[static_cast<std::size_t>(d.head)] = command;
    d.head = (d.head + 1) % (delay_ + 1);
    d.command = d.pipeline[static_cast<std::size_t>(d.head)];
    d.saturated = parts_.physical_plant().saturate(d.command, d.torque);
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
    sig.law = discrete_.law;
    sig.measured = discrete_.measured;
    sig.torque_command = discrete_.command;
    sig.torque = discrete_.torque;
    sig.saturated = discrete_.saturated;
    sig.acceleration_used = discrete_.acceleration_used;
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
  // The right-hand side of eq. (32) with the W_k the law used at the last sample (the consistent
  // scheme's differs from the filter state).
  double lyapunov_rate_claimed(const State& s, const Signals& sig) const {
    const auto block = s.template segment<ControllerLayout::kSize>(kController);
    const typename Controller::StateBlock current = block;
    return parts_.controller().lyapunov_rate_claimed(
        sig.law, typename Controller::StateView(current.data()),
        sampled_.filtered_kinematics(sig.measured, current).regressor,
        parts_.plant().kinematic_parameters);
  }
  static std::string state_name(int i) { return Continuous::state_name(i); }

 private:
  // The plant at a state, as a sample, the signals and the derivative all read it.
  struct Reading {
    JointVector q, qd;
    typename Arm::Configuration k;
    typename Arm::Jacobian jac;
    typename Arm::TaskVector x, xd;
    environment::BasicContactForce<Arm::kTask> contact;
  };
  Reading read(const State& s) const {
    Reading reading;
    reading.q = s.template segment<n>(kJointPosition);
    reading.qd = s.template segment<n>(kJointVelocity);
    parts_.physical_plant().observe_under(reading.q, reading.qd, discrete_.torque, reading.k,
                                          reading.jac, reading.x, reading.xd, reading.contact);
    return reading;
  }
  // q̈ under the held torque.
  JointVector joint_acceleration(const Reading& here) const {
    return parts_.physical_plant().joint_acceleration(here.q, here.qd, here.k, here.jac,
                                                      here.contact, discrete_.torque);
  }

  // The discrete state besides the controller block s_k of the state vector.
  struct Discrete {
    Discrete(const SensorParameters<Arm>& parameters, double period, const model::Plant<Arm>& plant,
             std::int64_t delay)
        : sensors(parameters, period, plant), pipeline(static_cast<std::size_t>(delay + 1)) {
      reset(parameters, period, plant);
    }
    // The initial value, in place: the delay line keeps its size (no allocation). The law and
    // the sample are written whole by the first sample, before anything reads them.
    void reset(const SensorParameters<Arm>& parameters, double period,
               const model::Plant<Arm>& plant) {
      sensors = Sensors<Arm>(parameters, period, plant);
      for (auto& c : pipeline) c.setZero();
      head = 0;
      started = false;
      next.setZero();
      command.setZero();
      torque.setZero();
      acceleration_used.setZero();
      saturated = false;
    }

    Sensors<Arm> sensors;                         // with its random stream and previous sample
    std::vector<JointVector> pipeline;            // the delay line, sized once, at construction
    std::int64_t head = 0;                        // its newest entry
    bool started = false;                         // a sample has been taken
    typename Controller::StateBlock next;         // s_{k+1}, advanced at the last sample
    typename Controller::Law law{};               // the law at the last sample
    typename Controller::Measurement measured{};  // the last sample
    JointVector command;                          // the command applied (before saturation)
    JointVector torque;                           // the torque applied
    JointVector acceleration_used;                // α at the last sample
    bool saturated = false;
  };

  Continuous parts_;
  SensorParameters<Arm> sensor_parameters_;
  control::SampledController<Arm> sampled_;
  std::int64_t decimation_;
  std::int64_t delay_;
  Discrete discrete_;
};

}  // namespace aic::simulation
