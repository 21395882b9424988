#pragma once
// The first-order low-pass y' = c (u − y), the one building block of the controller's linear
// filters: the position and regressor filters of eq. (5) (c = λ) and the velocity filter of the
// acceleration estimate α (c = 1/λ_a). Its rate is also the output of the matching derivative
// filter: z = λ s/(s + λ) x = λ (x − y) and α = s/(λ_a s + 1) q̇ = (q̇ − y)/λ_a.
//
// Two uses: the continuous loop integrates `rate`, the sampled controller applies `advance`, the
// exact discretization for an input held over the sample period T (zero-order hold):
// y_{k+1} = u_k + e^{−c T} (y_k − u_k).

#include <Eigen/Core>
#include <cmath>

namespace aic::control {

// How the filter's constant is given; the rate is formed with it as given, so that c (u − y) and
// (u − y)/τ are each computed the one way the paper writes them.
enum class FirstOrderConstant {
  kCutoff,        // c (rad/s): y' = c (u − y)
  kTimeConstant,  // τ (s): y' = (u − y)/τ
};

template <FirstOrderConstant Kind, class S = double>
class FirstOrderLowPass {
 public:
  FirstOrderLowPass() = default;
  explicit FirstOrderLowPass(S constant) : constant_(constant) {}

  S constant() const { return constant_; }
  S cutoff() const { return Kind == FirstOrderConstant::kCutoff ? constant_ : S(1.0) / constant_; }

  // y' for input u and state y (any matching Eigen shapes).
  template <class U, class Y>
  typename U::PlainObject rate(const Eigen::MatrixBase<U>& u, const Eigen::MatrixBase<Y>& y) const {
    if constexpr (Kind == FirstOrderConstant::kCutoff) {
      return constant_ * (u - y);
    } else {
      return (u - y) / constant_;
    }
  }

  // e^{−c T}: the decay of the exact update over a period T.
  double decay(double period) const { return std::exp(-cutoff() * period); }

  // The exact update over one period with u held: y ← u + decay (y − u).
  template <class U, class Y>
  static void advance(const Eigen::MatrixBase<U>& u, double decay, Eigen::MatrixBase<Y>& y) {
    y = u + decay * (y - u);
  }

 private:
  S constant_ = 1.0;
};

template <class S = double>
using BasicCutoffLowPass = FirstOrderLowPass<FirstOrderConstant::kCutoff, S>;
template <class S = double>
using BasicTimeConstantLowPass = FirstOrderLowPass<FirstOrderConstant::kTimeConstant, S>;
using CutoffLowPass = BasicCutoffLowPass<>;
using TimeConstantLowPass = BasicTimeConstantLowPass<>;

}  // namespace aic::control
