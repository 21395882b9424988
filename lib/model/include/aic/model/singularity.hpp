#pragma once
// When the run loop calls a matrix singular: the inverse of Ĵ in eq. (16) and of M − M̂ + M̂0 in
// the exact-acceleration loop (closed_loop.hpp).

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>

namespace aic::model {

// A scale-free measure of how far a square matrix is from singular:
//   |det A| / (‖A‖_F² / n)^(n/2),
// which is 1 for a multiple of an orthogonal matrix, 0 for a singular one, and for a 2×2 matrix
// with singular values σ1 ≥ σ2 equals 2 σ1 σ2 / (σ1² + σ2²) ≈ 2/κ(A) when the condition number
// κ = σ1/σ2 is large. It never exceeds 1 (Hadamard's inequality with the AM-GM inequality).
template <int N>
double relative_determinant(const Eigen::Matrix<double, N, N>& a) {
  const double scale = a.squaredNorm() / N;
  if (!(scale > 0.0)) return 0.0;
  double power = 1.0;
  for (int i = 0; i < N / 2; ++i) power *= scale;
  if (N % 2 == 1) power *= std::sqrt(scale);
  return std::fabs(a.determinant()) / power;
}

// A matrix whose relative determinant is below this is singular for the run loop (run.hpp):
// for a 2×2 matrix a condition number above about 2·10⁸. The paper's runs stay above 10⁻³.
inline constexpr double kSingularRelativeDeterminant = 1e-8;

}  // namespace aic::model
