#pragma once
// Contact models of the environment. Every model maps the true end-effector position x and
// velocity ẋ to f_e, the force the end effector exerts on the environment (the plant feels
// -Jᵀ f_e, eq. 7). The models are templates on the task dimension M (2: the plane of the paper's
// tests, 3: space); the task coordinates are the end-effector position. They are templates on
// their scalar type S too (model/scalar.hpp): double, or the lanes of points run in lockstep,
// where a branch on the penetration is a mask.

#include <Eigen/Core>
#include <cmath>
#include <type_traits>
#include <variant>

#include "aic/model/scalar.hpp"

namespace aic::environment {

template <int M, class S = double>
using Vector = Eigen::Matrix<S, M, 1>;
using Vector2 = Vector<2>;
using Vector3 = Vector<3>;

// The printed ring law (42) is bilateral: it also pulls the arm outwards when it is inside the
// surface. A real surface only pushes: the unilateral law is max(0, ·) of the same expression.
enum class ContactLaw { kUnilateral, kBilateral };

template <int M, class S = double>
struct BasicContactForce {
  using Mask = model::mask_t<S>;
  Vector<M, S> force = Vector<M, S>::Zero();  // f_e (N)
  Mask in_contact = Mask(false);              // f_e ≠ 0
  Mask inside = Mask(false);  // penetration δ > 0: inside the surface, for either law
  // What a MuJoCo plant's contact adds (mujoco/plant.hpp): the contact points on the tip, and the
  // sums of their normal and friction force magnitudes (N). The spring models leave them zero.
  int points = 0;
  double normal = 0.0;
  double friction = 0.0;
};
using ContactForce = BasicContactForce<2>;

// f = k δ + c δ̇ along the normal n, with δ the penetration; unilateral: zero when δ ≤ 0, and
// never negative (the damper does not pull the surface back).
template <int M, class S = double>
BasicContactForce<M, S> normal_force(S penetration, S penetration_rate, S stiffness, S damping,
                                     ContactLaw law, const Vector<M, S>& normal) {
  BasicContactForce<M, S> c;
  c.inside = penetration > S(0.0);
  S magnitude = stiffness * penetration + damping * penetration_rate;
  if (law == ContactLaw::kUnilateral) {
    // Outside the surface (δ ≤ 0) no force at all; inside, none below zero.
    const auto outside = penetration <= S(0.0);
    magnitude = model::select(magnitude < S(0.0), S(0.0), magnitude);
    for (int i = 0; i < M; ++i) {
      c.force[i] = model::select(outside, S(0.0), S(magnitude * normal[i]));
    }
    c.in_contact = !outside && magnitude != S(0.0);
    return c;
  }
  c.force = magnitude * normal;
  c.in_contact = magnitude != S(0.0);
  return c;
}

// No environment: f_e ≡ 0 (Test 1), in any dimension.
struct FreeSpace {
  template <int M, class S>
  BasicContactForce<M, S> force(const Vector<M, S>& /*x*/, const Vector<M, S>& /*xd*/) const {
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
template <int M, class S = double>
struct Sphere {
  Vector<M, S> center = Vector<M, S>::Zero();  // x_o (m)
  S radius = 0.0;                              // ρ_e (m)
  S stiffness = 0.0;                           // k_e (N/m)
  S damping = 0.0;                             // c_e (N s/m)
  ContactLaw law = ContactLaw::kUnilateral;
  FreeSide free_side = FreeSide::kInside;

  BasicContactForce<M, S> force(const Vector<M, S>& x, const Vector<M, S>& xd) const {
    const Vector<M, S> d = x - center;
    const S r = d.norm();
    // At the centre the normal is undefined; the bilateral law's force is finite there only in
    // magnitude, so the direction is taken as zero (a measure-zero event).
    const auto at_center = r < S(1e-12);
    if (model::all(at_center)) return {};
    const Vector<M, S> n = d / r;
    BasicContactForce<M, S> c;
    if (free_side == FreeSide::kOutside) {
      const Vector<M, S> inward = -n;
      c = normal_force<M, S>(radius - r, inward.dot(xd), stiffness, damping, law, inward);
    } else {
      c = normal_force<M, S>(r - radius, n.dot(xd), stiffness, damping, law, n);
    }
    if (model::any(at_center)) {
      for (int i = 0; i < M; ++i) c.force[i] = model::select(at_center, S(0.0), S(c.force[i]));
      c.inside = c.inside && !at_center;
      c.in_contact = c.in_contact && !at_center;
    }
    return c;
  }
  bool operator==(const Sphere&) const = default;
};

// A flat surface bounding a half-space (in the plane: a wall, a half-plane). `normal` is the unit
// normal pointing from free space into the surface, `point` a point of its surface; penetration
// δ = nᵀ(x − point).
template <int M, class S = double>
struct HalfSpace {
  Vector<M, S> point = Vector<M, S>::Zero();
  Vector<M, S> normal = Vector<M, S>::UnitX();
  S stiffness = 0.0;  // N/m
  S damping = 0.0;    // N s/m
  ContactLaw law = ContactLaw::kUnilateral;

  BasicContactForce<M, S> force(const Vector<M, S>& x, const Vector<M, S>& xd) const {
    return normal_force<M, S>(normal.dot(x - point), normal.dot(xd), stiffness, damping, law,
                              normal);
  }
  bool operator==(const HalfSpace&) const = default;
};

// The planar names of the paper's tests and of planar scenarios.
using Ring = Sphere<2>;
using Wall = HalfSpace<2>;
// The spatial ones.
using Ball = Sphere<3>;
using Plane = HalfSpace<3>;

template <int M, class S = double>
using BasicEnvironment = std::variant<FreeSpace, Sphere<M, S>, HalfSpace<M, S>>;
using Environment = BasicEnvironment<2>;
using Environment3 = BasicEnvironment<3>;

// M is the environment's: x and ẋ convert to its vectors.
template <int M, class S = double>
BasicContactForce<M, S> contact_force(const BasicEnvironment<M, S>& env,
                                      const std::type_identity_t<Vector<M, S>>& x,
                                      const std::type_identity_t<Vector<M, S>>& xd) {
  // get_if rather than std::visit: no exception path (a variant of these types is never
  // valueless), which keeps the lanes' objects free of std::bad_variant_access (lockstep).
  if (const auto* sphere = std::get_if<Sphere<M, S>>(&env)) return sphere->force(x, xd);
  if (const auto* half_space = std::get_if<HalfSpace<M, S>>(&env)) {
    return half_space->force(x, xd);
  }
  return FreeSpace{}.force<M, S>(x, xd);
}

}  // namespace aic::environment
