#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "aic/environment/contact.hpp"
#include "aic/path/desired_path.hpp"

namespace {

using aic::environment::ContactLaw;
using aic::environment::Ring;
using aic::environment::Wall;
using Eigen::Vector2d;

const Ring kRing{Vector2d{0.5, -0.4}, 0.24, 5000.0, 0.0, ContactLaw::kUnilateral};

TEST(RingContact, UnilateralLawIsZeroInsideTheSurface) {
  const auto c = kRing.force({0.5, -0.6}, Vector2d::Zero());  // 0.2 m from the centre
  EXPECT_FALSE(c.in_contact);
  EXPECT_EQ(c.force, Vector2d::Zero());
}

TEST(RingContact, UnilateralLawPushesAlongTheOutwardNormalWithEquation42Magnitude) {
  const auto c = kRing.force({0.5, -0.65}, Vector2d::Zero());  // 0.25 m: 0.01 m beyond
  EXPECT_TRUE(c.in_contact);
  EXPECT_NEAR(c.force[0], 0.0, 1e-12);
  EXPECT_NEAR(c.force[1], -5000.0 * 0.01, 1e-9);  // outward normal points down here
}

TEST(RingContact, OutwardNormalKeepsItsQuadrantOnTheLeftOfTheCentre) {
  // The printed φ = tan⁻¹(Δx2/Δx1) would flip the direction for Δx1 < 0.
  const auto c = kRing.force({0.5 - 0.25, -0.4}, Vector2d::Zero());
  EXPECT_NEAR(c.force[0], -50.0, 1e-9);
  EXPECT_NEAR(c.force[1], 0.0, 1e-12);
}

TEST(RingContact, BilateralLawPullsOutwardsInsideTheSurface) {
  Ring ring = kRing;
  ring.law = ContactLaw::kBilateral;
  const auto c = ring.force({0.5, -0.6}, Vector2d::Zero());  // 0.04 m inside
  EXPECT_TRUE(c.in_contact);
  EXPECT_NEAR(c.force[1], 5000.0 * 0.04, 1e-9);  // f_e = k_e(0.2 - 0.24)·n, n = (0, -1)
}

TEST(RingContact, UnilateralDampingNeverPullsTheSurface) {
  Ring ring = kRing;
  ring.damping = 100.0;
  // Barely in contact and moving inwards fast: k δ + c δ̇ < 0 must clip to zero.
  const auto c = ring.force({0.5, -0.641}, Vector2d{0.0, 1.0});
  EXPECT_EQ(c.force, Vector2d::Zero());
  // Moving outwards adds to the spring force.
  const auto d = ring.force({0.5, -0.641}, Vector2d{0.0, -0.1});
  EXPECT_NEAR(d.force[1], -(5000.0 * 0.001 + 100.0 * 0.1), 1e-9);
}

// Contact for the summary is penetration δ > 0, for either law: just short of the surface, on
// it and just beyond it; the bilateral law's force is non-zero on both sides.
TEST(RingContact, InsideMeansPenetrationForBothLaws) {
  for (const auto law : {ContactLaw::kUnilateral, ContactLaw::kBilateral}) {
    const Wall wall{Vector2d{0.6, 0.0}, Vector2d{1.0, 0.0}, 2000.0, 0.0, law};
    EXPECT_FALSE(wall.force({0.6 - 1e-9, 0.3}, Vector2d::Zero()).inside);
    EXPECT_FALSE(wall.force({0.6, 0.3}, Vector2d::Zero()).inside);
    EXPECT_TRUE(wall.force({0.6 + 1e-9, 0.3}, Vector2d::Zero()).inside);
    Ring ring = kRing;
    ring.law = law;
    EXPECT_FALSE(ring.force({0.5, -0.64 + 1e-9}, Vector2d::Zero()).inside);
    EXPECT_TRUE(ring.force({0.5, -0.64 - 1e-9}, Vector2d::Zero()).inside);
  }
  Ring bilateral = kRing;
  bilateral.law = ContactLaw::kBilateral;
  const auto c = bilateral.force({0.5, -0.6}, Vector2d::Zero());
  EXPECT_TRUE(c.in_contact);
  EXPECT_FALSE(c.inside);
  // Unilateral with damping clipping the force to zero: penetrated, no force.
  Ring damped = kRing;
  damped.damping = 100.0;
  const auto d = damped.force({0.5, -0.641}, Vector2d{0.0, 1.0});
  EXPECT_FALSE(d.in_contact);
  EXPECT_TRUE(d.inside);
}

TEST(WallContact, PushesBackAlongItsNormalOnlyWhenPenetrated) {
  const Wall wall{Vector2d{0.6, 0.0}, Vector2d{1.0, 0.0}, 2000.0, 0.0, ContactLaw::kUnilateral};
  EXPECT_FALSE(wall.force({0.59, 0.3}, Vector2d::Zero()).in_contact);
  const auto c = wall.force({0.61, 0.3}, Vector2d::Zero());
  EXPECT_NEAR(c.force[0], 20.0, 1e-9);
  EXPECT_NEAR(c.force[1], 0.0, 1e-12);
}

template <class P>
void expect_derivatives_match_finite_differences(const P& path) {
  constexpr double h = 1e-5;
  for (double t = 0.0; t < 10.0; t += 0.37) {
    const auto s = path.sample(t);
    const auto sp = path.sample(t + h), sm = path.sample(t - h);
    EXPECT_LT(((sp.position - sm.position) / (2 * h) - s.velocity).norm(), 1e-7) << "t = " << t;
    EXPECT_LT(((sp.velocity - sm.velocity) / (2 * h) - s.acceleration).norm(), 1e-6) << "t = " << t;
  }
}

TEST(DesiredPath, LissajousDerivativesMatchFiniteDifferences) {
  expect_derivatives_match_finite_differences(
      aic::path::Lissajous{Vector2d{0.35, -0.4}, 0.25, Vector2d{3.0, 2.0}});
}

TEST(DesiredPath, CircleDerivativesMatchFiniteDifferencesAndRadiusIsConstant) {
  const aic::path::Circle c{Vector2d{0.5, -0.4}, 0.25, 0.7853981633974483};
  expect_derivatives_match_finite_differences(c);
  for (double t = 0.0; t < 8.0; t += 0.5)
    EXPECT_NEAR((c.sample(t).position - c.center).norm(), 0.25, 1e-15);
  // Equation (41) starts at x_o + [ρ, 0] and goes clockwise.
  EXPECT_NEAR(c.sample(0.0).position[0], 0.75, 1e-15);
  EXPECT_LT(c.sample(0.1).position[1], -0.4);
}

TEST(DesiredPath, CircleStartAngleRotatesTheStartAndKeepsDirectionAndSpeed) {
  const double w = 0.7853981633974483;
  const aic::path::Circle printed{Vector2d{0.5, -0.4}, 0.25, w};
  aic::path::Circle bottom = printed;
  bottom.start_angle = -std::numbers::pi / 2.0;
  expect_derivatives_match_finite_differences(bottom);
  // φ_0 = −π/2: x_d(0) is directly below x_o, the point of the circle nearest x(0) = [0.5, −0.64].
  EXPECT_NEAR((bottom.sample(0.0).position - Vector2d(0.5, -0.65)).norm(), 0.0, 1e-15);
  // The same clockwise motion, a quarter period (2 s at ω = π/4) ahead of the printed form.
  for (double t = 0.0; t < 8.0; t += 0.25) {
    const auto a = bottom.sample(t), b = printed.sample(t + 2.0);
    EXPECT_NEAR((a.position - b.position).norm(), 0.0, 1e-14) << t;
    EXPECT_NEAR((a.velocity - b.velocity).norm(), 0.0, 1e-14) << t;
    EXPECT_NEAR((a.acceleration - b.acceleration).norm(), 0.0, 1e-14) << t;
  }
  // Clockwise from the bottom: the start heads towards −x1.
  EXPECT_LT(bottom.sample(0.0).velocity[0], 0.0);
  // φ_0 = 0 is the printed form bit for bit.
  aic::path::Circle zero = printed;
  zero.start_angle = 0.0;
  for (double t = 0.0; t < 8.0; t += 0.37) {
    EXPECT_EQ(zero.sample(t).position, printed.sample(t).position);
    const double c = std::cos(w * t), s = std::sin(w * t);
    const Vector2d expected = Vector2d(0.5, -0.4) + 0.25 * Vector2d{c, -s};
    EXPECT_EQ(printed.sample(t).position, expected);
  }
}

TEST(DesiredPath, SetPointIsConstantWithZeroDerivatives) {
  const aic::path::SetPoint p{Vector2d{0.1, -0.7}};
  const auto s = p.sample(3.0);
  EXPECT_EQ(s.position, Vector2d(0.1, -0.7));
  EXPECT_EQ(s.velocity, Vector2d::Zero());
  EXPECT_EQ(s.acceleration, Vector2d::Zero());
}

}  // namespace
