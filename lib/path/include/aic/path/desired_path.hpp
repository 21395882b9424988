#pragma once
// Desired task-space paths x_d(t) with analytic first and second derivatives.

#include <Eigen/Core>
#include <cmath>
#include <variant>

namespace aic::path {

using Vector2 = Eigen::Vector2d;

struct PathSample {
  Vector2 position;      // x_d (m)
  Vector2 velocity;      // ẋ_d (m/s)
  Vector2 acceleration;  // ẍ_d (m/s²)
};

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

// A constant set point (regulation).
struct SetPoint {
  Vector2 position = Vector2::Zero();
  PathSample sample(double /*t*/) const { return {position, Vector2::Zero(), Vector2::Zero()}; }
  bool operator==(const SetPoint&) const = default;
};

using DesiredPath = std::variant<Lissajous, Circle, SetPoint>;

inline PathSample sample(const DesiredPath& path, double t) {
  return std::visit([t](const auto& p) { return p.sample(t); }, path);
}

}  // namespace aic::path
