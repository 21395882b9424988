// The spatial contact models (a plane, a sphere with free space inside or outside) and paths (a
// Lissajous curve, a circle in any plane, a minimum-jerk line, a set point), at their edges.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "aic/environment/contact.hpp"
#include "aic/path/desired_path.hpp"

namespace {

using aic::environment::Ball;
using aic::environment::ContactLaw;
using aic::environment::FreeSide;
using aic::environment::Plane;
using Eigen::Vector3d;

constexpr double kStiffness = 4000.0;
constexpr double kEps = 1e-9;

// A table under the arm: free space above z = 0.2, the normal from free space into the surface.
Plane table(ContactLaw law = ContactLaw::kUnilateral, double damping = 0.0) {
  return {Vector3d{0.5, 0.1, 0.2}, Vector3d{0.0, 0.0, -1.0}, kStiffness, damping, law};
}

TEST(PlaneContact, FreeJustAboveAndOnTheSurfacePushedJustBelow) {
  const Plane p = table();
  const auto above = p.force({0.3, -0.2, 0.2 + kEps}, Vector3d::Zero());
  EXPECT_FALSE(above.inside);
  EXPECT_FALSE(above.in_contact);
  EXPECT_EQ(above.force, Vector3d::Zero());
  const auto on = p.force({0.3, -0.2, 0.2}, Vector3d::Zero());
  EXPECT_FALSE(on.inside);
  EXPECT_EQ(on.force, Vector3d::Zero());
  const auto below = p.force({0.3, -0.2, 0.2 - kEps}, Vector3d::Zero());
  EXPECT_TRUE(below.inside);
  EXPECT_TRUE(below.in_contact);
  EXPECT_NEAR(below.force[0], 0.0, 1e-15);
  EXPECT_NEAR(below.force[1], 0.0, 1e-15);
  EXPECT_NEAR(below.force[2], -kStiffness * kEps, 1e-12);  // the arm pushes the table down
  // Deeper: k δ along the normal.
  const auto deep = p.force({0.3, -0.2, 0.19}, Vector3d::Zero());
  EXPECT_NEAR(deep.force[2], -kStiffness * 0.01, 1e-9);
}

TEST(PlaneContact, TiltedNormalGivesTheForceAlongItWithThePenetrationAlongIt) {
  const Vector3d n = Vector3d(1.0, 2.0, -2.0) / 3.0;
  const Plane p{Vector3d{0.4, 0.0, 0.3}, n, kStiffness, 0.0, ContactLaw::kUnilateral};
  const Vector3d tangent = Vector3d(2.0, -1.0, 0.0).normalized();  // nᵀ tangent = 0
  const Vector3d x = p.point + 0.3 * tangent + 0.002 * n;
  const auto c = p.force(x, Vector3d::Zero());
  EXPECT_TRUE(c.inside);
  EXPECT_NEAR((c.force - kStiffness * 0.002 * n).norm(), 0.0, 1e-10);
  EXPECT_FALSE(p.force(p.point + 0.3 * tangent - 0.002 * n, Vector3d::Zero()).inside);
}

TEST(PlaneContact, BilateralPullsOnTheFreeSideAndDampingAddsAlongTheNormalRate) {
  const Plane b = table(ContactLaw::kBilateral);
  const auto c = b.force({0.3, -0.2, 0.21}, Vector3d::Zero());  // 0.01 m above
  EXPECT_FALSE(c.inside);
  EXPECT_TRUE(c.in_contact);
  EXPECT_NEAR(c.force[2], kStiffness * 0.01, 1e-9);  // f_e upwards: the plant is pulled down
  const Plane d = table(ContactLaw::kUnilateral, 50.0);
  // Moving deeper at 0.1 m/s adds c δ̇.
  const auto e = d.force({0.3, -0.2, 0.199}, Vector3d{0.0, 0.0, -0.1});
  EXPECT_NEAR(e.force[2], -(kStiffness * 0.001 + 50.0 * 0.1), 1e-9);
}

TEST(PlaneContact, UnilateralDampingNeverPullsTheSurface) {
  const Plane d = table(ContactLaw::kUnilateral, 100.0);
  // Barely penetrated, leaving fast: k δ + c δ̇ < 0 clips to zero (penetrated, no force).
  const auto c = d.force({0.3, -0.2, 0.2 - 1e-4}, Vector3d{0.0, 0.0, 1.0});
  EXPECT_TRUE(c.inside);
  EXPECT_FALSE(c.in_contact);
  EXPECT_EQ(c.force, Vector3d::Zero());
}

const Vector3d kCentre{0.4, -0.1, 0.3};
const Vector3d kDirection = Vector3d(1.0, 2.0, 2.0) / 3.0;  // a unit vector off the axes
constexpr double kRadius = 0.2;

Ball ball(FreeSide side, ContactLaw law = ContactLaw::kUnilateral, double damping = 0.0) {
  return {kCentre, kRadius, kStiffness, damping, law, side};
}

TEST(SphereContact, FromInsideFreeWithinAndOnThenPushedOutwards) {
  const Ball s = ball(FreeSide::kInside);
  const auto within = s.force(kCentre + (kRadius - kEps) * kDirection, Vector3d::Zero());
  EXPECT_FALSE(within.inside);
  EXPECT_EQ(within.force, Vector3d::Zero());
  EXPECT_FALSE(s.force(kCentre + kRadius * kDirection, Vector3d::Zero()).inside);
  const auto beyond = s.force(kCentre + (kRadius + kEps) * kDirection, Vector3d::Zero());
  EXPECT_TRUE(beyond.inside);
  EXPECT_TRUE(beyond.in_contact);
  EXPECT_GT(beyond.force.dot(kDirection), 0.0);
  const auto deep = s.force(kCentre + (kRadius + 0.01) * kDirection, Vector3d::Zero());
  EXPECT_NEAR((deep.force - kStiffness * 0.01 * kDirection).norm(), 0.0, 1e-9);
}

TEST(SphereContact, FromOutsideFreeWithoutAndOnThenPushedInwards) {
  const Ball s = ball(FreeSide::kOutside);
  const auto without = s.force(kCentre + (kRadius + kEps) * kDirection, Vector3d::Zero());
  EXPECT_FALSE(without.inside);
  EXPECT_EQ(without.force, Vector3d::Zero());
  EXPECT_FALSE(s.force(kCentre + kRadius * kDirection, Vector3d::Zero()).inside);
  const auto within = s.force(kCentre + (kRadius - kEps) * kDirection, Vector3d::Zero());
  EXPECT_TRUE(within.inside);
  EXPECT_LT(within.force.dot(kDirection), 0.0);
  const auto deep = s.force(kCentre + (kRadius - 0.01) * kDirection, Vector3d::Zero());
  EXPECT_NEAR((deep.force + kStiffness * 0.01 * kDirection).norm(), 0.0, 1e-9);
  // Damping on the radial rate: moving towards the centre deepens the penetration.
  const Ball d = ball(FreeSide::kOutside, ContactLaw::kUnilateral, 30.0);
  const auto e = d.force(kCentre + (kRadius - 0.01) * kDirection, -0.2 * kDirection);
  EXPECT_NEAR((e.force + (kStiffness * 0.01 + 30.0 * 0.2) * kDirection).norm(), 0.0, 1e-9);
}

TEST(SphereContact, BilateralPullsTowardsTheSurfaceFromEitherFreeSide) {
  const auto in = ball(FreeSide::kInside, ContactLaw::kBilateral)
                      .force(kCentre + (kRadius - 0.01) * kDirection, Vector3d::Zero());
  EXPECT_FALSE(in.inside);
  EXPECT_NEAR((in.force + kStiffness * 0.01 * kDirection).norm(), 0.0, 1e-9);
  const auto out = ball(FreeSide::kOutside, ContactLaw::kBilateral)
                       .force(kCentre + (kRadius + 0.01) * kDirection, Vector3d::Zero());
  EXPECT_FALSE(out.inside);
  EXPECT_NEAR((out.force - kStiffness * 0.01 * kDirection).norm(), 0.0, 1e-9);
  // At the centre the normal is undefined: no force.
  EXPECT_EQ(ball(FreeSide::kOutside, ContactLaw::kBilateral).force(kCentre, kDirection).force,
            Vector3d::Zero());
}

// The unilateral law only pushes: over a grid of positions and velocities about each surface,
// f_e is a non-negative multiple of the normal into the surface, and zero off it.
TEST(SpatialContact, UnilateralNeverPulls) {
  const Plane plane = table(ContactLaw::kUnilateral, 80.0);
  const Ball inside = ball(FreeSide::kInside, ContactLaw::kUnilateral, 80.0);
  const Ball outside = ball(FreeSide::kOutside, ContactLaw::kUnilateral, 80.0);
  int pushes = 0;
  for (double a = -0.02; a <= 0.02; a += 0.0025) {
    for (double v = -1.0; v <= 1.0; v += 0.25) {
      const Vector3d xp{0.3, 0.0, 0.2 + a};
      const auto cp = plane.force(xp, Vector3d{0.1, -0.3, v});
      EXPECT_GE(cp.force.dot(plane.normal), 0.0);
      EXPECT_NEAR((cp.force - cp.force.dot(plane.normal) * plane.normal).norm(), 0.0, 1e-12);
      if (a > 0.0) {
        EXPECT_EQ(cp.force, Vector3d::Zero());  // above the table
      }
      const Vector3d xs = kCentre + (kRadius + a) * kDirection;
      const auto ci = inside.force(xs, v * kDirection);
      const auto co = outside.force(xs, v * kDirection);
      EXPECT_GE(ci.force.dot(kDirection), 0.0);
      EXPECT_LE(co.force.dot(kDirection), 0.0);
      if (a < 0.0) {
        EXPECT_EQ(ci.force, Vector3d::Zero());
      }
      if (a > 0.0) {
        EXPECT_EQ(co.force, Vector3d::Zero());
      }
      pushes += cp.in_contact + ci.in_contact + co.in_contact;
    }
  }
  EXPECT_GT(pushes, 100);  // the grid reaches into each surface
}

TEST(SpatialContact, FreeSpaceAndTheVariantDispatchInThreeDimensions) {
  const aic::environment::Environment3 free = aic::environment::FreeSpace{};
  const auto f = aic::environment::contact_force(free, Vector3d{1.0, 2.0, 3.0}, Vector3d::Ones());
  EXPECT_EQ(f.force, Vector3d::Zero());
  EXPECT_FALSE(f.inside);
  const aic::environment::Environment3 plane = table();
  const auto c =
      aic::environment::contact_force(plane, Vector3d{0.3, -0.2, 0.19}, Vector3d::Zero());
  EXPECT_NEAR(c.force[2], -kStiffness * 0.01, 1e-9);
}

template <class P>
void expect_derivatives_match_finite_differences(const P& path, double t_begin = 0.0) {
  constexpr double h = 1e-5;
  for (double t = t_begin; t < 10.0; t += 0.37) {
    const auto s = path.sample(t);
    const auto sp = path.sample(t + h), sm = path.sample(t - h);
    EXPECT_LT(((sp.position - sm.position) / (2 * h) - s.velocity).norm(), 1e-7) << "t = " << t;
    EXPECT_LT(((sp.velocity - sm.velocity) / (2 * h) - s.acceleration).norm(), 1e-6) << "t = " << t;
  }
}

TEST(DesiredPath3, LissajousDerivativesMatchFiniteDifferencesAndPhasesShiftTheStart) {
  const aic::path::Lissajous3 l{Vector3d{0.4, 0.0, 0.3}, Vector3d{0.1, 0.15, 0.05},
                                Vector3d{1.5, 1.0, 2.0}, Vector3d{0.0, 0.5, -1.0}};
  expect_derivatives_match_finite_differences(l);
  const auto s0 = l.sample(0.0);
  EXPECT_EQ(s0.position[0], 0.4);
  EXPECT_NEAR(s0.position[1], 0.15 * std::sin(0.5), 1e-16);
  EXPECT_NEAR(s0.position[2], 0.3 + 0.05 * std::sin(-1.0), 1e-16);
  EXPECT_NEAR(s0.velocity[0], 0.1 * 1.5, 1e-16);
  // Each axis stays within its amplitude of the centre.
  for (double t = 0.0; t < 10.0; t += 0.1)
    EXPECT_TRUE(
        ((l.sample(t).position - l.center).array().abs() <= l.amplitudes.array() + 1e-15).all());
}

TEST(DesiredPath3, CircleInATiltedPlaneKeepsRadiusAndPlaneAndMatchesTheDerivatives) {
  const double tilt = std::numbers::pi / 6.0;
  aic::path::Circle3 c;
  c.center = Vector3d{0.45, 0.1, 0.25};
  c.axis_u = Vector3d::UnitX();
  c.axis_v = Vector3d{0.0, std::cos(tilt), std::sin(tilt)};
  c.radius = 0.12;
  c.angular_velocity = 1.3;
  c.start_angle = 0.4;
  expect_derivatives_match_finite_differences(c);
  const Vector3d normal = c.axis_u.cross(c.axis_v);
  for (double t = 0.0; t < 10.0; t += 0.25) {
    const auto s = c.sample(t);
    EXPECT_NEAR((s.position - c.center).norm(), 0.12, 1e-15);
    EXPECT_NEAR((s.position - c.center).dot(normal), 0.0, 1e-15);
    EXPECT_NEAR(s.velocity.dot(normal), 0.0, 1e-15);
    EXPECT_NEAR(s.velocity.norm(), 0.12 * 1.3, 1e-14);
  }
  // x_d(0) is at φ_0 from u towards v; ω > 0 turns clockwise about u × v.
  const auto s0 = c.sample(0.0);
  EXPECT_NEAR(
      (s0.position - c.center - 0.12 * (std::cos(0.4) * c.axis_u + std::sin(0.4) * c.axis_v))
          .norm(),
      0.0, 1e-15);
  EXPECT_LT((s0.position - c.center).cross(s0.velocity).dot(normal), 0.0);
}

TEST(DesiredPath3, CircleInTheFirstTwoAxesIsThePlanarCircle) {
  const aic::path::Circle planar{Eigen::Vector2d{0.5, -0.4}, 0.25, std::numbers::pi / 4.0, -1.0};
  aic::path::Circle3 c;
  c.center = Vector3d{0.5, -0.4, 0.7};
  c.radius = 0.25;
  c.angular_velocity = std::numbers::pi / 4.0;
  c.start_angle = -1.0;
  for (double t = 0.0; t < 8.0; t += 0.37) {
    const auto a = planar.sample(t);
    const auto b = c.sample(t);
    EXPECT_NEAR((b.position.head<2>() - a.position).norm(), 0.0, 1e-15) << t;
    EXPECT_NEAR((b.velocity.head<2>() - a.velocity).norm(), 0.0, 1e-15) << t;
    EXPECT_NEAR((b.acceleration.head<2>() - a.acceleration).norm(), 0.0, 1e-15) << t;
    EXPECT_EQ(b.position[2], 0.7);
    EXPECT_EQ(b.velocity[2], 0.0);
  }
}

const aic::path::Line3 kLine{Vector3d{0.4, -0.1, 0.3}, Vector3d{0.5, 0.2, 0.1}, 2.0};

TEST(DesiredPath3, LineStartsAtRestAtItsStartAndEndsAtRestAtItsEnd) {
  for (const double t : {-1.0, 0.0}) {
    const auto s = kLine.sample(t);
    EXPECT_EQ(s.position, kLine.start) << t;
    EXPECT_EQ(s.velocity, Vector3d::Zero()) << t;
    EXPECT_EQ(s.acceleration, Vector3d::Zero()) << t;
  }
  for (const double t : {2.0, 2.0 + 1e-9, 7.5}) {
    const auto s = kLine.sample(t);
    EXPECT_EQ(s.position, kLine.end) << t;
    EXPECT_EQ(s.velocity, Vector3d::Zero()) << t;
    EXPECT_EQ(s.acceleration, Vector3d::Zero()) << t;
  }
  // Just before either end the motion is continuous with the hold: position, velocity and
  // acceleration tend to it (σ' and σ'' vanish at τ = 0 and τ = 1).
  const auto early = kLine.sample(1e-6), late = kLine.sample(2.0 - 1e-6);
  EXPECT_LT((early.position - kLine.start).norm(), 1e-15);
  EXPECT_LT(early.velocity.norm(), 1e-10);
  EXPECT_LT(early.acceleration.norm(), 1e-4);
  EXPECT_LT((late.position - kLine.end).norm(), 1e-15);
  EXPECT_LT(late.velocity.norm(), 1e-10);
  EXPECT_LT(late.acceleration.norm(), 1e-4);
}

TEST(DesiredPath3, LineIsMinimumJerkAlongTheSegment) {
  const Vector3d d = kLine.end - kLine.start;
  // Half way in time, half way in space at the peak speed 15/8 L/T, with zero acceleration.
  const auto mid = kLine.sample(1.0);
  EXPECT_NEAR((mid.position - (kLine.start + 0.5 * d)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((mid.velocity - 1.875 / 2.0 * d).norm(), 0.0, 1e-15);
  EXPECT_NEAR(mid.acceleration.norm(), 0.0, 1e-14);
  // On the segment, moving forwards, at every instant.
  for (double t = 0.05; t < 2.0; t += 0.05) {
    const auto s = kLine.sample(t);
    EXPECT_NEAR((s.position - kLine.start).cross(d).norm(), 0.0, 1e-15) << t;
    EXPECT_GT(s.velocity.dot(d), 0.0) << t;
  }
  expect_derivatives_match_finite_differences(kLine, -0.5);
  // Across both ends too.
  constexpr double h = 1e-5;
  for (const double t : {0.0, 2.0}) {
    const auto s = kLine.sample(t);
    const auto sp = kLine.sample(t + h), sm = kLine.sample(t - h);
    EXPECT_LT(((sp.position - sm.position) / (2 * h) - s.velocity).norm(), 1e-9) << t;
    EXPECT_LT(((sp.velocity - sm.velocity) / (2 * h) - s.acceleration).norm(), 1e-4) << t;
  }
}

TEST(DesiredPath3, SetPointAndTheVariantDispatch) {
  const aic::path::DesiredPath3 p = aic::path::SetPoint3{Vector3d{0.1, -0.7, 0.2}};
  const auto s = aic::path::sample(p, 3.0);
  EXPECT_EQ(s.position, Vector3d(0.1, -0.7, 0.2));
  EXPECT_EQ(s.velocity, Vector3d::Zero());
  EXPECT_EQ(s.acceleration, Vector3d::Zero());
  const aic::path::DesiredPath3 line = kLine;
  EXPECT_EQ(aic::path::sample(line, 1.0).position, kLine.sample(1.0).position);
}

}  // namespace
