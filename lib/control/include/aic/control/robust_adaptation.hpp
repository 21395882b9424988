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

namespace aic::control {

// The options for one estimate (θ̂d or θ̂k) of N parameters, N fixed or Eigen::Dynamic with at
// most Max (inline storage). A dynamic-sized law's bounds start empty; with projection on they
// have the estimate's size.
template <int N, int Max = N>
struct RobustLaw {
  using Vector = Eigen::Matrix<double, N, 1, 0, Max, 1>;
  bool project = false;                                      // projection onto [lower, upper]
  Vector lower = Vector::Zero(N == Eigen::Dynamic ? 0 : N);  // l
  Vector upper = Vector::Zero(N == Eigen::Dynamic ? 0 : N);  // u
  double leakage = 0.0;                                      // σ ≥ 0 (0: off)
};

// The options of both laws; the dead zone is shared, since ε = ξ̃ + ζ̂ drives both.
template <int R, int P, int MaxR = R, int MaxP = P>
struct RobustAdaptation {
  RobustLaw<R, MaxR> kinematic;  // θ̂k, eq. (18)
  RobustLaw<P, MaxP> dynamic;    // θ̂d, eq. (17)
  double dead_zone = 0.0;        // d_0 ≥ 0 on ‖ξ̃ + ζ̂‖ (0: off)

  bool any() const {
    return kinematic.project || dynamic.project || kinematic.leakage > 0.0 ||
           dynamic.leakage > 0.0 || dead_zone > 0.0;
  }
};

// Dead zone: whether the ε-driven terms adapt (‖ε‖ > d_0, or no dead zone).
template <int M>
bool adapts_outside_dead_zone(double dead_zone, const Eigen::Matrix<double, M, 1>& error) {
  return !(dead_zone > 0.0) || error.norm() > dead_zone;
}

// σ-modification and projection of a rate `rate` = Γ g (the dead zone already applied):
// rate − σ Γ (θ̂ − θ̂0), then projected onto the box at θ̂.
template <int N, int Max, class Rate>
void robust_rate(const RobustLaw<N, Max>& law, const typename RobustLaw<N, Max>::Vector& gain,
                 const typename RobustLaw<N, Max>::Vector& estimate,
                 const typename RobustLaw<N, Max>::Vector& initial_estimate, Rate&& rate) {
  if (law.leakage > 0.0) rate -= law.leakage * gain.cwiseProduct(estimate - initial_estimate);
  if (!law.project) return;
  for (Eigen::Index i = 0; i < estimate.size(); ++i) {
    if ((estimate[i] >= law.upper[i] && rate[i] > 0.0) ||
        (estimate[i] <= law.lower[i] && rate[i] < 0.0)) {
      rate[i] = 0.0;
    }
  }
}

// θ̂ clamped to [l, u] after a step (the projection's discrete part); nothing when off. A NaN
// stays NaN (the comparisons are false), so a divergence is never hidden by the clamp.
template <int N, int Max, class Estimate>
void clamp_estimate(const RobustLaw<N, Max>& law, Estimate&& estimate) {
  if (!law.project) return;
  for (Eigen::Index i = 0; i < estimate.size(); ++i) {
    if (estimate[i] < law.lower[i]) {
      estimate[i] = law.lower[i];
    } else if (estimate[i] > law.upper[i]) {
      estimate[i] = law.upper[i];
    }
  }
}

}  // namespace aic::control
