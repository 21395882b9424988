#pragma once
// A test-only arm model: Planar2R with its numbers of parameters known only at run time
// (kKinematicParameters = kDynamicParameters = Eigen::Dynamic, at most 2 and 5), as a model read
// from a description is. Every function forwards to Planar2R, so a loop built with it must give
// the fixed-size loop's results bit for bit; and the helpers below convert the paper's loops.

#include <Eigen/Core>
#include <optional>
#include <string_view>

#include "aic/model/planar2r.hpp"
#include "aic/simulation/closed_loop.hpp"
#include "aic/simulation/sensors.hpp"

namespace aic::test_models {

class DynamicSized2R {
 public:
  using Fixed = model::Planar2R;
  static constexpr int kJoints = Fixed::kJoints;
  static constexpr int kTask = Fixed::kTask;
  static constexpr int kKinematicParameters = Eigen::Dynamic;
  static constexpr int kDynamicParameters = Eigen::Dynamic;
  static constexpr int kMaxKinematicParameters = Fixed::kKinematicParameters;
  static constexpr int kMaxDynamicParameters = Fixed::kDynamicParameters;
  static constexpr const char* kDynamicParameterUnits = Fixed::kDynamicParameterUnits;

  using JointVector = Fixed::JointVector;
  using TaskVector = Fixed::TaskVector;
  using JointMatrix = Fixed::JointMatrix;
  using Jacobian = Fixed::Jacobian;
  using KinematicParameters =
      Eigen::Matrix<double, kKinematicParameters, 1, 0, kMaxKinematicParameters, 1>;
  using DynamicParameters =
      Eigen::Matrix<double, kDynamicParameters, 1, 0, kMaxDynamicParameters, 1>;
  using DynamicRegressor =
      Eigen::Matrix<double, kJoints, kDynamicParameters, 0, kJoints, kMaxDynamicParameters>;
  using ContactRegressor =
      Eigen::Matrix<double, kJoints, kKinematicParameters, 0, kJoints, kMaxKinematicParameters>;
  using KinematicRegressor =
      Eigen::Matrix<double, kTask, kKinematicParameters, 0, kTask, kMaxKinematicParameters>;
  using Configuration = Fixed::Configuration;

  // The counts are data of the object, as a model built at run time has them.
  int kinematic_parameter_count() const { return kinematic_count_; }
  int dynamic_parameter_count() const { return dynamic_count_; }
  std::string_view name() const { return "planar2r (dynamic-sized)"; }

  Configuration configure(const JointVector& q) const { return fixed_.configure(q); }
  TaskVector forward_kinematics(const Configuration& k, const KinematicParameters& th) const {
    return fixed_.forward_kinematics(k, fixed(th));
  }
  Eigen::Matrix<double, kTask, kJoints> joint_origins(const Configuration& k,
                                                      const KinematicParameters& th) const {
    return fixed_.joint_origins(k, fixed(th));
  }
  Jacobian jacobian(const Configuration& k, const KinematicParameters& th) const {
    return fixed_.jacobian(k, fixed(th));
  }
  TaskVector jacobian_derivative_times_velocity(const Configuration& k, const JointVector& qd,
                                                const KinematicParameters& th) const {
    return fixed_.jacobian_derivative_times_velocity(k, qd, fixed(th));
  }
  JointMatrix inertia(const Configuration& k, const DynamicParameters& th) const {
    return fixed_.inertia(k, fixed(th));
  }
  JointVector coriolis_times_velocity(const Configuration& k, const JointVector& qd,
                                      const DynamicParameters& th) const {
    return fixed_.coriolis_times_velocity(k, qd, fixed(th));
  }
  JointVector gravity(const Configuration& k, const DynamicParameters& th) const {
    return fixed_.gravity(k, fixed(th));
  }
  DynamicRegressor dynamic_regressor(const Configuration& k, const JointVector& qd,
                                     const JointVector& qdd) const {
    return fixed_.dynamic_regressor(k, qd, qdd);
  }
  ContactRegressor contact_regressor(const Configuration& k, const TaskVector& f) const {
    return fixed_.contact_regressor(k, f);
  }
  KinematicRegressor kinematic_regressor(const Configuration& k, const JointVector& qd) const {
    return fixed_.kinematic_regressor(k, qd);
  }
  std::optional<JointVector> inverse_kinematics(const TaskVector& x, const KinematicParameters& th,
                                                model::Elbow elbow) const {
    return fixed_.inverse_kinematics(x, fixed(th), elbow);
  }
  // Like a generic model it has no exact inertia check and no reach: the loops check M̂0 and M at
  // every instant, as they would for it.

 private:
  static Fixed::KinematicParameters fixed(const KinematicParameters& th) { return th; }
  static Fixed::DynamicParameters fixed(const DynamicParameters& th) { return th; }

  Fixed fixed_{};
  int kinematic_count_ = Fixed::kKinematicParameters;
  int dynamic_count_ = Fixed::kDynamicParameters;
};

// The fixed-size plant, controller parameters, loop and sensors as the dynamic-sized model's,
// value for value.
inline model::Plant<DynamicSized2R> dynamic_sized(const model::Plant<model::Planar2R>& f) {
  model::Plant<DynamicSized2R> d{DynamicSized2R{}};
  d.kinematic_parameters = f.kinematic_parameters;
  d.dynamic_parameters = f.dynamic_parameters;
  d.friction = f.friction;
  d.torque_limits = f.torque_limits;
  d.saturate_torque = f.saturate_torque;
  return d;
}

template <int N, int Max, int FN>
void copy_robust_law(const control::RobustLaw<FN>& f, control::RobustLaw<N, Max>& d) {
  d.project = f.project;
  d.lower = f.lower;
  d.upper = f.upper;
  d.leakage = f.leakage;
}

inline control::ControllerParameters<DynamicSized2R> dynamic_sized(
    const control::ControllerParameters<model::Planar2R>& f) {
  control::ControllerParameters<DynamicSized2R> d{DynamicSized2R{}};
  d.potential = f.potential;
  d.tanh_scale = f.tanh_scale;
  d.proportional_gain = f.proportional_gain;
  d.derivative_gain = f.derivative_gain;
  d.impedance_inertia = f.impedance_inertia;
  d.impedance_damping = f.impedance_damping;
  d.impedance_stiffness = f.impedance_stiffness;
  d.dynamic_adaptation_gain = f.dynamic_adaptation_gain;
  d.kinematic_adaptation_gain = f.kinematic_adaptation_gain;
  d.kinematic_filter_weight = f.kinematic_filter_weight;
  d.kinematic_filter_cutoff = f.kinematic_filter_cutoff;
  d.acceleration_source = f.acceleration_source;
  d.acceleration_filter_time_constant = f.acceleration_filter_time_constant;
  d.jacobian_rate = f.jacobian_rate;
  d.initial_kinematic_estimate = f.initial_kinematic_estimate;
  d.initial_dynamic_estimate = f.initial_dynamic_estimate;
  copy_robust_law(f.robust.kinematic, d.robust.kinematic);
  copy_robust_law(f.robust.dynamic, d.robust.dynamic);
  d.robust.dead_zone = f.robust.dead_zone;
  return d;
}

inline simulation::ClosedLoop<DynamicSized2R> dynamic_sized(
    const simulation::ClosedLoop<model::Planar2R>& f) {
  return {dynamic_sized(f.plant()), dynamic_sized(f.controller().parameters()), f.environment(),
          f.desired_path()};
}

inline simulation::SensorParameters<DynamicSized2R> dynamic_sized(
    const simulation::SensorParameters<model::Planar2R>& f) {
  simulation::SensorParameters<DynamicSized2R> d;
  d.encoder_counts = f.encoder_counts;
  d.velocity_by_difference = f.velocity_by_difference;
  d.velocity_noise = f.velocity_noise;
  d.force_noise = f.force_noise;
  d.force_bias = f.force_bias;
  d.force_resolution = f.force_resolution;
  d.seed = f.seed;
  return d;
}

}  // namespace aic::test_models
