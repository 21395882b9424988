#pragma once
// Contact models of the environment. Every model maps the true end-effector position x and
// velocity ẋ to f_e, the force the end effector exerts on the environment (the plant feels
// -Jᵀ f_e, eq. 7). The models are templates on the task dimension M (2: the plane of the paper's
// tests, 3: space); the task coordinates are the end-effector position.

#include <Eigen/Core>
#include <cmath>
#include <type_traits>
#include <variant>

namespace aic::environment {

template <int M>
using Vector = Eigen::Matrix<double, M, 1>;
using Vector2 = Vector<2>;
using Vector3 = Vector<3>;

// The printed ring law (42) is bilateral: it also pulls the arm outwards when it is inside the
// surface. A real surface only pushes: the unilateral law is max(0, ·) of the same expression.
enum class ContactLaw { kUnilateral, kBilateral };

template <int M>
struct BasicContactForce {
  Vector<M> force = Vector<M>::Zero();  // f_e (N)
  bool in_contact = false;              // f_e ≠ 0
  bool inside = false;                  // penetration δ > 0: inside the surface, for either law
  // What a MuJoCo plant's contact adds (mujoco/plant.hpp): the contact points on the tip, and the
  // sums of their normal and friction force magnitudes (N). The spring models leave them zero.
  int points = 0;
  double normal = 0.0;
  double friction = 0.0;
};
using ContactForce = BasicContactForce<2>;

// f = k δ + c δ̇ along the normal n, with δ the penetration; unilateral: zero when δ ≤ 0, and
// never negative (the damper does not pull the surface back).
template <int M>
BasicContactForce<M> normal_force(double penetration, double penetration_rate, double stiffness,
                                  double damping, ContactLaw law, const Vector<M>& normal) {
  if (law == ContactLaw::kUnilateral && penetration <= 0.0) return {};
  BasicContactForce<M> c;
  c.inside = penetration > 0.0;
  double magnitude = stiffness * penetration + damping * penetration_rate;
  if (law == ContactLaw::kUnilateral && magnitude < 0.0) magnitude = 0.0;
  c.force = magnitude * normal;
  c.in_contact = magnitude != 0.0;
  return c;
}

// No environment: f_e ≡ 0 (Test 1), in any dimension.
struct FreeSpace {
  template <int M>
  BasicContactForce<M> force(const Vector<M>& /*x*/, const Vector<M>& /*xd*/) const {
    return {};
  }
  bool operator==(const FreeSpace&) const = default;
};

// Which side of a sphere's surface is free space: inside (the arm moves within it and presses
// outwards, as in the ring of Test 2) or outside (a ball the arm presses on from without).
enum class FreeSide { kInside, kOutside };

// A spherical surface of radius ρ_e about x_o (in the plane: a circle). With free space inside it
// is the ring of Test 2, eqs. (42)-(43): f_e = k_e (‖x − x_o‖ − ρ_e) n, n = (x − x_o)/‖x − x_o‖
// the outward normal ([cos φ, sin φ] in the plane, φ by atan2, since the printed tan⁻¹ loses the
// quadrant), plus optional damping on the radial velocity. With free space outside, the
// penetration is ρ_e − ‖x − x_o‖ and the force points along −n, into the ball.
template <int M>
struct Sphere {
  Vector<M> center = Vector<M>::Zero();  // x_o (m)
  double radius = 0.0;                   // ρ_e (m)
  double stiffness = 0.0;                // k_e (N/m)
  double damping = 0.0;                  // c_e (N s/m)
  ContactLaw law = ContactLaw::kUnilateral;
  FreeSide free_side = FreeSide::kInside;

  BasicContactForce<M> force(const Vector<M>& x, const Vector<M>& xd) const {
    const Vector<M> d = x - center;
    const double r = d.norm();
    // At the centre the normal is undefined; the bilateral law's force is finite there only in
    // magnitude, so the direction is taken as zero (a measure-zero event).
    if (r < 1e-12) return {};
    const Vector<M> n = d / r;
    if (free_side == FreeSide::kOutside) {
      const Vector<M> inward = -n;
      return normal_force<M>(radius - r, inward.dot(xd), stiffness, damping, law, inward);
    }
    return normal_force<M>(r - radius, n.dot(xd), stiffness, damping, law, n);
  }
  bool operator==(const Sphere&) const = default;
};

// A flat surface bounding a half-space (in the plane: a wall, a half-plane). `normal` is the unit
// normal pointing from free space into the surface, `point` a point of its surface; penetration
// δ = nᵀ(x − point).
template <int M>
struct HalfSpace {
  Vector<M> point = Vector<M>::Zero();
  Vector<M> normal = Vector<M>::UnitX();
  double stiffness = 0.0;  // N/m
  double damping = 0.0;    // N s/m
  ContactLaw law = ContactLaw::kUnilateral;

  BasicContactForce<M> force(const Vector<M>& x, const Vector<M>& xd) const {
    return normal_force<M>(normal.dot(x - point), normal.dot(xd), stiffness, damping, law, normal);
  }
  bool operator==(const HalfSpace&) const = default;
};

// The planar names of the paper's tests and of planar scenarios.
using Ring = Sphere<2>;
using Wall = HalfSpace<2>;
// The spatial ones.
using Ball = Sphere<3>;
using Plane = HalfSpace<3>;

template <int M>
using BasicEnvironment = std::variant<FreeSpace, Sphere<M>, HalfSpace<M>>;
using Environment = BasicEnvironment<2>;
using Environment3 = BasicEnvironment<3>;

// M is the environment's: x and ẋ convert to its vectors.
template <int M>
BasicContactForce<M> contact_force(const BasicEnvironment<M>& env,
                                   const std::type_identity_t<Vector<M>>& x,
                                   const std::type_identity_t<Vector<M>>& xd) {
  return std::visit([&](const auto& e) { return e.force(x, xd); }, env);
}

}  // namespace aic::environment
