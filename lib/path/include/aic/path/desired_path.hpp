#pragma once
// Desired task-space paths x_d(t) with analytic first and second derivatives, in the plane
// (M = 2: the paper's tests) and in space (M = 3).

#include <Eigen/Core>
#include <cmath>
#include <variant>

namespace aic::path {

template <int M>
using Vector = Eigen::Matrix<double, M, 1>;
using Vector2 = Vector<2>;
using Vector3 = Vector<3>;

template <int M>
struct BasicPathSample {
  Vector<M> position;      // x_d (m)
  Vector<M> velocity;      // ẋ_d (m/s)
  Vector<M> acceleration;  // ẍ_d (m/s²)
};
using PathSample = BasicPathSample<2>;
using PathSample3 = BasicPathSample<3>;

// Lissajous curve of Test 1, eq. (39): x_d = x_o + ρ [sin ω_a t, sin ω_b t].
struct Lissajous {
  Vector2 center = Vector2::Zero();       // x_o (m)
  double amplitude = 0.0;                 // ρ (m)
  Vector2 frequencies = Vector2::Zero();  // [ω_a, ω_b] (rad/s)

  PathSample sample(double t) const {
    const double sa = std::sin(frequencies[0] * t), ca = std::cos(frequencies[0] * t);
    const double sb = std::sin(frequencies[1] * t), cb = std::cos(frequencies[1] * t);
    const double wa = frequencies[0], wb = frequencies[1];
    return {center + amplitude * Vector2{sa, sb}, amplitude * Vector2{wa * ca, wb * cb},
            -amplitude * Vector2{wa * wa * sa, wb * wb * sb}};
  }
  bool operator==(const Lissajous&) const = default;
};

// Circle of Test 2, eq. (41), with a start angle φ_0:
//   x_d = x_o + ρ [cos(ωt − φ_0), −sin(ωt − φ_0)] = x_o + ρ [cos(φ_0 − ωt), sin(φ_0 − ωt)],
// clockwise for ω > 0. φ_0 is the polar angle of x_d(0) − x_o, counterclockwise from the x1
// axis: φ_0 = 0 is (41) as printed (x_d(0) = x_o + [ρ, 0]); φ_0 = −π/2 starts at the bottom.
struct Circle {
  Vector2 center = Vector2::Zero();  // x_o (m)
  double radius = 0.0;               // ρ (m)
  double angular_velocity = 0.0;     // ω (rad/s)
  double start_angle = 0.0;          // φ_0 (rad)

  PathSample sample(double t) const {
    const double w = angular_velocity;
    // ωt − 0 is ωt exactly, so φ_0 = 0 reproduces the printed form bit for bit.
    const double angle = w * t - start_angle;
    const double s = std::sin(angle), c = std::cos(angle);
    return {center + radius * Vector2{c, -s}, radius * w * Vector2{-s, -c},
            radius * w * w * Vector2{-c, s}};
  }
  bool operator==(const Circle&) const = default;
};

// A constant set point (regulation), in any dimension.
template <int M>
struct BasicSetPoint {
  Vector<M> position = Vector<M>::Zero();
  BasicPathSample<M> sample(double /*t*/) const {
    return {position, Vector<M>::Zero(), Vector<M>::Zero()};
  }
  bool operator==(const BasicSetPoint&) const = default;
};
using SetPoint = BasicSetPoint<2>;
using SetPoint3 = BasicSetPoint<3>;

// A Lissajous curve in space with per-axis amplitude, frequency and phase:
//   x_d,i = x_o,i + a_i sin(ω_i t + ψ_i).
// With ψ = 0 and equal amplitudes it is eq. (39) with a third axis.
struct Lissajous3 {
  Vector3 center = Vector3::Zero();       // x_o (m)
  Vector3 amplitudes = Vector3::Zero();   // a_i (m)
  Vector3 frequencies = Vector3::Zero();  // ω_i (rad/s)
  Vector3 phases = Vector3::Zero();       // ψ_i (rad)

  PathSample3 sample(double t) const {
    PathSample3 out;
    for (int i = 0; i < 3; ++i) {
      const double w = frequencies[i], a = amplitudes[i];
      const double angle = w * t + phases[i];
      const double s = std::sin(angle), c = std::cos(angle);
      out.position[i] = center[i] + a * s;
      out.velocity[i] = a * (w * c);
      out.acceleration[i] = -a * (w * w * s);
    }
    return out;
  }
  bool operator==(const Lissajous3&) const = default;
};

// A circle in any plane of space: x_d = x_o + ρ (u cos(φ_0 − ωt) + v sin(φ_0 − ωt)), with u, v
// orthonormal axes of its plane. With u = e_1, v = e_2 it is the planar Circle (eq. 41): the
// angle runs from u towards v for ω < 0 and back (clockwise about u × v) for ω > 0, and φ_0 is
// the angle of x_d(0) − x_o from u towards v. The plane is given by two axes, not a normal: a
// normal alone leaves where φ_0 = 0 lies and which way "clockwise" turns to a convention.
struct Circle3 {
  Vector3 center = Vector3::Zero();   // x_o (m)
  Vector3 axis_u = Vector3::UnitX();  // u: unit, the direction of φ = 0
  Vector3 axis_v = Vector3::UnitY();  // v: unit, orthogonal to u, the direction of φ = π/2
  double radius = 0.0;                // ρ (m)
  double angular_velocity = 0.0;      // ω (rad/s)
  double start_angle = 0.0;           // φ_0 (rad)

  PathSample3 sample(double t) const {
    const double w = angular_velocity;
    const double angle = start_angle - w * t;
    const double s = std::sin(angle), c = std::cos(angle);
    // d/dt (c, s) = ω (s, −c); d²/dt² (c, s) = −ω² (c, s).
    return {center + radius * (c * axis_u + s * axis_v), radius * w * (s * axis_u - c * axis_v),
            -radius * w * w * (c * axis_u + s * axis_v)};
  }
  bool operator==(const Circle3&) const = default;
};

// A straight line from `start` to `end` with the minimum-jerk (quintic) time law over
// `duration`, then holding at `end`: x_d = start + (end − start) σ(τ), τ = t/T clamped to [0, 1],
// σ = 10τ³ − 15τ⁴ + 6τ⁵ (σ', σ'' vanish at both ends, so velocity and acceleration are
// continuous at t = 0 and t = T). Before t = 0 it holds at `start`.
template <int M>
struct BasicLine {
  Vector<M> start = Vector<M>::Zero();  // m
  Vector<M> end = Vector<M>::Zero();    // m
  double duration = 1.0;                // T (s), > 0

  BasicPathSample<M> sample(double t) const {
    const Vector<M> d = end - start;
    if (!(t > 0.0)) return {start, Vector<M>::Zero(), Vector<M>::Zero()};
    if (t >= duration) return {end, Vector<M>::Zero(), Vector<M>::Zero()};
    const double tau = t / duration;
    const double t2 = tau * tau, t3 = t2 * tau;
    const double sigma = t3 * (10.0 + tau * (-15.0 + 6.0 * tau));
    const double sigma_d = 30.0 * t2 * (1.0 + tau * (-2.0 + tau)) / duration;
    const double sigma_dd = 60.0 * tau * (1.0 + tau * (-3.0 + 2.0 * tau)) / (duration * duration);
    return {start + sigma * d, sigma_d * d, sigma_dd * d};
  }
  bool operator==(const BasicLine&) const = default;
};
using Line3 = BasicLine<3>;

template <int M>
struct PathsOf;
template <>
struct PathsOf<2> {
  using type = std::variant<Lissajous, Circle, SetPoint>;
};
template <>
struct PathsOf<3> {
  using type = std::variant<Lissajous3, Circle3, Line3, SetPoint3>;
};
template <int M>
using BasicDesiredPath = typename PathsOf<M>::type;
using DesiredPath = BasicDesiredPath<2>;
using DesiredPath3 = BasicDesiredPath<3>;

// The path's sample at t, by a chain of get_if rather than std::visit: no exception path (a
// variant of these types is never valueless). Always inlined: the objects of the lanes of
// points in lockstep (simulation/lockstep.hpp), compiled for wider instruction sets, sample it
// and must not hold a copy of it that the rest of the program could share
// (tests/core/lockstep_isolation.cmake).
template <std::size_t I = 0, class... Paths>
[[gnu::always_inline]] inline auto sample(const std::variant<Paths...>& path, double t) {
  if constexpr (I + 1 < sizeof...(Paths)) {
    if (const auto* p = std::get_if<I>(&path)) return p->sample(t);
    return sample<I + 1>(path, t);
  } else {
    return std::get_if<I>(&path)->sample(t);
  }
}

}  // namespace aic::path
