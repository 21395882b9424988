#pragma once
// The adaptive impedance controller run at a sample period T_s: at every sample instant t_k it
// evaluates the continuous controller's law (`torque` and `rates` of adaptive_impedance.hpp,
// eqs. (16)-(19) in one place) on the samples, and advances its own state once to t_{k+1}:
//
// - the linear filters, with their inputs held over the sample (zero-order hold), exactly:
//   the position filter of z and the regressor filter W_k of eq. (5), λ/(s + λ), and the velocity
//   filter of α, 1/(λ_a s + 1): y_{k+1} = u_k + e^{−c T_s} (y_k − u_k) (first_order.hpp);
//   the impedance filter F(s) = [s² M_d + s B_d + K_d]⁻¹ of eq. (11), per axis
//   [x_fe; ẋ_fe]_{k+1} = Φ [x_fe; ẋ_fe]_k + Γ f_e,k with Φ = e^{A T_s}, Γ = ∫_0^{T_s} e^{A s} ds b,
//   A = [[0, 1], [−K_d/M_d, −B_d/M_d]], b = [0; 1/M_d];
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

  SampledController(const Controller& controller, double period)
      : controller_(controller), period_(period) {
    const auto& prm = controller.parameters();
    kinematic_decay_ = controller.kinematic_filter().decay(period);
    velocity_decay_ = controller.velocity_filter().decay(period);
    for (int i = 0; i < m; ++i) {
      // Van Loan: e^{[[A, b], [0, 0]] T} = [[Φ, Γ], [0, 1]].
      Eigen::Matrix3d aug = Eigen::Matrix3d::Zero();
      aug(0, 1) = 1.0;
      aug(1, 0) = -prm.impedance_stiffness[i] / prm.impedance_inertia[i];
      aug(1, 1) = -prm.impedance_damping[i] / prm.impedance_inertia[i];
      aug(1, 2) = 1.0 / prm.impedance_inertia[i];
      const Eigen::Matrix3d e = matrix_exponential<3>(aug * period);
      impedance_[i].transition = e.template topLeftCorner<2, 2>();
      impedance_[i].input = e.template block<2, 1>(0, 2);
    }
  }

  const Controller& controller() const { return controller_; }
  double period() const { return period_; }
  const ImpedanceAxis& impedance_axis(int i) const {
    return impedance_[static_cast<std::size_t>(i)];
  }

  // One sample at t_k: the law from the samples y_k, the reference r_k and the state s_k (into
  // `law`), the torque command τ_k of eq. (16) with α_k, and the state s_{k+1} (into `next`).
  void update(const typename Controller::Measurement& y, const typename Controller::Reference& ref,
              const StateBlock& s, typename Controller::Law& law, JointVector& torque_command,
              StateBlock& next) const {
    const typename Controller::StateView view(s.data());
    controller_.torque(y, ref, view, law);
    torque_command = Controller::command(law, law.filtered_acceleration);
    StateBlock rate;
    controller_.rates(y, view, law, law.filtered_acceleration,
                      typename Controller::RateView(rate.data()));

    next = s;
    // Eqs. (17) and (18) by forward Euler.
    next.template segment<r>(Layout::kKinematicEstimate) +=
        period_ * rate.template segment<r>(Layout::kKinematicEstimate);
    next.template segment<p>(Layout::kDynamicEstimate) +=
        period_ * rate.template segment<p>(Layout::kDynamicEstimate);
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
    // Eq. (5) filters and the velocity filter of α, exact with their inputs held.
    auto position = next.template segment<m>(Layout::kPositionLowPass);
    CutoffLowPass::advance(y.x, kinematic_decay_, position);
    Eigen::Map<RegressorFilter> w_k(next.data() + Layout::kRegressorFilter);
    const RegressorFilter y_k = Arm::kinematic_regressor(law.configuration, y.qd);
    CutoffLowPass::advance(y_k, kinematic_decay_, w_k);
    auto velocity = next.template segment<n>(Layout::kVelocityLowPass);
    TimeConstantLowPass::advance(y.qd, velocity_decay_, velocity);
  }

 private:
  Controller controller_;
  double period_;
  double kinematic_decay_ = 0.0;
  double velocity_decay_ = 0.0;
  std::array<ImpedanceAxis, m> impedance_{};
};

}  // namespace aic::control
