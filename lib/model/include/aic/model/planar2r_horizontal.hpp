#pragma once
// The arm of Section 5 moving in a horizontal plane, as planar rehabilitation robots do: the same
// kinematics and inertia, no gravity, so only the first three dynamic parameters remain
// (p = 3). A second model of the ArmModel contract, with another p, run by the same controller.

#include "aic/model/planar2r.hpp"

namespace aic::model {

// An empty struct, like Planar2R (its one member is the empty vertical arm), of the scalar type
// S (scalar.hpp).
template <class S = double>
struct BasicPlanar2RHorizontal {
  using Scalar = S;
  template <class T>
  using WithScalar = BasicPlanar2RHorizontal<T>;
  static constexpr int kJoints = 2;
  static constexpr int kTask = 2;
  static constexpr int kKinematicParameters = 2;  // θk = [l1, l2] (m)
  static constexpr int kDynamicParameters = 3;    // θd1..θd3 of Table 1 (N m s²/rad)
  static constexpr int kMaxKinematicParameters = kKinematicParameters;
  static constexpr int kMaxDynamicParameters = kDynamicParameters;
  static constexpr const char* kName = "planar2r_horizontal";
  static constexpr const char* kDynamicParameterUnits = "N m s^2/rad";

  using Vertical = BasicPlanar2R<S>;
  using JointVector = typename Vertical::JointVector;
  using TaskVector = typename Vertical::TaskVector;
  using JointMatrix = typename Vertical::JointMatrix;
  using Jacobian = typename Vertical::Jacobian;
  using KinematicParameters = typename Vertical::KinematicParameters;
  using DynamicParameters = Eigen::Matrix<S, kDynamicParameters, 1>;
  using DynamicRegressor = Eigen::Matrix<S, kJoints, kDynamicParameters>;
  using ContactRegressor = typename Vertical::ContactRegressor;
  using KinematicRegressor = typename Vertical::KinematicRegressor;
  using Configuration = typename Vertical::Configuration;

  static auto configuration_lane(const Configuration& k, int j) {
    return Vertical::configuration_lane(k, j);
  }

  int kinematic_parameter_count() const { return kKinematicParameters; }
  int dynamic_parameter_count() const { return kDynamicParameters; }
  std::string_view name() const { return kName; }

  Configuration configure(const JointVector& q) const { return vertical_.configure(q); }
  TaskVector forward_kinematics(const Configuration& k, const KinematicParameters& th) const {
    return vertical_.forward_kinematics(k, th);
  }
  Eigen::Matrix<S, 2, 2> joint_origins(const Configuration& k,
                                       const KinematicParameters& th) const {
    return vertical_.joint_origins(k, th);
  }
  Jacobian jacobian(const Configuration& k, const KinematicParameters& th) const {
    return vertical_.jacobian(k, th);
  }
  TaskVector jacobian_derivative_times_velocity(const Configuration& k, const JointVector& qd,
                                                const KinematicParameters& th) const {
    return vertical_.jacobian_derivative_times_velocity(k, qd, th);
  }
  JointMatrix inertia(const Configuration& k, const DynamicParameters& th) const {
    return vertical_.inertia(k, vertical(th));
  }
  // The vertical arm's exact check: M is the same matrix of θd1..θd3.
  static constexpr const char* kInertiaDiagonal = Vertical::kInertiaDiagonal;
  static constexpr const char* kInertiaSmallestDeterminant = Vertical::kInertiaSmallestDeterminant;
  InertiaDefiniteness inertia_definiteness(const DynamicParameters& th) const {
    return vertical_.inertia_definiteness(vertical(th));
  }
  JointVector coriolis_times_velocity(const Configuration& k, const JointVector& qd,
                                      const DynamicParameters& th) const {
    return vertical_.coriolis_times_velocity(k, qd, vertical(th));
  }
  // g(q) ≡ 0: gravity is normal to the plane of motion.
  JointVector gravity(const Configuration&, const DynamicParameters&) const {
    return JointVector::Zero();
  }
  // The inertial columns of the vertical arm's Y_d (eq. 8).
  DynamicRegressor dynamic_regressor(const Configuration& k, const JointVector& qd,
                                     const JointVector& qdd) const {
    return vertical_.dynamic_regressor(k, qd, qdd).template leftCols<kDynamicParameters>();
  }
  ContactRegressor contact_regressor(const Configuration& k, const TaskVector& f) const {
    return vertical_.contact_regressor(k, f);
  }
  KinematicRegressor kinematic_regressor(const Configuration& k, const JointVector& qd) const {
    return vertical_.kinematic_regressor(k, qd);
  }
  std::optional<JointVector> inverse_kinematics(const TaskVector& x, const KinematicParameters& th,
                                                Elbow elbow) const {
    return vertical_.inverse_kinematics(x, th, elbow);
  }
  using Reach = typename Vertical::Reach;
  Reach reach(const KinematicParameters& th) const { return vertical_.reach(th); }

  // θd1..θd3 of the vertical arm's formulas (physical.hpp); the payload and the link masses enter
  // only through the inertia, gravity not at all.
  static DynamicParameters dynamic_parameters(const PhysicalParameters& a) {
    return dynamic_parameters_of(a).template head<kDynamicParameters>();
  }

 private:
  [[no_unique_address]] Vertical vertical_{};  // empty: the vertical arm's closed forms
  static typename Vertical::DynamicParameters vertical(const DynamicParameters& th) {
    typename Vertical::DynamicParameters v;
    v << th, S(0.0), S(0.0);
    return v;
  }
};

using Planar2RHorizontal = BasicPlanar2RHorizontal<double>;

}  // namespace aic::model
