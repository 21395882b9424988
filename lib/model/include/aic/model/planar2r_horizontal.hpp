#pragma once
// The arm of Section 5 moving in a horizontal plane, as planar rehabilitation robots do: the same
// kinematics and inertia, no gravity, so only the first three dynamic parameters remain
// (p = 3). A second model of the ArmModel contract, with another p, run by the same controller.

#include "aic/model/planar2r.hpp"

namespace aic::model {

struct Planar2RHorizontal {
  static constexpr int kJoints = 2;
  static constexpr int kTask = 2;
  static constexpr int kKinematicParameters = 2;  // θk = [l1, l2] (m)
  static constexpr int kDynamicParameters = 3;    // θd1..θd3 of Table 1 (N m s²/rad)
  static constexpr const char* kName = "planar2r_horizontal";
  static constexpr const char* kDynamicParameterUnits = "N m s^2/rad";

  using Vertical = Planar2R;
  using JointVector = Vertical::JointVector;
  using TaskVector = Vertical::TaskVector;
  using JointMatrix = Vertical::JointMatrix;
  using Jacobian = Vertical::Jacobian;
  using KinematicParameters = Vertical::KinematicParameters;
  using DynamicParameters = Eigen::Matrix<double, kDynamicParameters, 1>;
  using DynamicRegressor = Eigen::Matrix<double, kJoints, kDynamicParameters>;
  using ContactRegressor = Vertical::ContactRegressor;
  using KinematicRegressor = Vertical::KinematicRegressor;
  using Configuration = Vertical::Configuration;

  static Configuration configure(const JointVector& q) { return Vertical::configure(q); }
  static TaskVector forward_kinematics(const Configuration& k, const KinematicParameters& th) {
    return Vertical::forward_kinematics(k, th);
  }
  static Jacobian jacobian(const Configuration& k, const KinematicParameters& th) {
    return Vertical::jacobian(k, th);
  }
  static TaskVector jacobian_derivative_times_velocity(const Configuration& k,
                                                       const JointVector& qd,
                                                       const KinematicParameters& th) {
    return Vertical::jacobian_derivative_times_velocity(k, qd, th);
  }
  static JointMatrix inertia(const Configuration& k, const DynamicParameters& th) {
    return Vertical::inertia(k, vertical(th));
  }
  // The vertical arm's exact check: M is the same matrix of θd1..θd3.
  static constexpr const char* kInertiaDiagonal = Vertical::kInertiaDiagonal;
  static constexpr const char* kInertiaSmallestDeterminant = Vertical::kInertiaSmallestDeterminant;
  static InertiaDefiniteness inertia_definiteness(const DynamicParameters& th) {
    return Vertical::inertia_definiteness(vertical(th));
  }
  static JointVector coriolis_times_velocity(const Configuration& k, const JointVector& qd,
                                             const DynamicParameters& th) {
    return Vertical::coriolis_times_velocity(k, qd, vertical(th));
  }
  // g(q) ≡ 0: gravity is normal to the plane of motion.
  static JointVector gravity(const Configuration&, const DynamicParameters&) {
    return JointVector::Zero();
  }
  // The inertial columns of the vertical arm's Y_d (eq. 8).
  static DynamicRegressor dynamic_regressor(const Configuration& k, const JointVector& qd,
                                            const JointVector& qdd) {
    return Vertical::dynamic_regressor(k, qd, qdd).leftCols<kDynamicParameters>();
  }
  static ContactRegressor contact_regressor(const Configuration& k, const TaskVector& f) {
    return Vertical::contact_regressor(k, f);
  }
  static KinematicRegressor kinematic_regressor(const Configuration& k, const JointVector& qd) {
    return Vertical::kinematic_regressor(k, qd);
  }
  static std::optional<JointVector> inverse_kinematics(const TaskVector& x,
                                                       const KinematicParameters& th, Elbow elbow) {
    return Vertical::inverse_kinematics(x, th, elbow);
  }
  using Reach = Vertical::Reach;
  static Reach reach(const KinematicParameters& th) { return Vertical::reach(th); }

  // θd1..θd3 of the vertical arm's formulas (physical.hpp); the payload and the link masses enter
  // only through the inertia, gravity not at all.
  static DynamicParameters dynamic_parameters(const PhysicalParameters& a) {
    return dynamic_parameters_of(a).head<kDynamicParameters>();
  }

 private:
  static Vertical::DynamicParameters vertical(const DynamicParameters& th) {
    Vertical::DynamicParameters v;
    v << th, 0.0, 0.0;
    return v;
  }
};

}  // namespace aic::model
