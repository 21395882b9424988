#pragma once
// When the run loop calls a matrix singular: the inverse of Ĵ in eq. (16) and of M − M̂ + M̂0 in
// the exact-acceleration loop (closed_loop.hpp).

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <optional>

#include "aic/model/scalar.hpp"

namespace aic::model {

// A scale-free measure of how far a square matrix is from singular:
//   |det A| / (‖A‖_F² / n)^(n/2),
// which is 1 for a multiple of an orthogonal matrix, 0 for a singular one, and for a 2×2 matrix
// with singular values σ1 ≥ σ2 equals 2 σ1 σ2 / (σ1² + σ2²) ≈ 2/κ(A) when the condition number
// κ = σ1/σ2 is large. It never exceeds 1 (Hadamard's inequality with the AM-GM inequality).
// Computed on A / max|a_ij|, so that it neither overflows nor underflows; NaN when A has a
// non-finite entry (no judgement: the run's divergence check reports such a state).
template <int N>
double relative_determinant(const Eigen::Matrix<double, N, N>& a) {
  const double largest = a.cwiseAbs().maxCoeff();
  if (!std::isfinite(largest)) return std::numeric_limits<double>::quiet_NaN();
  if (largest == 0.0) return 0.0;
  const Eigen::Matrix<double, N, N> b = a / largest;
  const double scale = b.squaredNorm() / N;
  double power = 1.0;
  for (int i = 0; i < N / 2; ++i) power *= scale;
  if (N % 2 == 1) power *= std::sqrt(scale);
  return std::fabs(b.determinant()) / power;
}

// A matrix whose relative determinant is below this is singular for the run loop (run.hpp): for
// a 2×2 matrix, a condition number above about 2·10⁶. The paper's runs stay above 0.15 (Ĵ).
inline constexpr double kSingularRelativeDeterminant = 1e-6;

// True when A is certainly not singular for the run loop, by a test cheap enough for every step
// (no scaling, no division): for a 2×2 matrix with ‖A‖_F² a normal number far from overflow and
// underflow, |det A| > k ‖A‖_F² says that the relative determinant 2|det A|/‖A‖_F² exceeds 2k,
// and the rounding of those few products (a few ulps of ‖A‖_F²) cannot carry a matrix below k
// across that margin. False says nothing: relative_determinant decides then.
// For points in lockstep, one answer per lane.
template <int N, class S = double>
mask_t<S> clearly_regular(const Eigen::Matrix<S, N, N>& a) {
  if constexpr (N == 2) {
    const S frobenius2 = a.squaredNorm();
    const auto normal = frobenius2 > S(1e-280) && frobenius2 < S(1e280);
    if (!any(normal)) return mask_t<S>(false);
    const S det = a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0);
    return normal && fabs(det) > S(kSingularRelativeDeterminant) * frobenius2;
  } else {
    return mask_t<S>(false);
  }
}

// The relative determinant of A when A is singular for the run loop (below the threshold),
// nothing otherwise: the shortcut first, so that a regular matrix costs no division. NaN (a
// non-finite entry) is not singular.
template <int N>
std::optional<double> singular_relative_determinant(const Eigen::Matrix<double, N, N>& a) {
  if (clearly_regular<N>(a)) return std::nullopt;
  const double relative = relative_determinant<N>(a);
  if (relative < kSingularRelativeDeterminant) return relative;
  return std::nullopt;
}

// Whether two determinants of a matrix that moves continuously lie on opposite sides of zero
// (or the second on it while the first is not): between them the matrix passed through a singular
// one, however regular both ends are. A NaN is not judged (the divergence check's).
template <class S>
mask_t<S> opposite_signs(S before, S after) {
  return (before > S(0.0) && after <= S(0.0)) || (before < S(0.0) && after >= S(0.0));
}

}  // namespace aic::model
