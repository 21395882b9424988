// The base parameters derived from a physical description (model/physical.hpp): against the
// textbook dynamics of the bodies themselves (M = Σ m Jvᵀ Jv + I Jωᵀ Jω, C from the Christoffel
// symbols of that M, g = ∂U/∂q), never through θd; and against Table 1 with the published
// parameters of Reyes and Kelly's arm. Typed over the models.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <string>

#include <Eigen/QR>

#include "aic/model/physical.hpp"
#include "aic/model/planar2r.hpp"
#include "aic/model/planar2r_horizontal.hpp"
#include "aic/model/singularity.hpp"

namespace {

using aic::model::PhysicalParameters;

// The arm as three rigid bodies: link 1, link 2 and the payload at the tip.
struct Body {
  double mass;
  double inertia;  // about its centre of mass (kg m²)
  int link;        // 1 or 2
  double along;    // distance of its centre of mass from its link's joint (m)
};

std::array<Body, 3> bodies(const PhysicalParameters& a) {
  return {Body{a.link_masses[0], a.link_inertias[0], 1, a.centers_of_mass[0]},
          Body{a.link_masses[1], a.link_inertias[1], 2, a.centers_of_mass[1]},
          Body{a.payload_mass, a.payload_inertia, 2, a.link_lengths[1]}};
}

// Position of a body's centre of mass, q = 0 hanging down along −x2.
Eigen::Vector2d position(const Body& b, const PhysicalParameters& a, const Eigen::Vector2d& q) {
  if (b.link == 1) return b.along * Eigen::Vector2d(std::sin(q[0]), -std::cos(q[0]));
  return a.link_lengths[0] * Eigen::Vector2d(std::sin(q[0]), -std::cos(q[0])) +
         b.along * Eigen::Vector2d(std::sin(q[0] + q[1]), -std::cos(q[0] + q[1]));
}

// ∂position/∂q and the angular-velocity row ∂ω/∂q.
Eigen::Matrix2d linear_jacobian(const Body& b, const PhysicalParameters& a,
                                const Eigen::Vector2d& q) {
  const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
  const double c12 = std::cos(q[0] + q[1]), s12 = std::sin(q[0] + q[1]);
  Eigen::Matrix2d j;
  if (b.link == 1) {
    j << b.along * c1, 0.0, b.along * s1, 0.0;
  } else {
    const double l1 = a.link_lengths[0];
    j << l1 * c1 + b.along * c12, b.along * c12, l1 * s1 + b.along * s12, b.along * s12;
  }
  return j;
}
Eigen::RowVector2d angular_jacobian(const Body& b) {
  return b.link == 1 ? Eigen::RowVector2d(1.0, 0.0) : Eigen::RowVector2d(1.0, 1.0);
}

Eigen::Matrix2d textbook_inertia(const PhysicalParameters& a, const Eigen::Vector2d& q) {
  Eigen::Matrix2d m = Eigen::Matrix2d::Zero();
  for (const Body& b : bodies(a)) {
    const Eigen::Matrix2d jv = linear_jacobian(b, a, q);
    const Eigen::RowVector2d jw = angular_jacobian(b);
    m += b.mass * jv.transpose() * jv + b.inertia * jw.transpose() * jw;
  }
  return m;
}

// C(q, q̇) q̇ with the Christoffel symbols of the first kind, ∂M/∂q by central differences.
Eigen::Vector2d textbook_coriolis(const PhysicalParameters& a, const Eigen::Vector2d& q,
                                  const Eigen::Vector2d& qd) {
  constexpr double h = 1e-6;
  std::array<Eigen::Matrix2d, 2> dm;
  for (int k = 0; k < 2; ++k) {
    Eigen::Vector2d e = Eigen::Vector2d::Zero();
    e[k] = h;
    dm[static_cast<std::size_t>(k)] =
        (textbook_inertia(a, q + e) - textbook_inertia(a, q - e)) / (2.0 * h);
  }
  auto d = [&](int i, int j, int k) { return dm[static_cast<std::size_t>(k)](i, j); };
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        c[i] += 0.5 * (d(i, j, k) + d(i, k, j) - d(j, k, i)) * qd[j] * qd[k];
  return c;
}

// g(q) = ∂U/∂q with U = Σ m g x2 (x2 points up).
Eigen::Vector2d textbook_gravity(const PhysicalParameters& a, const Eigen::Vector2d& q) {
  Eigen::Vector2d g = Eigen::Vector2d::Zero();
  for (const Body& b : bodies(a))
    g += b.mass * a.gravity * linear_jacobian(b, a, q).row(1).transpose();
  return g;
}

template <class Arm>
constexpr bool kVertical = Arm::kDynamicParameters == 5;

template <class Arm>
class PhysicalModelTest : public ::testing::Test {
 protected:
  std::mt19937 rng{2001};
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  Eigen::Vector2d random_vector(double span) {
    return {uniform(-span, span), uniform(-span, span)};
  }
  // Random physical values: any positive masses, lengths and inertias, centres of mass anywhere
  // on their links, a payload with or without inertia.
  PhysicalParameters random_arm(bool payload) {
    PhysicalParameters a;
    for (int i = 0; i < 2; ++i) {
      a.link_lengths[i] = uniform(0.1, 1.0);
      a.link_masses[i] = uniform(0.1, 30.0);
      a.centers_of_mass[i] = uniform(0.0, a.link_lengths[i]);
      a.link_inertias[i] = uniform(1e-3, 2.0);
    }
    if (payload) {
      a.payload_mass = uniform(0.0, 5.0);
      a.payload_inertia = uniform(0.0, 0.1);
    }
    a.gravity = kVertical<Arm> ? uniform(1.0, 10.0) : 0.0;
    return a;
  }
  Eigen::Vector2d textbook_torque(const PhysicalParameters& a, const Eigen::Vector2d& q,
                                  const Eigen::Vector2d& qd, const Eigen::Vector2d& qdd) {
    Eigen::Vector2d tau = textbook_inertia(a, q) * qdd + textbook_coriolis(a, q, qd);
    if constexpr (kVertical<Arm>) tau += textbook_gravity(a, q);
    return tau;
  }
};

using ArmModels = ::testing::Types<aic::model::Planar2R, aic::model::Planar2RHorizontal>;
TYPED_TEST_SUITE(PhysicalModelTest, ArmModels);

// Y_d(q, q̇, q̈) θd(physical) = M q̈ + C q̇ + g of the bodies, with and without a payload.
TYPED_TEST(PhysicalModelTest, DerivedParametersSatisfyTheRegressorIdentityOfTheBodies) {
  using Arm = TypeParam;
  for (int s = 0; s < 400; ++s) {
    const PhysicalParameters a = this->random_arm(s % 2 == 1);
    const auto th = Arm::dynamic_parameters(a);
    const Eigen::Vector2d q = this->random_vector(3.2), qd = this->random_vector(5.0),
                          qdd = this->random_vector(20.0);
    const auto k = Arm{}.configure(q);
    const Eigen::Vector2d expected = this->textbook_torque(a, q, qd, qdd);
    const Eigen::Vector2d got = Arm{}.dynamic_regressor(k, qd, qdd) * th;
    EXPECT_LT((got - expected).norm(), 1e-7 * (1.0 + expected.norm())) << "sample " << s;
    // And term by term: M, C q̇ and g of the model at θd against the bodies'.
    EXPECT_LT((Arm{}.inertia(k, th) - textbook_inertia(a, q)).norm(), 1e-12 * (1.0 + th.norm()));
    EXPECT_LT((Arm{}.coriolis_times_velocity(k, qd, th) - textbook_coriolis(a, q, qd)).norm(),
              1e-7 * (1.0 + th.norm()) * qd.squaredNorm());
    if constexpr (kVertical<Arm>) {
      EXPECT_LT((Arm{}.gravity(k, th) - textbook_gravity(a, q)).norm(), 1e-12 * (1.0 + th.norm()));
    }
  }
}

// Each formula on its own: θd identified by least squares from the bodies' torques at many
// random states equals the derived θd component by component.
TYPED_TEST(PhysicalModelTest, EachDerivedParameterEqualsTheOneIdentifiedFromTheBodies) {
  using Arm = TypeParam;
  constexpr int p = Arm::kDynamicParameters;
  constexpr int samples = 30;
  for (int trial = 0; trial < 20; ++trial) {
    const PhysicalParameters a = this->random_arm(trial % 2 == 1);
    Eigen::Matrix<double, 2 * samples, p> y;
    Eigen::Matrix<double, 2 * samples, 1> tau;
    for (int s = 0; s < samples; ++s) {
      const Eigen::Vector2d q = this->random_vector(3.2), qd = this->random_vector(5.0),
                            qdd = this->random_vector(20.0);
      y.template middleRows<2>(2 * s) = Arm{}.dynamic_regressor(Arm{}.configure(q), qd, qdd);
      tau.template segment<2>(2 * s) = this->textbook_torque(a, q, qd, qdd);
    }
    const Eigen::Matrix<double, p, 1> identified = y.colPivHouseholderQr().solve(tau);
    const auto derived = Arm::dynamic_parameters(a);
    for (int i = 0; i < p; ++i) {
      EXPECT_NEAR(derived[i], identified[i], 1e-6 * (1.0 + std::fabs(identified[i])))
          << "θd" << i + 1 << " of trial " << trial;
    }
  }
}

// θk = [l1, l2]: the model's forward kinematics with the derived θk puts the tip where the
// bodies put the payload.
TYPED_TEST(PhysicalModelTest, DerivedKinematicParametersPlaceTheTip) {
  using Arm = TypeParam;
  for (int s = 0; s < 100; ++s) {
    const PhysicalParameters a = this->random_arm(true);
    const Eigen::Vector2d q = this->random_vector(3.2);
    const Body tip = bodies(a)[2];
    EXPECT_LT(
        (Arm{}.forward_kinematics(Arm{}.configure(q), aic::model::kinematic_parameters_of(a)) -
         position(tip, a, q))
            .norm(),
        1e-14);
  }
}

// Reyes and Kelly's arm (Mechatronics 11 (2001) 267-282; Kelly, Santibáñez and Loría, Control of
// Robot Manipulators in Joint Space, Springer 2005, Table 5.1), the values they publish.
PhysicalParameters reyes_kelly() {
  PhysicalParameters a;
  a.link_lengths = {0.45, 0.45};
  a.link_masses = {23.902, 3.880};
  a.centers_of_mass = {0.091, 0.048};
  a.link_inertias = {1.266, 0.093};
  a.gravity = 9.81;
  return a;
}

// Table 1 as printed, three decimals each.
const std::array<double, 5> kTable1 = {2.351, 0.084, 0.102, 38.465, 1.825};

// Derived from the published values: θd = [2.35157, 0.083808, 0.10194, 38.46581, 1.82701], in
// units of Table 1's last printed place (0.001) +0.57, −0.19, −0.06, +0.81 and +2.01 from the
// printed [2.351, 0.084, 0.102, 38.465, 1.825]. θd2 and θd3 round to the printed digits; the
// tolerance for all five is 2.5 units of the last printed place (0.0025). It is not slack: the
// published physical values are themselves rounded (lc2 = 0.048 to ±0.0005 alone moves θd5 by
// ±0.019), and Table 1 was evidently computed from unrounded ones (m2 lc2 g = 1.825 means
// lc2 = 0.04795); the next test states that precisely.
TEST(Table1, ReproducedFromTheReyesKellyPhysicalParameters) {
  const auto th = aic::model::Planar2R::dynamic_parameters(reyes_kelly());
  for (int i = 1; i < 3; ++i)
    EXPECT_EQ(std::round(th[i] * 1000.0) / 1000.0, kTable1[static_cast<std::size_t>(i)])
        << "θd" << i + 1 << " = " << th[i];
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(th[i], kTable1[static_cast<std::size_t>(i)], 2.5e-3) << "θd" << i + 1;
  EXPECT_NEAR(th[0], 2.35157, 1e-5);
  EXPECT_NEAR(th[3], 38.46581, 1e-5);
  EXPECT_NEAR(th[4], 1.82701, 1e-5);
  EXPECT_EQ(aic::model::kinematic_parameters_of(reyes_kelly()), Eigen::Vector2d(0.45, 0.45));
  const auto horizontal = aic::model::Planar2RHorizontal::dynamic_parameters(reyes_kelly());
  EXPECT_EQ(horizontal, th.head<3>());
}

// The smallest det M over q of a physical arm, in physical terms (model/planar2r.hpp):
// J2 (m1 lc1² + I1) + l1² [m2 m_p (l2 − lc2)² + (m2 + m_p)(I2 + I_p)], a sum of terms ≥ 0 that
// is > 0 with the link inertias > 0; with I1 = I2 = 0, lc1 = 0 and no payload it is 0 (link 1 a
// rod without inertia about its joint, link 2 a point mass: M is singular at q2 = 0).
TEST(PhysicalInertia, SmallestDeterminantInPhysicalTerms) {
  using Arm = aic::model::Planar2R;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.01, 2.0);
  for (int s = 0; s < 200; ++s) {
    PhysicalParameters a;
    a.link_lengths = {u(rng), u(rng)};
    a.link_masses = {u(rng), u(rng)};
    a.centers_of_mass = {a.link_lengths[0] * u(rng) / 2.0, a.link_lengths[1] * u(rng) / 2.0};
    a.link_inertias = {u(rng) * 0.1, u(rng) * 0.1};
    a.payload_mass = s % 2 == 0 ? u(rng) : 0.0;
    a.payload_inertia = s % 4 == 0 ? u(rng) * 0.01 : 0.0;
    const double l1 = a.link_lengths[0], l2 = a.link_lengths[1];
    const double m1 = a.link_masses[0], m2 = a.link_masses[1], mp = a.payload_mass;
    const double lc1 = a.centers_of_mass[0], lc2 = a.centers_of_mass[1];
    const double i1 = a.link_inertias[0], i2 = a.link_inertias[1], ip = a.payload_inertia;
    const double j2 = m2 * lc2 * lc2 + i2 + mp * l2 * l2 + ip;
    const double expected = j2 * (m1 * lc1 * lc1 + i1) +
                            l1 * l1 * (m2 * mp * (l2 - lc2) * (l2 - lc2) + (m2 + mp) * (i2 + ip));
    const auto d = Arm{}.inertia_definiteness(Arm::dynamic_parameters(a));
    EXPECT_NEAR(d.smallest_determinant, expected, 1e-12 * expected);
    EXPECT_TRUE(d.everywhere());
  }
  PhysicalParameters degenerate;
  degenerate.link_lengths = {0.5, 0.5};
  degenerate.link_masses = {1.0, 1.0};
  degenerate.centers_of_mass = {0.0, 0.5};
  degenerate.link_inertias = {0.0, 0.0};
  const auto d = Arm{}.inertia_definiteness(Arm::dynamic_parameters(degenerate));
  EXPECT_NEAR(d.smallest_determinant, 0.0, 1e-15);
  EXPECT_FALSE(d.smallest_determinant > 1e-15);
}

// Every printed value of Table 1 lies within what the published values allow given their own
// rounding (each within half a unit of its last printed digit; every formula increases with
// every input, so the bounds are the formulas at the lower and the upper ends).
TEST(Table1, EveryPrintedValueWithinTheRoundingOfThePublishedValues) {
  PhysicalParameters lo = reyes_kelly(), hi = reyes_kelly();
  auto widen = [](double& l, double& h, double half_unit) {
    l -= half_unit;
    h += half_unit;
  };
  widen(lo.link_lengths[0], hi.link_lengths[0], 0.005);
  widen(lo.link_lengths[1], hi.link_lengths[1], 0.005);
  widen(lo.link_masses[0], hi.link_masses[0], 0.0005);
  widen(lo.link_masses[1], hi.link_masses[1], 0.0005);
  widen(lo.centers_of_mass[0], hi.centers_of_mass[0], 0.0005);
  widen(lo.centers_of_mass[1], hi.centers_of_mass[1], 0.0005);
  widen(lo.link_inertias[0], hi.link_inertias[0], 0.0005);
  widen(lo.link_inertias[1], hi.link_inertias[1], 0.0005);
  const auto th_lo = aic::model::Planar2R::dynamic_parameters(lo);
  const auto th_hi = aic::model::Planar2R::dynamic_parameters(hi);
  for (int i = 0; i < 5; ++i) {
    EXPECT_LE(th_lo[i], kTable1[static_cast<std::size_t>(i)]) << "θd" << i + 1;
    EXPECT_GE(th_hi[i], kTable1[static_cast<std::size_t>(i)]) << "θd" << i + 1;
  }
}

// The singularity measure: 1 for a rotation, 2σ1σ2/(σ1² + σ2²) in general, 0 when singular.
TEST(Singularity, RelativeDeterminantIsScaleFreeAndTracksTheConditionNumber) {
  EXPECT_DOUBLE_EQ(aic::model::relative_determinant<2>(Eigen::Matrix2d::Identity() * 7.0), 1.0);
  EXPECT_EQ(aic::model::relative_determinant<2>(Eigen::Matrix2d::Zero()), 0.0);
  Eigen::Matrix2d singular;
  singular << 1.0, 2.0, 2.0, 4.0;
  EXPECT_EQ(aic::model::relative_determinant<2>(singular), 0.0);
  for (double kappa : {1.0, 10.0, 1e4, 1e9}) {
    const Eigen::Matrix2d d = Eigen::Vector2d(3.0 * kappa, 3.0).asDiagonal();
    const double r = aic::model::relative_determinant<2>(d);
    EXPECT_NEAR(r, 2.0 * kappa / (kappa * kappa + 1.0), 1e-15 * r) << kappa;
    EXPECT_NEAR(aic::model::relative_determinant<2>(Eigen::Matrix2d(1e-6 * d)), r, 1e-12 * r);
  }
}

}  // namespace
