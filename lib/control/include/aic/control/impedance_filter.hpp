#pragma once
// The impedance filter of eq. (11), x_fe = F(s) f_e with F(s) = [s² M_d + s B_d + K_d]⁻¹, per
// task axis (M_d, B_d, K_d diagonal): M_d ẍ_fe + B_d ẋ_fe + K_d x_fe = f_e. Its coefficients are
// derived here once, for both of its uses: the continuous controller integrates the acceleration
// (adaptive_impedance.hpp), the sampled controller discretizes the state-space form of each axis
// exactly (sampled_controller.hpp).

#include <Eigen/Core>

namespace aic::control {

template <int M, class S = double>
class ImpedanceFilter {
 public:
  using TaskVector = Eigen::Matrix<S, M, 1>;

  // One axis in state-space form: d/dt [x_fe; ẋ_fe] = A [x_fe; ẋ_fe] + b f_e.
  struct Axis {
    Eigen::Matrix<S, 2, 2> a;  // A = [[0, 1], [−K_d/M_d, −B_d/M_d]]
    Eigen::Matrix<S, 2, 1> b;  // b = [0; 1/M_d]
  };

  ImpedanceFilter(const TaskVector& inertia, const TaskVector& damping, const TaskVector& stiffness)
      : inertia_(inertia),
        damping_(damping),
        stiffness_(stiffness),
        inverse_inertia_(inertia.cwiseInverse()) {}

  // M_d⁻¹, which eq. (19) uses too.
  const TaskVector& inverse_inertia() const { return inverse_inertia_; }

  // Eq. (11): ẍ_fe = M_d⁻¹ (f_e − B_d ẋ_fe − K_d x_fe).
  TaskVector acceleration(const TaskVector& force, const TaskVector& offset,
                          const TaskVector& offset_rate) const {
    return inverse_inertia_.cwiseProduct(force - damping_.cwiseProduct(offset_rate) -
                                         stiffness_.cwiseProduct(offset));
  }

  // Eq. (11) of axis i in state-space form.
  Axis axis(int i) const {
    Axis axis;
    axis.a << S(0.0), S(1.0), -stiffness_[i] / inertia_[i], -damping_[i] / inertia_[i];
    axis.b << S(0.0), S(1.0) / inertia_[i];
    return axis;
  }

 private:
  TaskVector inertia_;          // M_d
  TaskVector damping_;          // B_d
  TaskVector stiffness_;        // K_d
  TaskVector inverse_inertia_;  // M_d⁻¹
};

}  // namespace aic::control
