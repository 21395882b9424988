#pragma once
// Artificial potentials U_P(ξ̃) of Remark 1 and their gradients, used in eq. (19) and in the
// Lyapunov function (31). Both satisfy conditions (21)-(24).

#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace aic::control {

enum class Potential {
  kPd,      // U_P = ½ ξ̃ᵀ K_P ξ̃, ∇U_P = K_P ξ̃ (eq. 34)
  kTanhPd,  // U_P = Σ K_P,i ln cosh ξ̃_i, ∇U_P = K_P tanh(ξ̃)
};

// ln cosh y without overflow for large |y|.
inline double log_cosh(double y) {
  const double a = std::fabs(y);
  return a + std::log1p(std::exp(-2.0 * a)) - std::numbers::ln2;
}

template <int M>
Eigen::Matrix<double, M, 1> potential_gradient(Potential type,
                                               const Eigen::Matrix<double, M, 1>& kp,
                                               const Eigen::Matrix<double, M, 1>& xi) {
  if (type == Potential::kPd) return kp.cwiseProduct(xi);
  Eigen::Matrix<double, M, 1> g;
  for (int i = 0; i < M; ++i) g[i] = kp[i] * std::tanh(xi[i]);
  return g;
}

template <int M>
double potential_value(Potential type, const Eigen::Matrix<double, M, 1>& kp,
                       const Eigen::Matrix<double, M, 1>& xi) {
  if (type == Potential::kPd) return 0.5 * xi.dot(kp.cwiseProduct(xi));
  double u = 0.0;
  for (int i = 0; i < M; ++i) u += kp[i] * log_cosh(xi[i]);
  return u;
}

}  // namespace aic::control
