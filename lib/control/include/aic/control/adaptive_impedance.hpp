#pragma once
// The adaptive impedance controller of Bonilla et al., eqs. (5), (10)-(19) and (25).
//
// The controller is a pure function of its parameters, the measurements and its own state (the
// parameter estimates and every filter state); it keeps no mutable state, so one integrator
// advances the plant and the controller together, or a sampled controller advances its state
// once a sample (sampled_controller.hpp). Its state is a contiguous block laid out by
// ControllerLayout, read through a view: the continuous loop keeps it inside the closed-loop
// state vector, the sampled loop in a discrete state of its own.
//
// The law is affine in the joint acceleration that it is given (through δ_M, eq. 25, and Y_d in
// eq. 17), so it is evaluated in two phases: `torque` returns τ = τ_0 + D q̈ with D = M̂ − M̂0,
// and `rates` returns the estimate and filter derivatives once the acceleration the controller
// uses is known (the filtered estimate α, or the exact q̈ solved with the plant). θ̂̇k (eq. 18)
// does not depend on the acceleration, so phase one computes it: the total form of Ĵ̇ q̇ needs
// it before the torque, without an algebraic loop.

#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "aic/control/first_order.hpp"
#include "aic/control/impedance_filter.hpp"
#include "aic/control/potential.hpp"
#include "aic/control/robust_adaptation.hpp"
#include "aic/model/arm_model.hpp"

namespace aic::control {

enum class AccelerationSource {
  kFiltered,  // α = s/(λ_a s + 1) q̇ replaces q̈ (Section 5.1)
  kExact,     // the true q̈, solving the algebraic loop τ ↔ q̈ (what the proof assumes)
};

// Ĵ̇ q̇ of eq. (16). The paper differentiates Ĵ(q; θ̂k) q̇ in time without saying whether the
// rate of θ̂k is part of it; the proof's derivative includes it.
enum class JacobianRate {
  kHeld,   // Ĵ̇ q̇ = J̇(q, q̇; θ̂k) q̇: the derivative along q̇ with θ̂k held
  kTotal,  // Ĵ̇ q̇ = J̇(q, q̇; θ̂k) q̇ + Y_k(q, q̇) θ̂̇k, with θ̂̇k of eq. (18)
};

// The controller's parameters, with the arm model it computes with (a copy, by value: the
// controller knows the arm's structure, only its parameters are estimated). The arm is the first
// member, so `ControllerParameters<Arm>{arm}` builds them for a model without a default
// constructor; the parameter vectors start at zero with the arm's counts.
template <model::ArmModel Arm>
struct ControllerParameters {
  using Scalar = model::scalar_t<Arm>;  // double, or the lanes of points in lockstep
  using TaskVector = typename Arm::TaskVector;
  using KinematicParameters = typename Arm::KinematicParameters;
  using DynamicParameters = typename Arm::DynamicParameters;

  Arm arm{};
  Potential potential = Potential::kPd;
  Scalar tanh_scale = 1.0;  // s (m) of the Tanh(P)D potential; 1 m is the form as printed
  TaskVector proportional_gain = TaskVector::Zero();    // K_P (diagonal)
  TaskVector derivative_gain = TaskVector::Zero();      // K_D (diagonal), condition (20)
  TaskVector impedance_inertia = TaskVector::Ones();    // M_d (diagonal)
  TaskVector impedance_damping = TaskVector::Zero();    // B_d (diagonal), condition (12)
  TaskVector impedance_stiffness = TaskVector::Zero();  // K_d (diagonal)
  DynamicParameters dynamic_adaptation_gain =
      model::zero_parameters<DynamicParameters>(arm.dynamic_parameter_count());  // Γ_d (diagonal)
  KinematicParameters kinematic_adaptation_gain =
      model::zero_parameters<KinematicParameters>(arm.kinematic_parameter_count());  // Γ_k (diag.)
  TaskVector kinematic_filter_weight = TaskVector::Zero();  // Λ_k (diagonal)
  Scalar kinematic_filter_cutoff = 1.0;                     // λ (rad/s), eq. (5)
  AccelerationSource acceleration_source = AccelerationSource::kFiltered;
  Scalar acceleration_filter_time_constant = 1.0 / 60.0;  // λ_a (s)
  JacobianRate jacobian_rate = JacobianRate::kHeld;       // Ĵ̇ q̇ in (16)
  KinematicParameters initial_kinematic_estimate =
      model::zero_parameters<KinematicParameters>(arm.kinematic_parameter_count());  // θ̂k(0)
  DynamicParameters initial_dynamic_estimate =
      model::zero_parameters<DynamicParameters>(arm.dynamic_parameter_count());  // θ̂d(0)
  // Projection, σ-modification and dead zone of (17), (18) (robust_adaptation.hpp); all off.
  RobustAdaptation<Arm::kKinematicParameters, Arm::kDynamicParameters, Arm::kMaxKinematicParameters,
                   Arm::kMaxDynamicParameters, Scalar>
      robust{};
};

// One problem of a controller's parameters: the field, named by the scenario key it comes from
// ("controller.impedance.inertia[0]"), and the rule with the value ("must be > 0, got 0").
struct ParameterProblem {
  std::string field;
  std::string message;
};

// Parameters that fail validate(): every problem, "field: message" a line in what().
class InvalidParameters : public std::invalid_argument {
 public:
  explicit InvalidParameters(std::vector<ParameterProblem> problems)
      : std::invalid_argument(text(problems)), problems_(std::move(problems)) {}
  const std::vector<ParameterProblem>& problems() const { return problems_; }

 private:
  static std::string text(const std::vector<ParameterProblem>& problems) {
    std::string out = "invalid controller parameters:";
    for (const auto& p : problems) out += "\n  " + p.field + ": " + p.message;
    return out;
  }
  std::vector<ParameterProblem> problems_;
};

namespace detail {

inline std::string number_text(double value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (ec != std::errc()) return "?";
  return std::string(buffer, end);
}

// FIELD[i], appended (not "[" + ...: GCC 12 warns falsely of that, -Wrestrict).
inline std::string indexed(const std::string& field, Eigen::Index i) {
  std::string out = field;
  out += '[';
  out += std::to_string(i);
  out += ']';
  return out;
}

enum class Rule { kFinite, kPositive, kNonnegative };

inline void check_number(double v, Rule rule, const std::string& field,
                         std::vector<ParameterProblem>& out) {
  if (!std::isfinite(v)) {
    out.push_back({field, "must be a finite number, got " + number_text(v)});
  } else if (rule == Rule::kPositive && !(v > 0.0)) {
    out.push_back({field, "must be > 0, got " + number_text(v)});
  } else if (rule == Rule::kNonnegative && !(v >= 0.0)) {
    out.push_back({field, "must be ≥ 0, got " + number_text(v)});
  }
}

template <class V>
void check_vector(const V& v, Rule rule, const std::string& field,
                  std::vector<ParameterProblem>& out) {
  for (Eigen::Index i = 0; i < v.size(); ++i) check_number(v[i], rule, indexed(field, i), out);
}

}  // namespace detail

// The checks of the parameters that the law needs to be defined, with the loader's keys and
// messages (the loader checks a scenario file by the same rules, and more: K_P > 0, K_D > 0,
// conditions (12) and (20), which a scenario must meet but the law does not need): every value
// finite; M_d, λ, λ_a and the Tanh(P)D scale s > 0; K_P, K_D, B_d, K_d, Γ_d, Γ_k, Λ_k, σ_d, σ_k and
// d_0 ≥ 0; projection bounds lower ≤ upper. Empty when the parameters are valid.
// AdaptiveImpedanceController refuses parameters that fail it (InvalidParameters), so no loop,
// sampled or stepped controller and no run starts from them.
template <class Params>
std::vector<ParameterProblem> validate(const Params& p) {
  using detail::Rule;
  std::vector<ParameterProblem> out;
  const std::string c = "controller.";
  detail::check_vector(p.proportional_gain, Rule::kNonnegative, c + "proportional_gain", out);
  detail::check_vector(p.derivative_gain, Rule::kNonnegative, c + "derivative_gain", out);
  detail::check_vector(p.impedance_inertia, Rule::kPositive, c + "impedance.inertia", out);
  detail::check_vector(p.impedance_damping, Rule::kNonnegative, c + "impedance.damping", out);
  detail::check_vector(p.impedance_stiffness, Rule::kNonnegative, c + "impedance.stiffness", out);
  detail::check_vector(p.dynamic_adaptation_gain, Rule::kNonnegative, c + "adaptation.dynamic_gain",
                       out);
  detail::check_vector(p.kinematic_adaptation_gain, Rule::kNonnegative,
                       c + "adaptation.kinematic_gain", out);
  detail::check_vector(p.kinematic_filter_weight, Rule::kNonnegative,
                       c + "adaptation.kinematic_filter_weight", out);
  detail::check_number(p.kinematic_filter_cutoff, Rule::kPositive, c + "kinematic_filter_cutoff",
                       out);
  detail::check_number(p.acceleration_filter_time_constant, Rule::kPositive,
                       c + "acceleration_filter_time_constant", out);
  detail::check_number(p.tanh_scale, Rule::kPositive, c + "tanh_scale", out);
  detail::check_vector(p.initial_kinematic_estimate, Rule::kFinite,
                       c + "initial_estimates.kinematic", out);
  detail::check_vector(p.initial_dynamic_estimate, Rule::kFinite, c + "initial_estimates.dynamic",
                       out);
  const std::string ra = c + "robust_adaptation.";
  detail::check_number(p.robust.dead_zone, Rule::kNonnegative, ra + "dead_zone", out);
  auto law = [&](const auto& l, const std::string& which) {
    detail::check_number(l.leakage, Rule::kNonnegative, ra + which + "_leakage", out);
    if (!l.project) return;
    detail::check_vector(l.lower, Rule::kFinite, ra + which + "_lower_bound", out);
    detail::check_vector(l.upper, Rule::kFinite, ra + which + "_upper_bound", out);
    for (Eigen::Index i = 0; i < std::min(l.lower.size(), l.upper.size()); ++i) {
      if (l.lower[i] > l.upper[i]) {
        std::string message = "must not exceed ";
        message += detail::indexed(ra + which + "_upper_bound", i);
        message += ": ";
        message += detail::number_text(l.lower[i]);
        message += " > ";
        message += detail::number_text(l.upper[i]);
        out.push_back({detail::indexed(ra + which + "_lower_bound", i), std::move(message)});
      }
    }
  };
  law(p.robust.dynamic, "dynamic");
  law(p.robust.kinematic, "kinematic");
  return out;
}

// The parameters, or InvalidParameters listing every problem validate() finds.
template <class Params>
const Params& require_valid(const Params& p) {
  std::vector<ParameterProblem> problems = validate(p);
  if (!problems.empty()) throw InvalidParameters(std::move(problems));
  return p;
}

// Offsets of the controller's state inside its block. Each estimate and W_k has room for the
// model's maximum count (kMax...; the count itself for a fixed-size model, so its layout has no
// gap): the offsets are compile-time constants and the block has a fixed size. A model whose r or
// p is known only at run time uses the first r (p) entries of its room; the rest stay zero (their
// rates are zero), and nothing reads them.
template <model::ArmModel Arm>
struct ControllerLayout {
  static constexpr int n = Arm::kJoints;
  static constexpr int m = Arm::kTask;
  static constexpr int r = Arm::kMaxKinematicParameters;  // room for θ̂k
  static constexpr int p = Arm::kMaxDynamicParameters;    // room for θ̂d

  static constexpr int kKinematicEstimate = 0;                       // θ̂k (r)
  static constexpr int kDynamicEstimate = kKinematicEstimate + r;    // θ̂d (p)
  static constexpr int kImpedanceOffset = kDynamicEstimate + p;      // x_fe (m), eq. (11)
  static constexpr int kImpedanceOffsetRate = kImpedanceOffset + m;  // ẋ_fe (m)
  static constexpr int kPositionLowPass = kImpedanceOffsetRate + m;  // λ/(s+λ) x (m), for z
  static constexpr int kRegressorFilter = kPositionLowPass + m;  // W_k (m×r, column-major, first)
  static constexpr int kVelocityLowPass = kRegressorFilter + m * r;  // 1/(λ_a s+1) q̇ (n), for α
  static constexpr int kSize = kVelocityLowPass + n;
};

template <model::ArmModel Arm>
class AdaptiveImpedanceController {
 public:
  static constexpr int n = Arm::kJoints;
  static constexpr int m = Arm::kTask;
  static constexpr int r = Arm::kKinematicParameters;  // or Eigen::Dynamic
  static constexpr int p = Arm::kDynamicParameters;    // or Eigen::Dynamic
  static constexpr int kMaxR = Arm::kMaxKinematicParameters;
  static constexpr int kMaxP = Arm::kMaxDynamicParameters;
  static_assert(n == m,
                "the inverse-dynamics law (16) needs a square, invertible Ĵ (Assumption 1)");
  using Scalar = model::scalar_t<Arm>;  // double, or the lanes of points in lockstep
  using Mask = model::mask_t<Scalar>;

  using Layout = ControllerLayout<Arm>;
  using Parameters = ControllerParameters<Arm>;
  using JointVector = typename Arm::JointVector;
  using TaskVector = typename Arm::TaskVector;
  using JointMatrix = typename Arm::JointMatrix;
  using Jacobian = typename Arm::Jacobian;
  using KinematicParameters = typename Arm::KinematicParameters;
  using DynamicParameters = typename Arm::DynamicParameters;
  using RegressorFilter = Eigen::Matrix<Scalar, m, r, 0, m, kMaxR>;  // W_k
  using StateBlock = Eigen::Matrix<Scalar, Layout::kSize, 1>;
  using StateView = Eigen::Map<const StateBlock>;  // the controller's block of a state vector
  using RateView = Eigen::Map<StateBlock>;         // the same block of its derivative

  // What the controller measures: joint position and velocity, the task position x (used only by
  // the filtered kinematics z, eq. 5) and the contact force f_e.
  struct Measurement {
    JointVector q;
    JointVector qd;
    TaskVector x;
    TaskVector contact_force;
  };

  // The desired path at the same instant: x_d, ẋ_d, ẍ_d.
  struct Reference {
    TaskVector position;
    TaskVector velocity;
    TaskVector acceleration;
  };

  // Everything phase one computes; phase two and the logs read it.
  struct Law {
    typename Arm::Configuration configuration;
    TaskVector impedance_error;                // ξ̃ = x_d − x − x_fe, eq. (10)
    TaskVector impedance_error_rate;           // ζ̂ = ẋ_d − Ĵ q̇ − ẋ_fe
    TaskVector impedance_offset_acceleration;  // ẍ_fe, eq. (11)
    TaskVector potential_gradient;             // ∇U_P(ξ̃)
    TaskVector command_acceleration;           // a, eq. (19)
    JointVector torque_base;                   // τ_0: eq. (16) without δ_M
    JointMatrix acceleration_gain;             // D = M̂ − M̂0, so that δ_M = D q̈ (eq. 25)
    JointMatrix initial_inertia;               // M̂0 = M(q; θ̂d(0))
    Jacobian estimated_jacobian;               // Ĵ = J(q; θ̂k)
    TaskVector jacobian_rate_times_velocity;   // Ĵ̇ q̇ as eq. (16) uses it (held or total)
    JointVector adaptation_direction;  // ω = (Ĵ M̂0⁻¹)ᵀ M_d [ξ̃ + ζ̂], shared by (17), (18)
    KinematicParameters kinematic_estimate_rate;  // θ̂̇k, eq. (18)
    Mask adapting = Mask(true);  // ‖ξ̃ + ζ̂‖ outside the dead zone (always, without one)
    JointVector filtered_acceleration;  // α = (q̇ − low-pass q̇)/λ_a
  };

  // Throws InvalidParameters when the parameters fail validate(), std::invalid_argument when a
  // parameter vector's length is not the arm's count (it can differ only for a model whose r or
  // p is known at run time).
  explicit AdaptiveImpedanceController(const Parameters& params)
      : params_(checked(params)),
        kinematic_filter_(params.kinematic_filter_cutoff),
        velocity_filter_(params.acceleration_filter_time_constant),
        impedance_filter_(params.impedance_inertia, params.impedance_damping,
                          params.impedance_stiffness) {}

  const Parameters& parameters() const { return params_; }
  // The arm model the law computes with (the parameters' copy).
  const Arm& arm() const { return params_.arm; }
  // r and p: constants for a fixed-size model, the arm's run-time counts otherwise.
  int kinematic_count() const {
    if constexpr (r == Eigen::Dynamic) {
      return params_.arm.kinematic_parameter_count();
    } else {
      return r;
    }
  }
  int dynamic_count() const {
    if constexpr (p == Eigen::Dynamic) {
      return params_.arm.dynamic_parameter_count();
    } else {
      return p;
    }
  }
  // θ̂k, θ̂d and W_k of a controller block (a StateView, a RateView or a segment of a state).
  template <class Block>
  auto kinematic_estimate(Block&& block) const {
    return block.template segment<r>(Layout::kKinematicEstimate, kinematic_count());
  }
  template <class Block>
  auto dynamic_estimate(Block&& block) const {
    return block.template segment<p>(Layout::kDynamicEstimate, dynamic_count());
  }
  Eigen::Map<const RegressorFilter> regressor_filter(const Scalar* block) const {
    return {block + Layout::kRegressorFilter, m, kinematic_count()};
  }
  Eigen::Map<RegressorFilter> regressor_filter(Scalar* block) const {
    return {block + Layout::kRegressorFilter, m, kinematic_count()};
  }
  // λ/(s + λ) of eq. (5), for the position filter of z and for W_k.
  const BasicCutoffLowPass<Scalar>& kinematic_filter() const { return kinematic_filter_; }
  // 1/(λ_a s + 1), whose rate is α.
  const BasicTimeConstantLowPass<Scalar>& velocity_filter() const { return velocity_filter_; }
  // F(s) of eq. (11).
  const ImpedanceFilter<m, Scalar>& impedance_filter() const { return impedance_filter_; }

  // Initial controller state: θ̂(0) from the parameters, zero impedance filter and W_k, z(0) = 0
  // (the position low-pass starts at x(0)), α(0) = 0 (the velocity low-pass starts at q̇(0)).
  StateBlock initial_state(const TaskVector& x0, const JointVector& qd0) const {
    StateBlock s = StateBlock::Zero();
    kinematic_estimate(s) = params_.initial_kinematic_estimate;
    dynamic_estimate(s) = params_.initial_dynamic_estimate;
    s.template segment<m>(Layout::kPositionLowPass) = x0;
    s.template segment<n>(Layout::kVelocityLowPass) = qd0;
    return s;
  }

  // Phase one: τ = τ_0 + D q̈, eq. (16) with (19) and (25), with the filtered kinematics of
  // eq. (5) read from the state: W_k its regressor filter, z = λ (x − its position low-pass).
  void torque(const Measurement& y, const Reference& ref, const StateView& s, Law& law) const {
    model::configure(params_.arm, y.q, law.configuration);
    torque_configured(y, ref, s, law);
  }

  // The same with `law.configuration` already holding arm().configure(y.q): the continuous loop
  // configures q once for its plant and the controller when their arms configure alike
  // (model::same_configuration).
  void torque_configured(const Measurement& y, const Reference& ref, const StateView& s,
                         Law& law) const {
    const Eigen::Map<const RegressorFilter> w_k = regressor_filter(s.data());
    // Eq. (5): z = λ s/(λ + s) x = λ (x − low-pass x), W_k = λ/(λ + s) Y_k.
    const TaskVector z =
        kinematic_filter_.rate(y.x, s.template segment<m>(Layout::kPositionLowPass));
    phase_one(y, ref, s, w_k, z, law);
  }

  // The same with W_k and z of eq. (5) given: a sampled controller forms them from its filter
  // states and the sample (sampled_controller.hpp).
  template <class W>
  void torque(const Measurement& y, const Reference& ref, const StateView& s,
              const Eigen::MatrixBase<W>& w_k, const TaskVector& z, Law& law) const {
    model::configure(params_.arm, y.q, law.configuration);
    phase_one(y, ref, s, w_k, z, law);
  }

 private:
  // Phase one at the configuration `law.configuration` of y.q, with W_k and z of eq. (5).
  template <class W>
  void phase_one(const Measurement& y, const Reference& ref, const StateView& s,
                 const Eigen::MatrixBase<W>& w_k, const TaskVector& z, Law& law) const {
    const Arm& arm = params_.arm;
    const KinematicParameters theta_k = kinematic_estimate(s);
    const DynamicParameters theta_d = dynamic_estimate(s);
    const TaskVector x_fe = s.template segment<m>(Layout::kImpedanceOffset);
    const TaskVector xd_fe = s.template segment<m>(Layout::kImpedanceOffsetRate);

    const auto& k = law.configuration;

    // Impedance filter F(s) = [s² M_d + s B_d + K_d]⁻¹ acting on f_e, eq. (11).
    law.impedance_offset_acceleration =
        impedance_filter_.acceleration(y.contact_force, x_fe, xd_fe);

    law.estimated_jacobian = arm.jacobian(k, theta_k);
    // Impedance error, eq. (10), and its estimated rate ζ̂ (text after eq. 18).
    law.impedance_error = ref.position - y.x - x_fe;
    law.impedance_error_rate = ref.velocity - law.estimated_jacobian * y.qd - xd_fe;

    law.potential_gradient = potential_gradient<m>(params_.potential, params_.proportional_gain,
                                                   law.impedance_error, params_.tanh_scale);
    // Eq. (19).
    law.command_acceleration = ref.acceleration - law.impedance_offset_acceleration +
                               impedance_filter_.inverse_inertia().cwiseProduct(
                                   law.potential_gradient +
                                   params_.derivative_gain.cwiseProduct(law.impedance_error_rate));

    law.initial_inertia = arm.inertia(k, params_.initial_dynamic_estimate);
    kinematic_adaptation(y, theta_k, w_k, z, law);

    // Ĵ̇ q̇ along q̇ with θ̂k held (Wang and Xie 2009); the total form adds the θ̂k-rate part. J is
    // linear in θk, so ∂/∂θk [J(q; θk) q̇] θ̂̇k = J(q; θ̂̇k) q̇ = Y_k(q, q̇) θ̂̇k (eq. 4).
    law.jacobian_rate_times_velocity = arm.jacobian_derivative_times_velocity(k, y.qd, theta_k);
    if (params_.jacobian_rate == JacobianRate::kTotal) {
      law.jacobian_rate_times_velocity +=
          arm.kinematic_regressor(k, y.qd) * law.kinematic_estimate_rate;
    }
    const JointMatrix inertia_estimate = arm.inertia(k, theta_d);
    law.acceleration_gain = inertia_estimate - law.initial_inertia;

    // Eq. (16) without δ_M: M̂0 Ĵ⁻¹ [a − Ĵ̇ q̇] + Ĉ q̇ + ĝ + Ĵᵀ f_e.
    const JointVector joint_acceleration =
        law.estimated_jacobian.inverse() *
        (law.command_acceleration - law.jacobian_rate_times_velocity);
    law.torque_base = law.initial_inertia * joint_acceleration +
                      arm.coriolis_times_velocity(k, y.qd, theta_d) + arm.gravity(k, theta_d) +
                      law.estimated_jacobian.transpose() * y.contact_force;

    law.filtered_acceleration =
        velocity_filter_.rate(y.qd, s.template segment<n>(Layout::kVelocityLowPass));
  }

 public:
  // The torque command of eq. (16) for the acceleration `qdd` the controller uses:
  // τ = τ_0 + D q̈ with δ_M = D q̈ of eq. (25).
  static JointVector command(const Law& law, const JointVector& qdd) {
    return law.torque_base + law.acceleration_gain * qdd;
  }

  // Phase two: the derivative of the controller's state, given the acceleration `qdd` that the
  // controller uses in Y_d (eq. 17): α, or the exact q̈.
  void rates(const Measurement& y, const StateView& s, const Law& law, const JointVector& qdd,
             RateView ds) const {
    const Arm& arm = params_.arm;
    const auto& k = law.configuration;
    const Eigen::Map<const RegressorFilter> w_k = regressor_filter(s.data());

    // Eq. (17): θ̂d' = Γ_d Φ_dᵀ M_d [ξ̃ + ζ̂] = Γ_d Y_dᵀ ω, switched off inside a dead zone.
    const typename Arm::DynamicRegressor y_d = arm.dynamic_regressor(k, y.qd, qdd);
    auto rate = dynamic_estimate(ds);
    if (model::any(law.adapting)) {
      rate =
          params_.dynamic_adaptation_gain.cwiseProduct(y_d.transpose() * law.adaptation_direction);
      if (!model::all(law.adapting)) {
        for (Eigen::Index i = 0; i < rate.size(); ++i)
          rate[i] = model::select(law.adapting, Scalar(rate[i]), Scalar(0.0));
      }
    } else {
      rate.setZero();
    }
    if (params_.robust.any()) {
      // With the options of robust_adaptation.hpp: σ-modification, projection.
      robust_rate(params_.robust.dynamic, params_.dynamic_adaptation_gain, dynamic_estimate(s),
                  params_.initial_dynamic_estimate, rate);
    }

    // Eq. (18), computed in phase one.
    kinematic_estimate(ds) = law.kinematic_estimate_rate;

    // Impedance filter states.
    ds.template segment<m>(Layout::kImpedanceOffset) =
        s.template segment<m>(Layout::kImpedanceOffsetRate);
    ds.template segment<m>(Layout::kImpedanceOffsetRate) = law.impedance_offset_acceleration;

    // Filter states of z, W_k and α.
    ds.template segment<m>(Layout::kPositionLowPass) =
        kinematic_filter_.rate(y.x, s.template segment<m>(Layout::kPositionLowPass));
    Eigen::Map<RegressorFilter> dw_k = regressor_filter(ds.data());
    dw_k = kinematic_filter_.rate(arm.kinematic_regressor(k, y.qd), w_k);
    ds.template segment<n>(Layout::kVelocityLowPass) = law.filtered_acceleration;
    if constexpr (r == Eigen::Dynamic || p == Eigen::Dynamic) {
      // The room past the run-time counts does not move (Layout).
      const int rc = kinematic_count();
      const int pc = dynamic_count();
      ds.segment(Layout::kKinematicEstimate + rc, kMaxR - rc).setZero();
      ds.segment(Layout::kDynamicEstimate + pc, kMaxP - pc).setZero();
      ds.segment(Layout::kRegressorFilter + m * rc, m * (kMaxR - rc)).setZero();
    }
  }

  // The projection's discrete part: θ̂k and θ̂d of a controller block clamped to their bounds after
  // a step (RK4's, or the sampled controller's Euler step); nothing without projection.
  template <class Block>
  void clamp_estimates(Block&& block) const {
    clamp_estimate(params_.robust.kinematic, kinematic_estimate(block));
    clamp_estimate(params_.robust.dynamic, dynamic_estimate(block));
  }

  // The Lyapunov function V of eq. (31) at the current state, given the true parameters:
  // V = ½ [εᵀ X ε + θ̃dᵀ Γ_d⁻¹ θ̃d + θ̃kᵀ Γ_k⁻¹ θ̃k] + U_P(ξ̃), ε = [ξ̃; ζ̂],
  // X = [[K_D, M_d], [M_d, M_d]]. A parameter with zero adaptation gain is frozen; its term is
  // left out (it is constant, and zero when the estimate is exact).
  double lyapunov(const Law& law, const StateView& s, const KinematicParameters& true_kinematics,
                  const DynamicParameters& true_dynamics) const {
    const TaskVector& xi = law.impedance_error;
    const TaskVector& zeta = law.impedance_error_rate;
    const TaskVector& kd = params_.derivative_gain;
    const TaskVector& md = params_.impedance_inertia;
    double v = 0.5 * (xi.dot(kd.cwiseProduct(xi)) + 2.0 * xi.dot(md.cwiseProduct(zeta)) +
                      zeta.dot(md.cwiseProduct(zeta)));
    const DynamicParameters ed = true_dynamics - dynamic_estimate(s);
    for (int i = 0; i < dynamic_count(); ++i) {
      if (params_.dynamic_adaptation_gain[i] > 0.0)
        v += 0.5 * ed[i] * ed[i] / params_.dynamic_adaptation_gain[i];
    }
    const KinematicParameters ek = true_kinematics - kinematic_estimate(s);
    for (int i = 0; i < kinematic_count(); ++i) {
      if (params_.kinematic_adaptation_gain[i] > 0.0)
        v += 0.5 * ek[i] * ek[i] / params_.kinematic_adaptation_gain[i];
    }
    return v +
           potential_value<m>(params_.potential, params_.proportional_gain, xi, params_.tanh_scale);
  }

  // The right-hand side of eq. (32): −ξ̃ᵀ∇U_P − ζ̂ᵀ(K_D − M_d)ζ̂ − θ̃kᵀ W_kᵀ Λ_k W_k θ̃k, which the
  // proof claims equals dV/dt under its assumptions.
  double lyapunov_rate_claimed(const Law& law, const StateView& s,
                               const KinematicParameters& true_kinematics) const {
    return lyapunov_rate_claimed(law, s, regressor_filter(s.data()), true_kinematics);
  }
  // The same with the W_k the law used given (a sampled controller's, sampled_controller.hpp).
  template <class W>
  double lyapunov_rate_claimed(const Law& law, const StateView& s, const Eigen::MatrixBase<W>& w_k,
                               const KinematicParameters& true_kinematics) const {
    const TaskVector& zeta = law.impedance_error_rate;
    const TaskVector wk_err = w_k * (true_kinematics - kinematic_estimate(s));
    return -law.impedance_error.dot(law.potential_gradient) -
           zeta.dot((params_.derivative_gain - params_.impedance_inertia).cwiseProduct(zeta)) -
           wk_err.dot(params_.kinematic_filter_weight.cwiseProduct(wk_err));
  }

 private:
  // ω of (17)-(18) and θ̂̇k of eq. (18) with the filtered kinematics W_k, z of eq. (5); neither
  // depends on the joint acceleration. Needs the law's impedance error and rate, Ĵ and M̂0, and
  // θ̂k of the state.
  template <class W>
  void kinematic_adaptation(const Measurement& y, const KinematicParameters& theta_k,
                            const Eigen::MatrixBase<W>& w_k, const TaskVector& z, Law& law) const {
    const auto& k = law.configuration;

    // Φ = Ĵ M̂0⁻¹ Y: only Φᵀ M_d [ξ̃ + ζ̂] is needed, so form ω = (Ĵ M̂0⁻¹)ᵀ M_d [ξ̃ + ζ̂] once.
    const TaskVector weighted_error =
        params_.impedance_inertia.cwiseProduct(law.impedance_error + law.impedance_error_rate);
    law.adaptation_direction = law.initial_inertia.inverse().transpose() *
                               (law.estimated_jacobian.transpose() * weighted_error);

    // With the options of robust_adaptation.hpp, the dead zone on ε = ξ̃ + ζ̂ switches off the
    // ε-driven terms of (17) and (18); without them it is always outside.
    const bool robust = params_.robust.any();
    law.adapting = robust
                       ? adapts_outside_dead_zone<m>(params_.robust.dead_zone,
                                                     law.impedance_error + law.impedance_error_rate)
                       : Mask(true);

    // Eq. (18): θ̂k' = Γ_k [Φ_eᵀ M_d [ξ̃ + ζ̂] − W_kᵀ Λ_k (W_k θ̂k − z)], the ε-driven term added
    // to the negated prediction term (in IEEE arithmetic −b + a is a − b, bit for bit).
    const typename Arm::ContactRegressor y_e = params_.arm.contact_regressor(k, y.contact_force);
    const TaskVector prediction_error = w_k * theta_k - z;
    KinematicParameters gradient =
        -(w_k.transpose() * params_.kinematic_filter_weight.cwiseProduct(prediction_error));
    if (model::all(law.adapting)) {
      gradient += y_e.transpose() * law.adaptation_direction;
    } else if (model::any(law.adapting)) {
      const KinematicParameters driven = gradient + y_e.transpose() * law.adaptation_direction;
      for (Eigen::Index i = 0; i < gradient.size(); ++i)
        gradient[i] = model::select(law.adapting, Scalar(driven[i]), Scalar(gradient[i]));
    }
    law.kinematic_estimate_rate = params_.kinematic_adaptation_gain.cwiseProduct(gradient);
    if (robust) {
      // σ-modification and projection.
      robust_rate(params_.robust.kinematic, params_.kinematic_adaptation_gain, theta_k,
                  params_.initial_kinematic_estimate, law.kinematic_estimate_rate);
    }
  }

  // The parameters, after a check that every parameter vector has the arm's count and that they
  // pass validate() (InvalidParameters otherwise).
  static const Parameters& checked(const Parameters& params) {
    // Points in lockstep are packed from parameters each checked alone (simulation/lockstep.hpp).
    if constexpr (!model::kIsLanes<Scalar>) require_valid(params);
    if constexpr (r == Eigen::Dynamic || p == Eigen::Dynamic) {
      const auto rc = static_cast<Eigen::Index>(params.arm.kinematic_parameter_count());
      const auto pc = static_cast<Eigen::Index>(params.arm.dynamic_parameter_count());
      const auto& ra = params.robust;
      const bool kinematic_ok = params.kinematic_adaptation_gain.size() == rc &&
                                params.initial_kinematic_estimate.size() == rc &&
                                (!ra.kinematic.project || (ra.kinematic.lower.size() == rc &&
                                                           ra.kinematic.upper.size() == rc));
      const bool dynamic_ok =
          params.dynamic_adaptation_gain.size() == pc &&
          params.initial_dynamic_estimate.size() == pc &&
          (!ra.dynamic.project || (ra.dynamic.lower.size() == pc && ra.dynamic.upper.size() == pc));
      if (!kinematic_ok || !dynamic_ok || rc < 1 || rc > kMaxR || pc < 1 || pc > kMaxP) {
        throw std::invalid_argument(
            "controller parameters: a kinematic (dynamic) parameter vector's length is not the "
            "arm's count r = " +
            std::to_string(rc) + " (p = " + std::to_string(pc) + ")");
      }
    }
    return params;
  }

  Parameters params_;
  BasicCutoffLowPass<Scalar> kinematic_filter_;
  BasicTimeConstantLowPass<Scalar> velocity_filter_;
  ImpedanceFilter<m, Scalar> impedance_filter_;
};

}  // namespace aic::control
