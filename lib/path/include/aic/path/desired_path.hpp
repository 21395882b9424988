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
};

// Circle of Test 2, eq. (41): x_d = x_o + ρ [cos ωt, −sin ωt] (clockwise for ω > 0).
struct Circle {
  Vector2 center = Vector2::Zero();  // x_o (m)
  double radius = 0.0;               // ρ (m)
  double angular_velocity = 0.0;     // ω (rad/s)

  PathSample sample(double t) const {
    const double w = angular_velocity;
    const double s = std::sin(w * t), c = std::cos(w * t);
    return {center + radius * Vector2{c, -s}, radius * w * Vector2{-s, -c},
            radius * w * w * Vector2{-c, s}};
  }
};

// A constant set point (regulation).
struct SetPoint {
  Vector2 position = Vector2::Zero();
  PathSample sample(double /*t*/) const { return {position, Vector2::Zero(), Vector2::Zero()}; }
};

using DesiredPath = std::variant<Lissajous, Circle, SetPoint>;

inline PathSample sample(const DesiredPath& path, double t) {
  return std::visit([t](const auto& p) { return p.sample(t); }, path);
}

}  // namespace aic::path
