#pragma once
// Robust modifications of the gradient adaptation laws (17) and (18), all off by default (the
// paper's laws, bit for bit). Each is implemented once here; the controller applies them to the
// rates it returns (adaptive_impedance.hpp), so the continuous loop (RK4) and the sampled
// controller (forward Euler) use the same laws. With θ̂ the estimate, Γ its (diagonal) gain and
// g the paper's gradient term (θ̂̇ = Γ g in (17), (18)):
//
// - dead zone (Peterson and Narendra 1982; Ioannou and Sun 1996, ch. 8): the terms driven by
//   the error ε = ξ̃ + ζ̂ (all of (17), the Φ_eᵀ M_d ε term of (18)) are switched off while
//   ‖ε‖ ≤ d_0: g_ε → 0 if ‖ε‖ ≤ d_0, g_ε otherwise. The prediction-error term
//   −W_kᵀ Λ_k (W_k θ̂k − z) of (18) is a gradient law on another error and stays.
// - σ-modification, fixed leakage (Ioannou and Kokotović 1983; Ioannou and Sun 1996, ch. 8),
//   towards the initial estimate θ̂0 = θ̂(0) (the prior):
//   θ̂̇ = Γ g − σ Γ (θ̂ − θ̂0).
// - projection onto a box [l, u] (Ioannou and Sun 1996, ch. 8, parameter projection; for a
//   diagonal Γ and the constraints l_i ≤ θ̂_i ≤ u_i the gradient projection Γg − Γ∇c ∇cᵀ Γg /
//   (∇cᵀ Γ ∇c) of an active constraint c reduces to zeroing that component):
//   θ̂̇_i = 0 if (θ̂_i ≥ u_i and ρ_i > 0) or (θ̂_i ≤ l_i and ρ_i < 0), ρ_i otherwise, with ρ the
//   rate after the two modifications above. Applied last, so no modification pushes θ̂ out.
//   A discrete or multistage integrator can still step past a bound from inside (RK4's stages,
//   forward Euler's one step); the state is therefore clamped to [l, u] after every step of
//   either loop (`clamp_estimates`), which makes θ̂ ∈ [l, u] hold at every step's end by
//   construction. RK4's intermediate stages (t + h/2, t + h) are evaluation points inside a step
//   and may lie past a bound by at most h max|θ̂̇|; there the projected rate does not point
//   further out.
//
// With θ* ∈ [l, u] the projection only adds non-positive terms to V̇ of (31), (32), and the
// leakage adds −σ θ̃ᵀ(θ̂ − θ̂0) ≤ −σ/2 ‖θ̃‖² + σ/2 ‖θ* − θ̂0‖² (Ioannou and Sun 1996, ch. 8): it
// trades the ideal-case convergence for boundedness without persistent excitation. Equations,
// choices and tests: docs/robust-adaptation.md.

#include <Eigen/Core>
#include <type_traits>

#include "aic/model/scalar.hpp"

namespace aic::control {

// The options for one estimate (θ̂d or θ̂k) of N parameters, N fixed or Eigen::Dynamic with at
// most Max (inline storage). A dynamic-sized law's bounds start empty; with projection on they
// have the estimate's size.
template <int N, int Max = N, class S = double>
struct RobustLaw {
  using Scalar = S;
  using Vector = Eigen::Matrix<S, N, 1, 0, Max, 1>;
  bool project = false;                                      // projection onto [lower, upper]
  Vector lower = Vector::Zero(N == Eigen::Dynamic ? 0 : N);  // l
  Vector upper = Vector::Zero(N == Eigen::Dynamic ? 0 : N);  // u
  S leakage = 0.0;                                           // σ ≥ 0 (0: off)
};

// The options of both laws; the dead zone is shared, since ε = ξ̃ + ζ̂ drives both.
template <int R, int P, int MaxR = R, int MaxP = P, class S = double>
struct RobustAdaptation {
  RobustLaw<R, MaxR, S> kinematic;  // θ̂k, eq. (18)
  RobustLaw<P, MaxP, S> dynamic;    // θ̂d, eq. (17)
  S dead_zone = 0.0;                // d_0 ≥ 0 on ‖ξ̃ + ζ̂‖ (0: off)

  // Whether any option is on (for points in lockstep: in any of them; the options off in a lane
  // leave its rates as they are).
  bool any() const {
    return kinematic.project || dynamic.project || model::any(kinematic.leakage > S(0.0)) ||
           model::any(dynamic.leakage > S(0.0)) || model::any(dead_zone > S(0.0));
  }
};

// Dead zone: whether the ε-driven terms adapt (‖ε‖ > d_0, or no dead zone).
template <int M, class S = double>
model::mask_t<S> adapts_outside_dead_zone(
    S dead_zone, const std::type_identity_t<Eigen::Matrix<S, M, 1>>& error) {
  return !(dead_zone > S(0.0)) || error.norm() > dead_zone;
}

// σ-modification and projection of a rate `rate` = Γ g (the dead zone already applied):
// rate − σ Γ (θ̂ − θ̂0), then projected onto the box at θ̂.
template <int N, int Max, class S, class Rate>
void robust_rate(const RobustLaw<N, Max, S>& law, const typename RobustLaw<N, Max, S>::Vector& gain,
                 const typename RobustLaw<N, Max, S>::Vector& estimate,
                 const typename RobustLaw<N, Max, S>::Vector& initial_estimate, Rate&& rate) {
  const auto leaks = law.leakage > S(0.0);
  if (model::any(leaks)) {
    for (Eigen::Index i = 0; i < estimate.size(); ++i) {
      rate[i] = model::select(
          leaks, S(rate[i] - law.leakage * (gain[i] * (estimate[i] - initial_estimate[i]))),
          S(rate[i]));
    }
  }
  if (!law.project) return;
  for (Eigen::Index i = 0; i < estimate.size(); ++i) {
    const auto held = (estimate[i] >= law.upper[i] && rate[i] > S(0.0)) ||
                      (estimate[i] <= law.lower[i] && rate[i] < S(0.0));
    rate[i] = model::select(held, S(0.0), S(rate[i]));
  }
}

// The discrete part of the projection: the estimate clamped to [l, u] after each step.
template <int N, int Max, class S, class Estimate>
void clamp_estimate(const RobustLaw<N, Max, S>& law, Estimate&& estimate) {
  if (!law.project) return;
  for (Eigen::Index i = 0; i < estimate.size(); ++i) {
    const S e = estimate[i];
    estimate[i] = model::select(e < law.lower[i], S(law.lower[i]),
                                model::select(e > law.upper[i], S(law.upper[i]), e));
  }
}

}  // namespace aic::control
