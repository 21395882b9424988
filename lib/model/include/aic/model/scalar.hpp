#pragma once
// The scalar types of the physics. The arm models, the contact models, the controller, the
// plant part and the closed loop are templates over their scalar type S (as Pinocchio's Scalar
// or Drake's T): `double` for one point, or `Lanes<W>`, W doubles of W points of one scenario
// family stepped in lockstep (simulation/lockstep.hpp), one SIMD register (or a few) per value.
// The code is one: every operation of a lane is the operation of the point alone, in the same
// order, so a point run in a lane gives the same result, bit for bit, as the point run alone.
//
// What that takes:
// - Element-wise +, −, ×, ÷ and √ of IEEE 754 arithmetic are the same in a vector register as
//   in a scalar one. A fused multiply-add is not the separate product and sum, so the project
//   compiles with -ffp-contract=off (CMakeLists.txt): no compiler fuses a product with a sum.
// - A branch whose condition differs per point becomes a mask and a select (`select(m, a, b)`:
//   a where m holds, b elsewhere); for double the same code is the plain `m ? a : b`.
// - sin and cos are the project's own (sincos below), the same polynomial for both scalar
//   types; the C library's differ between its scalar and vector forms, and between its variants
//   for different processors. The functions only a few places call (tanh, exp, log1p) are the C
//   library's, called lane by lane.
//
// `Target` tells apart the lane types of translation units compiled for different instruction
// sets (lockstep_avx2.cpp and the like define AIC_LANES_TARGET before any include), so that no
// function of one is merged with the other's by the linker.

#include <Eigen/Core>
#include <bit>
#include <cmath>
#include <cstdint>
#include <type_traits>

#ifndef AIC_LANES_TARGET
#define AIC_LANES_TARGET 0
#endif

namespace aic::model {

namespace detail {
// GCC's vector types of W doubles and of W 64-bit integers (the attribute takes no dependent
// size, hence one specialization per width).
template <int W>
struct NativeVector;
template <>
struct NativeVector<2> {
  typedef double Double __attribute__((vector_size(16)));
  typedef std::int64_t Integer __attribute__((vector_size(16)));
};
template <>
struct NativeVector<4> {
  typedef double Double __attribute__((vector_size(32)));
  typedef std::int64_t Integer __attribute__((vector_size(32)));
};
template <>
struct NativeVector<8> {
  typedef double Double __attribute__((vector_size(64)));
  typedef std::int64_t Integer __attribute__((vector_size(64)));
};
}  // namespace detail

template <int W, int Target = AIC_LANES_TARGET>
struct LaneMask {
  static_assert(W == 2 || W == 4 || W == 8, "a lane count of 2, 4 or 8");
  using Native = typename detail::NativeVector<W>::Integer;
  Native bits;  // all ones where the mask holds, zero elsewhere

  LaneMask() = default;
  explicit LaneMask(Native b) : bits(b) {}
  // Holds in every lane, or in none.
  explicit LaneMask(bool b) {
    for (int j = 0; j < W; ++j) bits[j] = b ? -1 : 0;
  }
  bool operator[](int j) const { return bits[j] != 0; }
  void set(int j, bool b) { bits[j] = b ? -1 : 0; }
};

// Not short-circuiting: both sides are evaluated, lane by lane.
template <int W, int T>
LaneMask<W, T> operator&&(LaneMask<W, T> a, LaneMask<W, T> b) {
  return LaneMask<W, T>(a.bits & b.bits);
}
template <int W, int T>
LaneMask<W, T> operator||(LaneMask<W, T> a, LaneMask<W, T> b) {
  return LaneMask<W, T>(a.bits | b.bits);
}
template <int W, int T>
LaneMask<W, T> operator!(LaneMask<W, T> a) {
  return LaneMask<W, T>(~a.bits);
}

template <int W, int Target = AIC_LANES_TARGET>
struct Lanes {
  static_assert(W == 2 || W == 4 || W == 8, "a lane count of 2, 4 or 8");
  static constexpr int kWidth = W;
  using Native = typename detail::NativeVector<W>::Double;
  using Mask = LaneMask<W, Target>;
  Native v;

  Lanes() = default;
  // Every lane x (so that a constant of the code, 2.0 or 0.5 h, is the same in every lane).
  Lanes(double x) {  // NOLINT(google-explicit-constructor): constants convert, as for double
    for (int j = 0; j < W; ++j) v[j] = x;
  }
  explicit Lanes(Native n) : v(n) {}

  double operator[](int j) const { return v[j]; }
  void set(int j, double x) { v[j] = x; }

  friend Lanes operator+(Lanes a, Lanes b) { return Lanes(a.v + b.v); }
  friend Lanes operator-(Lanes a, Lanes b) { return Lanes(a.v - b.v); }
  friend Lanes operator*(Lanes a, Lanes b) { return Lanes(a.v * b.v); }
  friend Lanes operator/(Lanes a, Lanes b) { return Lanes(a.v / b.v); }
  friend Lanes operator-(Lanes a) { return Lanes(-a.v); }
  friend Lanes operator+(Lanes a) { return a; }
  Lanes& operator+=(Lanes b) { return v += b.v, *this; }
  Lanes& operator-=(Lanes b) { return v -= b.v, *this; }
  Lanes& operator*=(Lanes b) { return v *= b.v, *this; }
  Lanes& operator/=(Lanes b) { return v /= b.v, *this; }

  friend Mask operator<(Lanes a, Lanes b) { return Mask(a.v < b.v); }
  friend Mask operator<=(Lanes a, Lanes b) { return Mask(a.v <= b.v); }
  friend Mask operator>(Lanes a, Lanes b) { return Mask(a.v > b.v); }
  friend Mask operator>=(Lanes a, Lanes b) { return Mask(a.v >= b.v); }
  friend Mask operator==(Lanes a, Lanes b) { return Mask(a.v == b.v); }
  friend Mask operator!=(Lanes a, Lanes b) { return Mask(a.v != b.v); }
};

template <class S>
struct ScalarTraits {
  static constexpr int kWidth = 1;
  using Mask = bool;
};
template <int W, int Target>
struct ScalarTraits<Lanes<W, Target>> {
  static constexpr int kWidth = W;
  using Mask = LaneMask<W, Target>;
};

// The mask of a scalar type's comparisons: bool for double.
template <class S>
using mask_t = typename ScalarTraits<S>::Mask;
// The points a value holds: 1 for double, W for Lanes<W>.
template <class S>
inline constexpr int kWidth = ScalarTraits<S>::kWidth;
template <class S>
inline constexpr bool kIsLanes = kWidth<S> != 1;

// a where m holds, b elsewhere.
inline double select(bool m, double a, double b) {
  return m ? a : b;
}
template <int W, int T>
Lanes<W, T> select(LaneMask<W, T> m, Lanes<W, T> a, Lanes<W, T> b) {
  using U = typename LaneMask<W, T>::Native;
  const U bits = (std::bit_cast<U>(a.v) & m.bits) | (std::bit_cast<U>(b.v) & ~m.bits);
  return Lanes<W, T>(std::bit_cast<typename Lanes<W, T>::Native>(bits));
}
inline bool select(bool m, bool a, bool b) {
  return m ? a : b;
}
template <int W, int T>
LaneMask<W, T> select(LaneMask<W, T> m, LaneMask<W, T> a, LaneMask<W, T> b) {
  return LaneMask<W, T>((a.bits & m.bits) | (b.bits & ~m.bits));
}

inline bool any(bool m) {
  return m;
}
inline bool all(bool m) {
  return m;
}
template <int W, int T>
bool any(LaneMask<W, T> m) {
  bool out = false;
  for (int j = 0; j < W; ++j) out = out || m.bits[j] != 0;
  return out;
}
template <int W, int T>
bool all(LaneMask<W, T> m) {
  bool out = true;
  for (int j = 0; j < W; ++j) out = out && m.bits[j] != 0;
  return out;
}

// The value of lane j: the value itself for double.
inline double lane(double x, int /*j*/) {
  return x;
}
inline bool lane(bool m, int /*j*/) {
  return m;
}
template <int W, int T>
double lane(Lanes<W, T> x, int j) {
  return x[j];
}
template <int W, int T>
bool lane(LaneMask<W, T> m, int j) {
  return m[j];
}
inline void set_lane(double& x, int /*j*/, double value) {
  x = value;
}
template <int W, int T>
void set_lane(Lanes<W, T>& x, int j, double value) {
  x.set(j, value);
}

// The functions of <cmath> the physics uses, lane by lane where the hardware has no instruction
// with the C library's result (the instruction forms: √, |x|, and the comparisons of fmax/fmin).
template <int W, int T>
Lanes<W, T> sqrt(Lanes<W, T> x) {
  Lanes<W, T> out;
  // The vector square root instruction rounds as the scalar one (IEEE 754 requires it).
  for (int j = 0; j < W; ++j) out.v[j] = __builtin_sqrt(x.v[j]);
  return out;
}
template <int W, int T>
Lanes<W, T> fabs(Lanes<W, T> x) {
  using U = typename LaneMask<W, T>::Native;
  return Lanes<W, T>(std::bit_cast<typename Lanes<W, T>::Native>(
      std::bit_cast<U>(x.v) & static_cast<std::int64_t>(0x7fffffffffffffff)));
}
template <int W, int T>
Lanes<W, T> abs(Lanes<W, T> x) {
  return fabs(x);
}
// std::fmax's: a NaN argument gives the other one.
template <int W, int T>
Lanes<W, T> fmax(Lanes<W, T> a, Lanes<W, T> b) {
  return select(a != a, b, select(b != b, a, select(a < b, b, a)));
}
template <int W, int T>
Lanes<W, T> fmin(Lanes<W, T> a, Lanes<W, T> b) {
  return select(a != a, b, select(b != b, a, select(b < a, b, a)));
}
template <int W, int T>
LaneMask<W, T> isfinite(Lanes<W, T> x) {
  return fabs(x) <= Lanes<W, T>(0x1.fffffffffffffp1023);
}
template <int W, int T>
LaneMask<W, T> isnan(Lanes<W, T> x) {
  return x != x;
}
#define AIC_LANE_BY_LANE(name)                                \
  template <int W, int T>                                     \
  Lanes<W, T> name(Lanes<W, T> x) {                           \
    Lanes<W, T> out;                                          \
    for (int j = 0; j < W; ++j) out.v[j] = std::name(x.v[j]); \
    return out;                                               \
  }
AIC_LANE_BY_LANE(tanh)
AIC_LANE_BY_LANE(exp)
AIC_LANE_BY_LANE(log1p)
AIC_LANE_BY_LANE(sin)
AIC_LANE_BY_LANE(cos)
#undef AIC_LANE_BY_LANE

// The double forms, so that generic code calls `model::sqrt(x)` for either type.
using std::exp;
using std::fabs;
using std::fmax;
using std::fmin;
using std::isfinite;
using std::isnan;
using std::log1p;
using std::sqrt;
using std::tanh;

namespace detail {

// Round to the nearest integer (ties to even) by adding and subtracting 1.5·2^52: exact for
// |x| < 2^51, and the same operation for both scalar types.
inline constexpr double kRoundingShift = 0x1.8p52;

// The quadrant of x = k π/2 + r from s = x 2/π + 1.5·2^52, whose low 64 bits hold k in two's
// complement for |k| < 2^51: whether k mod 4 is odd (sine and cosine swap), whether the sine is
// negated (k mod 4 is 2 or 3) and whether the cosine is (1 or 2).
struct Quadrant {
  bool swap, sine_negative, cosine_negative;
};
inline Quadrant quadrant(double shifted) {
  const auto k = std::bit_cast<std::int64_t>(shifted);
  return {(k & 1) != 0, (k & 2) != 0, ((k + 1) & 2) != 0};
}
template <int W, int T>
struct LaneQuadrant {
  LaneMask<W, T> swap, sine_negative, cosine_negative;
};
template <int W, int T>
LaneQuadrant<W, T> quadrant(Lanes<W, T> shifted) {
  using M = LaneMask<W, T>;
  const auto k = std::bit_cast<typename M::Native>(shifted.v);
  return {M((k & 1) != 0), M((k & 2) != 0), M(((k + 1) & 2) != 0)};
}

}  // namespace detail

// The largest |x| that sincos reduces itself (|k| < 2^20 quarter turns, so that k times the
// first two parts of π/2 is exact); beyond it, and for a non-finite x, it returns the C
// library's sin and cos, lane by lane (a diverging run's angles).
inline constexpr double kSinCosReductionLimit = 1.6e6;

// sin x and cos x, within about one unit in the last place (tests/model/scalar_test.cpp
// measures it against long double), the same bits for double and for each lane of Lanes<W>.
// x = k π/2 + r with |r| ≤ π/4 (Cody and Waite's reduction, π/2 in three parts of which the
// first two have 33 significant bits); sin r and cos r by their Taylor series to r¹⁷ and r¹⁶
// (the first term left out is below 10⁻¹⁹ relative on |r| ≤ π/4); the quadrant k mod 4 chooses
// and signs them.
template <class S>
void sincos(const S& x, S& sine, S& cosine) {
  constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
  constexpr double kPiOver2Part1 = 0x1.921fb544p0;         // the first 33 bits of π/2
  constexpr double kPiOver2Part2 = 0x1.0b4611a6p-34;       // the next 33
  constexpr double kPiOver2Part3 = 0x1.3198a2e037073p-69;  // the rest, rounded
  const S shifted = x * S(kTwoOverPi) + S(detail::kRoundingShift);
  const S k = shifted - S(detail::kRoundingShift);
  // r + lo = x − k π/2: k times the first two parts is exact, so t is, and the rounding errors
  // of the two subtractions after it are carried in lo.
  const S t = x - k * S(kPiOver2Part1);
  const S k2 = k * S(kPiOver2Part2);
  const S t2 = t - k2;
  const S k3 = k * S(kPiOver2Part3);
  const S r = t2 - k3;
  const S lo = (((t - t2) - k2) + ((t2 - r) - k3));
  const S w = r * r;
  // sin r = r + r w (−1/3! + w (1/5! − …)).
  S ps = S(1.0 / 355687428096000.0);  // 1/17!
  ps = ps * w - S(1.0 / 1307674368000.0);
  ps = ps * w + S(1.0 / 6227020800.0);
  ps = ps * w - S(1.0 / 39916800.0);
  ps = ps * w + S(1.0 / 362880.0);
  ps = ps * w - S(1.0 / 5040.0);
  ps = ps * w + S(1.0 / 120.0);
  ps = ps * w - S(1.0 / 6.0);
  // r w ps is 0 at r = ±0: r itself keeps the sign of zero (sin(−0) = −0).
  // sin(r + lo) = sin r + lo cos r, to first order in lo.
  const S sin_r = select(w == S(0.0), r, r + ((r * w) * ps + lo * (S(1.0) - S(0.5) * w)));
  // cos r = 1 − w/2 + w² (1/4! − w (1/6! − …)), with 1 − w/2 formed so that its rounding error is
  // added back.
  S pc = S(1.0 / 20922789888000.0);  // 1/16!
  pc = pc * w - S(1.0 / 87178291200.0);
  pc = pc * w + S(1.0 / 479001600.0);
  pc = pc * w - S(1.0 / 3628800.0);
  pc = pc * w + S(1.0 / 40320.0);
  pc = pc * w - S(1.0 / 720.0);
  pc = pc * w + S(1.0 / 24.0);
  const S half_w = S(0.5) * w;
  const S one_minus = S(1.0) - half_w;
  // cos(r + lo) = cos r − lo sin r.
  const S cos_r = one_minus + ((((S(1.0) - one_minus) - half_w) + (w * w) * pc) - r * lo);

  const auto q = detail::quadrant(shifted);
  const S s = select(q.swap, cos_r, sin_r);
  const S c = select(q.swap, sin_r, cos_r);
  sine = select(q.sine_negative, -s, s);
  cosine = select(q.cosine_negative, -c, c);

  const auto reduced = fabs(x) <= S(kSinCosReductionLimit);
  if (!all(reduced)) [[unlikely]] {
    for (int j = 0; j < kWidth<S>; ++j) {
      if (!lane(reduced, j)) {
        set_lane(sine, j, std::sin(lane(x, j)));
        set_lane(cosine, j, std::cos(lane(x, j)));
      }
    }
  }
}

}  // namespace aic::model

namespace Eigen {

// Lanes as an Eigen scalar: matrices of lanes are W matrices side by side, each operation the
// same operation on every lane.
template <int W, int T>
struct NumTraits<aic::model::Lanes<W, T>> : GenericNumTraits<double> {
  using Real = aic::model::Lanes<W, T>;
  using NonInteger = aic::model::Lanes<W, T>;
  using Nested = aic::model::Lanes<W, T>;
  using Literal = aic::model::Lanes<W, T>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1,
  };
};

}  // namespace Eigen
