#pragma once
// Artificial potentials U_P(ξ̃) of Remark 1 and their gradients, used in eq. (19) and in the
// Lyapunov function (31). Both satisfy conditions (21)-(24).
//
// The Tanh(P)D potential as printed, ∇U_P = K_P tanh(ξ̃), has no length scale: with ξ̃ in metres
// and errors of centimetres tanh(ξ̃) ≈ ξ̃ and it acts as PD. It takes an optional scale s (m):
//   U_P = Σ_i K_P,i s² ln cosh(ξ̃_i / s),   ∇U_P = K_P s tanh(ξ̃ / s),
// so that ∇U_P is the gradient of U_P, the slope at ξ̃ = 0 is K_P for every s, the force
// saturates at K_P s, and s → ∞ gives PD (s² ln cosh(y/s) → y²/2). s = 1 m is the form as printed,
// bit for bit (y / 1 and 1 · tanh are exact).

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <type_traits>

#include "aic/model/scalar.hpp"

namespace aic::control {

enum class Potential {
  kPd,      // U_P = ½ ξ̃ᵀ K_P ξ̃, ∇U_P = K_P ξ̃ (eq. 34)
  kTanhPd,  // U_P = Σ K_P,i s² ln cosh(ξ̃_i/s), ∇U_P = K_P s tanh(ξ̃/s); s = 1 m as printed
};

// ln cosh y without overflow for large |y|.
inline double log_cosh(double y) {
  const double a = std::fabs(y);
  return a + std::log1p(std::exp(-2.0 * a)) - std::numbers::ln2;
}

template <int M, class S = double>
Eigen::Matrix<S, M, 1> potential_gradient(Potential type,
                                          const std::type_identity_t<Eigen::Matrix<S, M, 1>>& kp,
                                          const std::type_identity_t<Eigen::Matrix<S, M, 1>>& xi,
                                          S tanh_scale = 1.0) {
  if (type == Potential::kPd) return kp.cwiseProduct(xi);
  const S s = tanh_scale;
  Eigen::Matrix<S, M, 1> g;
  for (int i = 0; i < M; ++i) g[i] = kp[i] * (s * model::tanh(S(xi[i] / s)));
  return g;
}

template <int M>
double potential_value(Potential type, const Eigen::Matrix<double, M, 1>& kp,
                       const Eigen::Matrix<double, M, 1>& xi, double tanh_scale = 1.0) {
  if (type == Potential::kPd) return 0.5 * xi.dot(kp.cwiseProduct(xi));
  const double s = tanh_scale;
  double u = 0.0;
  for (int i = 0; i < M; ++i) u += kp[i] * (s * s) * log_cosh(xi[i] / s);
  return u;
}

}  // namespace aic::control
