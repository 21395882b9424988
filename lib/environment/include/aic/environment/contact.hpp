#pragma once
// Contact models of the environment. Every model maps the true end-effector position x and
// velocity ẋ to f_e, the force the end effector exerts on the environment (the plant feels
// -Jᵀ f_e, eq. 7). Geometry is planar: the first two task coordinates are the position.

#include <Eigen/Core>
#include <cmath>
#include <variant>

namespace aic::environment {

using Vector2 = Eigen::Vector2d;

// The printed ring law (42) is bilateral: it also pulls the arm outwards when it is inside the
// surface. A real surface only pushes: the unilateral law is max(0, ·) of the same expression.
enum class ContactLaw { kUnilateral, kBilateral };

struct ContactForce {
  Vector2 force = Vector2::Zero();  // f_e (N)
  bool in_contact = false;          // f_e ≠ 0
  bool inside = false;              // penetration δ > 0: inside the surface, for either law
};

// f = k δ + c δ̇ along the normal n, with δ the penetration; unilateral: zero when δ ≤ 0, and
// never negative (the damper does not pull the surface back).
inline ContactForce normal_force(double penetration, double penetration_rate, double stiffness,
                                 double damping, ContactLaw law, const Vector2& normal) {
  if (law == ContactLaw::kUnilateral && penetration <= 0.0) return {};
  ContactForce c;
  c.inside = penetration > 0.0;
  double magnitude = stiffness * penetration + damping * penetration_rate;
  if (law == ContactLaw::kUnilateral && magnitude < 0.0) magnitude = 0.0;
  c.force = magnitude * normal;
  c.in_contact = magnitude != 0.0;
  return c;
}

// No environment: f_e ≡ 0 (Test 1).
struct FreeSpace {
  ContactForce force(const Vector2& /*x*/, const Vector2& /*xd*/) const { return {}; }
  bool operator==(const FreeSpace&) const = default;
};

// The ring of Test 2, eqs. (42)-(43): a circular surface of radius ρ_e about x_o, the arm moving
// inside it. f_e = k_e (‖x − x_o‖ − ρ_e) [cos φ, sin φ] with φ the direction of x − x_o (the
// outward normal; atan2, since the printed tan⁻¹ loses the quadrant), plus optional damping on
// the radial velocity.
struct Ring {
  Vector2 center = Vector2::Zero();  // x_o (m)
  double radius = 0.0;               // ρ_e (m)
  double stiffness = 0.0;            // k_e (N/m)
  double damping = 0.0;              // c_e (N s/m)
  ContactLaw law = ContactLaw::kUnilateral;

  ContactForce force(const Vector2& x, const Vector2& xd) const {
    const Vector2 d = x - center;
    const double r = d.norm();
    // At the centre the normal is undefined; the bilateral law's force is finite there only in
    // magnitude, so the direction is taken as zero (a measure-zero event).
    if (r < 1e-12) return {};
    const Vector2 n = d / r;
    return normal_force(r - radius, n.dot(xd), stiffness, damping, law, n);
  }
  bool operator==(const Ring&) const = default;
};

// A flat wall (half-plane). `normal` is the unit normal pointing from free space into the wall,
// `point` a point of its surface; penetration δ = nᵀ(x − point).
struct Wall {
  Vector2 point = Vector2::Zero();
  Vector2 normal = Vector2::UnitX();
  double stiffness = 0.0;  // N/m
  double damping = 0.0;    // N s/m
  ContactLaw law = ContactLaw::kUnilateral;

  ContactForce force(const Vector2& x, const Vector2& xd) const {
    return normal_force(normal.dot(x - point), normal.dot(xd), stiffness, damping, law, normal);
  }
  bool operator==(const Wall&) const = default;
};

using Environment = std::variant<FreeSpace, Ring, Wall>;

inline ContactForce contact_force(const Environment& env, const Vector2& x, const Vector2& xd) {
  return std::visit([&](const auto& e) { return e.force(x, xd); }, env);
}

}  // namespace aic::environment
