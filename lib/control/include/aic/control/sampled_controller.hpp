#pragma once
// The adaptive impedance controller run at a sample period T_s: at every sample instant t_k it
// evaluates the continuous controller's law (`torque` and `rates` of adaptive_impedance.hpp,
// eqs. (16)-(19) in one place) on the samples, and advances its own state once to t_{k+1}:
//
// - the filtered kinematics z and W_k of eq. (5), by one of three discretizations (below,
//   KinematicDiscretization; the equations are in SampledKinematicFilters);
// - the velocity filter of α, 1/(λ_a s + 1), exactly with its input held over the sample
//   (zero-order hold): y_{k+1} = u_k + e^{−c T_s} (y_k − u_k) (first_order.hpp);
// - the impedance filter F(s) = [s² M_d + s B_d + K_d]⁻¹ of eq. (11), per axis, exactly with f_e
//   held: [x_fe; ẋ_fe]_{k+1} = Φ [x_fe; ẋ_fe]_k + Γ f_e,k with Φ = e^{A T_s},
//   Γ = ∫_0^{T_s} e^{A s} ds b, A and b the axis's state-space form (impedance_filter.hpp);
// - the adaptation laws, eq. (17) for θ̂d and eq. (18) for θ̂k, by forward Euler:
//   θ̂_{k+1} = θ̂_k + T_s θ̂̇(t_k), with the rates the continuous law returns at the samples
//   (with the robust options of robust_adaptation.hpp when they are on; with projection,
//   θ̂_{k+1} is then clamped to its bounds: θ̂_{k+1} = min(u, max(l, θ̂_k + T_s θ̂̇(t_k)))).
//
// The acceleration in Y_d (eq. 17) and δ_M (eq. 25) is the filtered estimate α at the sample:
// a sampled controller cannot know the plant's q̈.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <stdexcept>

#include "aic/control/adaptive_impedance.hpp"

namespace aic::control {

// e^{M} of a small fixed-size matrix by scaling and squaring of a Taylor series.
template <int N>
Eigen::Matrix<double, N, N> matrix_exponential(const Eigen::Matrix<double, N, N>& a) {
  const double norm = a.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  double scale = 1.0;
  while (norm * scale > 0.5) {
    scale *= 0.5;
    ++squarings;
  }
  const Eigen::Matrix<double, N, N> x = a * scale;
  Eigen::Matrix<double, N, N> term = Eigen::Matrix<double, N, N>::Identity();
  Eigen::Matrix<double, N, N> sum = term;
  for (int k = 1; k <= 20; ++k) {
    term = (term * x) / static_cast<double>(k);
    sum += term;
  }
  for (int i = 0; i < squarings; ++i) sum = (sum * sum).eval();
  return sum;
}

// How the sampled controller forms the filtered kinematics of eq. (5), z = λ/(s + λ) ẋ and
// W_k = λ/(s + λ) Y_k(q, q̇), at the samples. In continuous time W_k θk = z holds exactly
// (ẋ = Y_k(q, q̇) θk, eq. 4, and both filters start at zero), which is what lets eq. (18)'s
// prediction term W_k θ̂k − z drive θ̂k to θk; each scheme keeps it to a different order in T_s.
enum class KinematicDiscretization {
  kZeroOrderHold,  // exact updates, each filter's own input held: W_k θk − z = O(T_s)
  kConsistent,     // both filtered from the same interval: W_k θk − z = O(T_s²)
  kForwardEuler,   // forward Euler of both filters: W_k θk − z = O(T_s)
};

// The filtered kinematics of eq. (5) at sample period T, in the controller block's two filter
// states: the position low-pass x̄ (Layout::kPositionLowPass) and the regressor low-pass W̄
// (Layout::kRegressorFilter). With e = e^{−λT}, x_k, Y_k = Y_k(q_k, q̇_k) the samples at t_k:
//
//   zoh:        x̄_{k+1} = x_k + e (x̄_k − x_k),       W̄_{k+1} = Y_k + e (W̄_k − Y_k),
//               z_k = λ (x_k − x̄_k),                   W_k = W̄_k;
//               each filter exact for its input held over [t_k, t_{k+1}]. With
//               v_k = W_k θk − z_k (ẋ = Y_k θk): v_{k+1} = e v_k + (1 − e) ẋ_k − λ (x_{k+1} − x_k)
//               = e v_k − λT² (λ ẋ + ẍ)/2 + O(T³), a mismatch of −T (λ ẋ + ẍ)/2 filtered by
//               λ/(s + λ): v → −(λT/2) ẋ + O(T²) (W_k lags Y_k's hold, z the held x).
//   euler:      x̄_{k+1} = x̄_k + λT (x_k − x̄_k),     W̄_{k+1} = W̄_k + λT (Y_k − W̄_k),
//               z_k = λ (x_k − x̄_k),                   W_k = W̄_k  (stable for λT < 2);
//               v_{k+1} = (1 − λT) v_k − λT² ẍ/2 + O(T³): v → −(T/2) ż + O(T²).
//   consistent: both filtered from the same interval, the exact update of λ/(s + λ) with, as
//               its input over [t_k, t_{k+1}], the sampled increment of x for z and the
//               trapezoid of Y_k for W_k:
//                 z_{k+1} = e z_k + (1 − e) (x_{k+1} − x_k)/T,
//                 W_{k+1} = e W_k + (1 − e) (Y_k + Y_{k+1})/2,       z_0 = 0, W_0 = 0.
//               With v_k = W_k θk − z_k: v_{k+1} = e v_k + (1 − e) [(ẋ_k + ẋ_{k+1})/2
//               − (x_{k+1} − x_k)/T] = e v_k + (1 − e) (T² x⃛/12 + O(T⁴)) (the trapezoid
//               rule's error), so v → (T²/12) z̈ + O(T⁴).
//               Realized with the zoh updates of x̄ and W̄ above, which hold the previous
//               sample, and the outputs
//                 z_k = ((1 − e)/T) (x_k − x̄_k),   W_k = ((1 + e) W̄_k + (1 − e) Y_k)/2,
//               starting from x̄_0 = x_0, W̄_0 = −((1 − e)/(1 + e)) Y_0 (so W_0 = 0): substituting
//               the updates of x̄ and W̄ into these outputs gives the two recursions above.
//               The law at t_k uses Y_k in W_k: the interval [t_{k−1}, t_k] is complete then.
template <model::ArmModel Arm>
class SampledKinematicFilters {
 public:
  using Controller = AdaptiveImpedanceController<Arm>;
  using Layout = typename Controller::Layout;
  using StateBlock = typename Controller::StateBlock;
  using RegressorFilter = typename Controller::RegressorFilter;
  using TaskVector = typename Arm::TaskVector;
  static constexpr int m = Arm::kTask;

  // W_k and z_k, what eq. (18) reads at a sample.
  struct Output {
    RegressorFilter regressor;  // W_k
    TaskVector velocity;        // z_k
  };

  // `kinematic_count`: r, the columns of W_k (Controller::kinematic_count()); it may be left
  // out for a fixed-size model only.
  SampledKinematicFilters(KinematicDiscretization scheme, double cutoff, double period,
                          int kinematic_count = Controller::r)
      : scheme_(scheme), kinematic_count_(kinematic_count) {
    if (kinematic_count < 1 || kinematic_count > Layout::r)
      throw std::invalid_argument("SampledKinematicFilters: r out of range");
    const double one_minus_e = -std::expm1(-cutoff * period);  // 1 − e^{−λT}, accurate for small λT
    switch (scheme) {
      case KinematicDiscretization::kZeroOrderHold:
        decay_ = std::exp(-cutoff * period);
        velocity_gain_ = cutoff;
        break;
      case KinematicDiscretization::kForwardEuler:
        decay_ = 1.0 - cutoff * period;
        velocity_gain_ = cutoff;
        break;
      case KinematicDiscretization::kConsistent:
        decay_ = 1.0 - one_minus_e;
        velocity_gain_ = one_minus_e / period;
        held_weight_ = (1.0 + decay_) / 2.0;
        sample_weight_ = one_minus_e / 2.0;
        break;
    }
  }

  KinematicDiscretization scheme() const { return scheme_; }
  double decay() const { return decay_; }  // e^{−λT}, or 1 − λT for euler

  // W̄_0 for the initial sample's regressor Y_0 (x̄_0 = x_0 is the continuous controller's).
  template <class Y>
  void start(const Eigen::MatrixBase<Y>& y0, StateBlock& s) const {
    Eigen::Map<RegressorFilter> w(s.data() + Layout::kRegressorFilter, m, kinematic_count_);
    if (scheme_ == KinematicDiscretization::kConsistent)
      w = -(sample_weight_ / held_weight_) * y0;
    else
      w.setZero();
  }

  // z_k and W_k from the filter states s_k and the samples x_k, Y_k.
  template <class Y>
  void output(const StateBlock& s, const TaskVector& x, const Eigen::MatrixBase<Y>& y_k,
              Output& out) const {
    const Eigen::Map<const RegressorFilter> w(s.data() + Layout::kRegressorFilter, m,
                                              kinematic_count_);
    out.velocity = velocity_gain_ * (x - s.template segment<m>(Layout::kPositionLowPass));
    if (scheme_ == KinematicDiscretization::kConsistent)
      out.regressor = held_weight_ * w + sample_weight_ * y_k;
    else
      out.regressor = w;
  }

  // The filter states s_{k+1} (into `next`) from the samples x_k, Y_k.
  template <class Y>
  void advance(const TaskVector& x, const Eigen::MatrixBase<Y>& y_k, StateBlock& next) const {
    auto position = next.template segment<m>(Layout::kPositionLowPass);
    CutoffLowPass::advance(x, decay_, position);
    Eigen::Map<RegressorFilter> w(next.data() + Layout::kRegressorFilter, m, kinematic_count_);
    CutoffLowPass::advance(y_k, decay_, w);
  }

 private:
  KinematicDiscretization scheme_;
  int kinematic_count_;  // r
  double decay_ = 0.0;
  double velocity_gain_ = 0.0;  // λ, or (1 − e)/T
  double held_weight_ = 1.0;    // (1 + e)/2 (consistent)
  double sample_weight_ = 0.0;  // (1 − e)/2 (consistent)
};

template <model::ArmModel Arm>
class SampledController {
 public:
  using Controller = AdaptiveImpedanceController<Arm>;
  using Layout = typename Controller::Layout;
  static constexpr int n = Arm::kJoints;
  static constexpr int m = Arm::kTask;
  static constexpr int r = Arm::kKinematicParameters;
  static constexpr int p = Arm::kDynamicParameters;
  using StateBlock = typename Controller::StateBlock;
  using JointVector = typename Arm::JointVector;
  using RegressorFilter = typename Controller::RegressorFilter;

  // The exact update of one axis of the impedance filter over a sample.
  struct ImpedanceAxis {
    Eigen::Matrix2d transition;  // Φ
    Eigen::Vector2d input;       // Γ
  };

  SampledController(const Controller& controller, double period,
                    KinematicDiscretization kinematics = KinematicDiscretization::kConsistent)
      : controller_(controller),
        period_(period),
        kinematics_(kinematics, controller.kinematic_filter().cutoff(), period,
                    controller.kinematic_count()) {
    velocity_decay_ = controller.velocity_filter().decay(period);
    for (int i = 0; i < m; ++i) {
      // Van Loan: e^{[[A, b], [0, 0]] T} = [[Φ, Γ], [0, 1]].
      const auto axis = controller.impedance_filter().axis(i);
      Eigen::Matrix3d aug = Eigen::Matrix3d::Zero();
      aug.template topLeftCorner<2, 2>() = axis.a;
      aug.template block<2, 1>(0, 2) = axis.b;
      const Eigen::Matrix3d e = matrix_exponential<3>(aug * period);
      impedance_[i].transition = e.template topLeftCorner<2, 2>();
      impedance_[i].input = e.template block<2, 1>(0, 2);
    }
  }

  const Controller& controller() const { return controller_; }
  double period() const { return period_; }
  const SampledKinematicFilters<Arm>& kinematic_filters() const { return kinematics_; }

  // The discrete state at t_0: the continuous controller's initial block `s` for the initial
  // joint state (q0, q̇0), with the filter states of eq. (5) this scheme starts from.
  StateBlock initial_state(StateBlock s, const JointVector& q0, const JointVector& qd0) const {
    const Arm& arm = controller_.arm();
    kinematics_.start(arm.kinematic_regressor(arm.configure(q0), qd0), s);
    return s;
  }

  // W_k and z_k that the law reads at a sample y_k with the state s_k.
  typename SampledKinematicFilters<Arm>::Output filtered_kinematics(
      const typename Controller::Measurement& y, const StateBlock& s) const {
    typename SampledKinematicFilters<Arm>::Output out;
    const Arm& arm = controller_.arm();
    kinematics_.output(s, y.x, arm.kinematic_regressor(arm.configure(y.q), y.qd), out);
    return out;
  }
  const ImpedanceAxis& impedance_axis(int i) const {
    return impedance_[static_cast<std::size_t>(i)];
  }

  // One sample at t_k: the law from the samples y_k, the reference r_k and the state s_k (into
  // `law`), the torque command τ_k of eq. (16) with α_k, and the state s_{k+1} (into `next`).
  void update(const typename Controller::Measurement& y, const typename Controller::Reference& ref,
              const StateBlock& s, typename Controller::Law& law, JointVector& torque_command,
              StateBlock& next) const {
    const typename Controller::StateView view(s.data());
    // Eq. (5) at the sample: W_k and z_k (the consistent scheme's W_k includes Y_k).
    const Arm& arm = controller_.arm();
    const RegressorFilter y_k = arm.kinematic_regressor(arm.configure(y.q), y.qd);
    typename SampledKinematicFilters<Arm>::Output filtered;
    kinematics_.output(s, y.x, y_k, filtered);
    controller_.torque(y, ref, view, filtered.regressor, filtered.velocity, law);
    torque_command = Controller::command(law, law.filtered_acceleration);
    StateBlock rate;
    controller_.rates(y, view, law, law.filtered_acceleration,
                      typename Controller::RateView(rate.data()));

    next = s;
    // Eqs. (17) and (18) by forward Euler.
    controller_.kinematic_estimate(next) += period_ * controller_.kinematic_estimate(rate);
    controller_.dynamic_estimate(next) += period_ * controller_.dynamic_estimate(rate);
    // With projection (robust_adaptation.hpp), θ̂_{k+1} is clamped to its bounds.
    controller_.clamp_estimates(next);
    // Eq. (11), exact with f_e held.
    for (int i = 0; i < m; ++i) {
      const auto& axis = impedance_[static_cast<std::size_t>(i)];
      const Eigen::Vector2d xi(s[Layout::kImpedanceOffset + i],
                               s[Layout::kImpedanceOffsetRate + i]);
      const Eigen::Vector2d xn = axis.transition * xi + axis.input * y.contact_force[i];
      next[Layout::kImpedanceOffset + i] = xn[0];
      next[Layout::kImpedanceOffsetRate + i] = xn[1];
    }
    // The filter states of eq. (5), and the velocity filter of α, exact with its input held.
    kinematics_.advance(y.x, y_k, next);
    auto velocity = next.template segment<n>(Layout::kVelocityLowPass);
    TimeConstantLowPass::advance(y.qd, velocity_decay_, velocity);
  }

 private:
  Controller controller_;
  double period_;
  SampledKinematicFilters<Arm> kinematics_;
  double velocity_decay_ = 0.0;
  std::array<ImpedanceAxis, m> impedance_{};
};

}  // namespace aic::control
