#pragma once
// The contract an arm model meets so that the controller, the closed loop and the test suite
// work with it unchanged. A model is an object (a Model/Data split): the model object is constant
// after construction (it may hold data built then, on the heap); `Configuration` is what it
// caches for one q (no heap). Every function of the contract is a const member function.
//
// The numbers of joints n and task axes m are fixed at compile time. The numbers of kinematic
// and dynamic parameters r and p may be known only at run time: then kKinematicParameters or
// kDynamicParameters is Eigen::Dynamic, kMax... bounds it, and the parameter vectors and
// regressors are Eigen matrices with that bound (inline storage: they never allocate);
// kinematic_parameter_count() and dynamic_parameter_count() give r and p. For a fixed-size model
// the bound equals the count.
//
// Ownership: the true plant (Plant below) and the controller's parameters
// (control::ControllerParameters) each hold a copy of the arm object, by value; the closed loops
// hold those. A model is copied when a loop is built, never in a step; the closed forms
// (planar2r.hpp, planar2r_horizontal.hpp) are empty structs, whose copies cost nothing.

#include <Eigen/Core>
#include <concepts>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

#include "aic/model/eigen_layout.hpp"
#include "aic/model/scalar.hpp"

namespace aic::model {

// The scalar type of a model (scalar.hpp): its `Scalar`, or double for a model without one.
template <class A>
struct ScalarOf {
  using type = double;
};
template <class A>
requires requires {
  typename A::Scalar;
}
struct ScalarOf<A> {
  using type = typename A::Scalar;
};
template <class A>
using scalar_t = typename ScalarOf<A>::type;

// Which of the two inverse-kinematics solutions: the sign of the elbow joint angle.
enum class Elbow { kPositive, kNegative };

template <class A>
concept ArmModel = requires(const A& a, const typename A::Configuration& k,
                            const typename A::JointVector& q, const typename A::TaskVector& f,
                            const typename A::KinematicParameters& thk,
                            const typename A::DynamicParameters& thd) {
  { A::kJoints } -> std::convertible_to<int>;
  { A::kTask } -> std::convertible_to<int>;
  { A::kKinematicParameters } -> std::convertible_to<int>;
  { A::kDynamicParameters } -> std::convertible_to<int>;
  { A::kMaxKinematicParameters } -> std::convertible_to<int>;
  { A::kMaxDynamicParameters } -> std::convertible_to<int>;
  requires A::kJoints >
  0 && A::kTask > 0;
  requires A::kKinematicParameters == A::kMaxKinematicParameters ||
      A::kKinematicParameters == Eigen::Dynamic;
  requires A::kDynamicParameters == A::kMaxDynamicParameters ||
      A::kDynamicParameters == Eigen::Dynamic;
  requires A::kMaxKinematicParameters >
  0 && A::kMaxDynamicParameters > 0;
  { a.kinematic_parameter_count() } -> std::convertible_to<int>;
  { a.dynamic_parameter_count() } -> std::convertible_to<int>;
  { a.name() } -> std::convertible_to<std::string_view>;
  { a.configure(q) } -> std::same_as<typename A::Configuration>;
  { a.forward_kinematics(k, thk) } -> std::same_as<typename A::TaskVector>;
  { a.joint_origins(k, thk) } -> std::same_as<Eigen::Matrix<scalar_t<A>, A::kTask, A::kJoints>>;
  { a.jacobian(k, thk) } -> std::same_as<typename A::Jacobian>;
  { a.jacobian_derivative_times_velocity(k, q, thk) } -> std::same_as<typename A::TaskVector>;
  { a.inertia(k, thd) } -> std::same_as<typename A::JointMatrix>;
  { a.coriolis_times_velocity(k, q, thd) } -> std::same_as<typename A::JointVector>;
  { a.gravity(k, thd) } -> std::same_as<typename A::JointVector>;
  { a.dynamic_regressor(k, q, q) } -> std::same_as<typename A::DynamicRegressor>;
  { a.contact_regressor(k, f) } -> std::same_as<typename A::ContactRegressor>;
  { a.kinematic_regressor(k, q) } -> std::same_as<typename A::KinematicRegressor>;
  {
    a.inverse_kinematics(f, thk, Elbow::kPositive)
    } -> std::same_as<std::optional<typename A::JointVector>>;
};

// A zero vector of a model's parameter type V (KinematicParameters, DynamicParameters, or a type
// of the same size pattern) with `count` entries: of its fixed size, or of `count` when dynamic.
template <class V>
V zero_parameters(int count) {
  return V::Zero(V::SizeAtCompileTime == Eigen::Dynamic ? count : V::SizeAtCompileTime);
}

// The units of θd for traces and summaries: the model's kDynamicParameterUnits, or its
// dynamic_parameter_units() (one unit per entry, written as runs: "N m s²/rad ×3, N m ×2"), or
// "SI" when it has neither.
template <class A>
std::string dynamic_parameter_units(const A& a) {
  if constexpr (requires { A::kDynamicParameterUnits; }) {
    (void)a;
    return A::kDynamicParameterUnits;
  } else if constexpr (requires { a.dynamic_parameter_units(); }) {
    const auto& units = a.dynamic_parameter_units();
    std::string out;
    for (std::size_t i = 0; i < units.size();) {
      std::size_t j = i;
      while (j < units.size() && units[j] == units[i]) ++j;
      if (!out.empty()) out += ", ";
      out += units[i];
      if (j - i > 1) out += " ×" + std::to_string(j - i);
      i = j;
    }
    return out;
  } else {
    (void)a;
    return "SI";
  }
}

// k = a.configure(q), written in place by a model that has `configure(q, k)` (no copy of a large
// Configuration).
template <ArmModel A>
void configure(const A& a, const typename A::JointVector& q, typename A::Configuration& k) {
  if constexpr (requires { a.configure(q, k); }) {
    a.configure(q, k);
  } else {
    k = a.configure(q);
  }
}

// Whether `b.configure(q)` equals `a.configure(q)` for every q, so that a closed loop may
// configure once for its plant and its controller: always for a model without data (the closed
// forms), as its `same_configuration` says for a model that has one, and no otherwise.
template <ArmModel A>
bool same_configuration(const A& a, const A& b) {
  if constexpr (std::is_empty_v<A>) {
    (void)a, (void)b;
    return true;
  } else if constexpr (requires {
                         { a.same_configuration(b) } -> std::same_as<bool>;
                       }) {
    return a.same_configuration(b);
  } else {
    (void)a, (void)b;
    return false;
  }
}

// What an exact check of the positive definiteness of M(q; θd) over every q finds, for a model
// that has one (`InertiaDefiniteness inertia_definiteness(const DynamicParameters&) const`):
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
concept ExactInertiaCheck = requires(const A& a, const typename A::DynamicParameters& thd) {
  { a.inertia_definiteness(thd) } -> std::same_as<InertiaDefiniteness>;
};

// Joint friction of Section 5: viscous plus asymmetric Coulomb,
//   f_r,i = f_v,i q̇_i + f_c,i sign(q̇_i),  f_c,i = f_c+,i for q̇_i > 0 and f_c-,i for q̇_i < 0.
// Unmodelled dynamics: it acts on the plant only, never inside the controller.
template <int N, class S = double>
struct JointFriction {
  using Vector = Eigen::Matrix<S, N, 1>;
  bool enabled = false;
  Vector viscous = Vector::Zero();           // f_v (N m s/rad)
  Vector coulomb_positive = Vector::Zero();  // f_c for q̇ > 0 (N m)
  Vector coulomb_negative = Vector::Zero();  // f_c for q̇ < 0 (N m)

  Vector torque(const Vector& qd) const {
    if (!enabled) return Vector::Zero();
    Vector f;
    for (int i = 0; i < N; ++i) {
      // The sign of q̇_i as a select (scalar.hpp), per point in a lane.
      const S coulomb = select(qd[i] > S(0.0), coulomb_positive[i],
                               select(qd[i] < S(0.0), S(-coulomb_negative[i]), S(0.0)));
      f[i] = viscous[i] * qd[i] + coulomb;
    }
    return f;
  }
};

// The true plant: an arm model with its true parameters, friction and actuator limits. The arm
// is the first member, so `Plant<Arm>{arm}` builds the plant of a model without a default
// constructor; the parameter vectors start at zero with the arm's counts.
template <ArmModel Arm>
struct Plant {
  Arm arm{};
  typename Arm::KinematicParameters kinematic_parameters =
      zero_parameters<typename Arm::KinematicParameters>(arm.kinematic_parameter_count());  // θk
  typename Arm::DynamicParameters dynamic_parameters =
      zero_parameters<typename Arm::DynamicParameters>(arm.dynamic_parameter_count());  // θd
  JointFriction<Arm::kJoints, scalar_t<Arm>> friction{};
  typename Arm::JointVector torque_limits = Arm::JointVector::Zero();  // T_i (N m): |τ_i| ≤ T_i
  bool saturate_torque = true;  // clip the commanded torque to the limits
};

// τ applied = the command clipped to the plant's torque limits (when saturation is on); true if
// clipped (a mask, per point in a lane: scalar.hpp). Every plant part applies it
// (simulation/physical_plant.hpp, mujoco/plant.hpp).
template <class Arm>
mask_t<scalar_t<Arm>> saturate(const Plant<Arm>& plant, const typename Arm::JointVector& command,
                               typename Arm::JointVector& torque) {
  using S = scalar_t<Arm>;
  torque = command;
  mask_t<S> saturated(false);
  if (!plant.saturate_torque) return saturated;
  for (int i = 0; i < Arm::kJoints; ++i) {
    const S limit = plant.torque_limits[i];
    const auto above = torque[i] > limit;
    const auto below = torque[i] < -limit;
    torque[i] = select(above, limit, select(below, S(-limit), S(torque[i])));
    saturated = saturated || above || below;
  }
  return saturated;
}

}  // namespace aic::model
