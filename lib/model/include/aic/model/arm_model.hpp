#pragma once
// The contract an arm model meets so that the controller, the closed loop and the test suite
// work with it unchanged. A model is a stateless type: dimensions, Eigen types and static
// functions of a precomputed Configuration (whatever the model wants to cache for one q).

#include <Eigen/Core>
#include <concepts>
#include <optional>

namespace aic::model {

// Which of the two inverse-kinematics solutions: the sign of the elbow joint angle.
enum class Elbow { kPositive, kNegative };

template <class A>
concept ArmModel = requires(const typename A::Configuration& k, const typename A::JointVector& q,
                            const typename A::TaskVector& f,
                            const typename A::KinematicParameters& thk,
                            const typename A::DynamicParameters& thd) {
  { A::kJoints } -> std::convertible_to<int>;
  { A::kTask } -> std::convertible_to<int>;
  { A::kKinematicParameters } -> std::convertible_to<int>;
  { A::kDynamicParameters } -> std::convertible_to<int>;
  { A::configure(q) } -> std::same_as<typename A::Configuration>;
  { A::forward_kinematics(k, thk) } -> std::same_as<typename A::TaskVector>;
  { A::jacobian(k, thk) } -> std::same_as<typename A::Jacobian>;
  { A::jacobian_derivative_times_velocity(k, q, thk) } -> std::same_as<typename A::TaskVector>;
  { A::inertia(k, thd) } -> std::same_as<typename A::JointMatrix>;
  { A::coriolis_times_velocity(k, q, thd) } -> std::same_as<typename A::JointVector>;
  { A::gravity(k, thd) } -> std::same_as<typename A::JointVector>;
  { A::dynamic_regressor(k, q, q) } -> std::same_as<typename A::DynamicRegressor>;
  { A::contact_regressor(k, f) } -> std::same_as<typename A::ContactRegressor>;
  { A::kinematic_regressor(k, q) } -> std::same_as<typename A::KinematicRegressor>;
  {
    A::inverse_kinematics(f, thk, Elbow::kPositive)
    } -> std::same_as<std::optional<typename A::JointVector>>;
};

// What an exact check of the positive definiteness of M(q; θd) over every q finds, for a model
// that has one (`static InertiaDefiniteness inertia_definiteness(const DynamicParameters&)`):
// M(q; θd) is positive definite for every q iff `diagonal` > 0 and `smallest_determinant` > 0.
// The controller inverts M̂0 = M(q; θ̂d(0)) and the plant M(q; θd) at every instant; with such a
// check the loader refuses a θ̂d(0) or θd that would make either singular anywhere, and the run
// loop checks neither (closed_loop.hpp checks them at every step for a model without one).
struct InertiaDefiniteness {
  double diagonal = 0.0;  // the diagonal entry the criterion uses (M22 = θd3, planar2r)
  double smallest_determinant = 0.0;  // min over q of det M(q; θd)
  bool everywhere() const { return diagonal > 0.0 && smallest_determinant > 0.0; }
};

template <class A>
concept ExactInertiaCheck = requires(const typename A::DynamicParameters& thd) {
  { A::inertia_definiteness(thd) } -> std::same_as<InertiaDefiniteness>;
};

// Joint friction of Section 5: viscous plus asymmetric Coulomb,
//   f_r,i = f_v,i q̇_i + f_c,i sign(q̇_i),  f_c,i = f_c+,i for q̇_i > 0 and f_c-,i for q̇_i < 0.
// Unmodelled dynamics: it acts on the plant only, never inside the controller.
template <int N>
struct JointFriction {
  using Vector = Eigen::Matrix<double, N, 1>;
  bool enabled = false;
  Vector viscous = Vector::Zero();           // f_v (N m s/rad)
  Vector coulomb_positive = Vector::Zero();  // f_c for q̇ > 0 (N m)
  Vector coulomb_negative = Vector::Zero();  // f_c for q̇ < 0 (N m)

  Vector torque(const Vector& qd) const {
    if (!enabled) return Vector::Zero();
    Vector f;
    for (int i = 0; i < N; ++i) {
      const double coulomb =
          qd[i] > 0.0 ? coulomb_positive[i] : (qd[i] < 0.0 ? -coulomb_negative[i] : 0.0);
      f[i] = viscous[i] * qd[i] + coulomb;
    }
    return f;
  }
};

// The true plant: an arm model with its true parameters, friction and actuator limits.
template <ArmModel Arm>
struct Plant {
  typename Arm::KinematicParameters kinematic_parameters;  // θk
  typename Arm::DynamicParameters dynamic_parameters;      // θd
  JointFriction<Arm::kJoints> friction;
  typename Arm::JointVector torque_limits;  // T_i (N m), symmetric: |τ_i| ≤ T_i
  bool saturate_torque = true;              // clip the commanded torque to the limits
};

}  // namespace aic::model
