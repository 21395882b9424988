#pragma once
// The sensors part of the sampled loop: what the controller measures at a sample instant.
//
// - Joint position: an encoder of `encoder_counts` counts per revolution reads
//   q_m = δ round(q/δ), δ = 2π/counts (within half a count of q); without one, q_m = q.
// - Joint velocity: a velocity sensor, q̇_m = q̇ + σ_q̇ n, or the backward difference of the
//   sampled position, q̇_m,k = (q_m,k − q_m,k−1)/T_s (0 at the first sample).
// - Contact force: f_m = ρ round((f_e + b + σ_f n)/ρ) per axis, ρ the resolution (none: no
//   rounding), b the bias.
// - The task position the filtered kinematics z of eq. (5) uses is x_m = K(q_m; θk).
//
// Every normal n is drawn by the Box-Muller transform from two uniforms of std::mt19937_64
// (53-bit mantissas), in a fixed order at every sample (a draw for each joint velocity with a
// noise, then for each force axis with a noise), so a seed fixes a run bit for bit on every
// platform (std::normal_distribution's output is implementation-defined, so it is not used).

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

#include "aic/control/adaptive_impedance.hpp"

namespace aic::simulation {

template <model::ArmModel Arm>
struct SensorParameters {
  using JointVector = typename Arm::JointVector;
  using TaskVector = typename Arm::TaskVector;
  std::int64_t encoder_counts = 0;  // 0: exact q
  bool velocity_by_difference = false;
  double velocity_noise = 0.0;  // σ_q̇ (rad/s)
  TaskVector force_noise = TaskVector::Zero();
  TaskVector force_bias = TaskVector::Zero();
  double force_resolution = 0.0;  // 0: none
  std::uint64_t seed = 1;

  bool ideal() const {
    return encoder_counts == 0 && !velocity_by_difference && velocity_noise == 0.0 &&
           force_noise.isZero(0.0) && force_bias.isZero(0.0) && force_resolution == 0.0;
  }
};

// Standard normals from std::mt19937_64 by Box-Muller, both outputs used.
class NormalSource {
 public:
  explicit NormalSource(std::uint64_t seed) : engine_(seed) {}
  double next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    // u1 in (0, 1], u2 in [0, 1).
    const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * std::numbers::pi * u2;
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    return radius * std::cos(angle);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

template <model::ArmModel Arm>
class Sensors {
 public:
  static constexpr int n = Arm::kJoints;
  static constexpr int m = Arm::kTask;
  using JointVector = typename Arm::JointVector;
  using TaskVector = typename Arm::TaskVector;
  using Measurement = typename control::AdaptiveImpedanceController<Arm>::Measurement;

  Sensors(const SensorParameters<Arm>& p, double period, const model::Plant<Arm>& plant)
      : p_(p), period_(period), lengths_(plant.kinematic_parameters), normals_(p.seed) {}

  const SensorParameters<Arm>& parameters() const { return p_; }

  // The resolution of the joint position reading (0: exact).
  double position_quantum() const {
    return p_.encoder_counts > 0 ? 2.0 * std::numbers::pi / static_cast<double>(p_.encoder_counts)
                                 : 0.0;
  }

  // One sample of the true q, q̇ and f_e; `arm` is the plant's model (x_m = K(q_m; θk)), passed
  // in rather than held, so that resetting the sensors never copies it.
  Measurement sample(const Arm& arm, const JointVector& q, const JointVector& qd,
                     const TaskVector& force) {
    Measurement y;
    const double dq = position_quantum();
    y.q = dq > 0.0 ? (dq * (q / dq).array().round()).matrix().eval() : q;
    if (p_.velocity_by_difference) {
      y.qd = started_ ? ((y.q - previous_q_) / period_).eval() : JointVector::Zero().eval();
    } else {
      y.qd = qd;
      if (p_.velocity_noise > 0.0)
        for (int i = 0; i < n; ++i) y.qd[i] += p_.velocity_noise * normals_.next();
    }
    previous_q_ = y.q;
    started_ = true;
    y.contact_force = force + p_.force_bias;
    for (int i = 0; i < m; ++i) {
      if (p_.force_noise[i] > 0.0) y.contact_force[i] += p_.force_noise[i] * normals_.next();
      if (p_.force_resolution > 0.0)
        y.contact_force[i] =
            p_.force_resolution * std::round(y.contact_force[i] / p_.force_resolution);
    }
    y.x = arm.forward_kinematics(arm.configure(y.q), lengths_);
    return y;
  }

 private:
  SensorParameters<Arm> p_;
  double period_;
  typename Arm::KinematicParameters lengths_;
  NormalSource normals_;
  JointVector previous_q_ = JointVector::Zero();
  bool started_ = false;
};

}  // namespace aic::simulation
