// The DH conversion (dh.hpp) against KDL's own DH chain (Frame::DH, inertias in the DH frames):
// tip positions and inverse-dynamics torques at random states, the lengths' names and signs, the
// edge cases of the table (α = ±π/2, zero a or d, negative d, θ offsets) and its errors.
#include "aic/chain/dh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "kdl_chain.hpp"

namespace aic::chain {
namespace {

using test::dh_row;
using test::kdl;
using test::kdl_from_chain;

constexpr double kPi = std::numbers::pi;

// KDL's chain of the DH rows themselves: Rot(z, q) then Frame::DH(a, α, d, θ offset), link i's
// inertia in DH frame i (KDL's segment tip frame), then the tip point.
KDL::Chain kdl_from_dh(const DhTable& table) {
  KDL::Chain out;
  for (const DhRow& row : table.rows) {
    out.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                                KDL::Frame::DH(row.a, row.alpha, row.d, row.theta_offset),
                                test::kdl_inertia(row.mass, row.center_of_mass, row.inertia)));
  }
  out.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed),
                              KDL::Frame(KDL::Vector(table.tip.a, 0.0, table.tip.d))));
  return out;
}

Eigen::Matrix3d random_inertia(std::mt19937& rng) {
  // R diag(principal) Rᵀ with principal moments that satisfy the triangle inequalities.
  std::uniform_real_distribution<double> u(0.01, 0.5);
  const double a = u(rng), b = u(rng), c = u(rng);
  const Eigen::Vector3d principal(b + c, a + c, a + b);
  const Eigen::Matrix3d r = Eigen::Quaterniond(Eigen::Vector4d::NullaryExpr(
                                                   4, [&](Eigen::Index) { return u(rng) - 0.25; }))
                                .normalized()
                                .toRotationMatrix();
  Eigen::Matrix3d i = r * principal.asDiagonal() * r.transpose();
  return 0.5 * (i + i.transpose());
}

// Rows that cover the edge cases: twists ±π/2, 0 and random; a and d zero, positive, negative.
DhTable edge_table(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> length(-0.6, 0.6), angle(-kPi, kPi), mass(0.5, 10.0),
      com(-0.3, 0.3);
  const double twists[] = {kPi / 2, -kPi / 2, 0.0, angle(rng)};
  DhTable table;
  for (int i = 0; i < n; ++i) {
    DhRow row;
    row.alpha = twists[(i + static_cast<int>(rng() % 4)) % 4];
    row.a = (rng() % 3 == 0) ? 0.0 : length(rng);
    row.d = (rng() % 3 == 0) ? 0.0 : length(rng);
    row.theta_offset = (rng() % 2 == 0) ? 0.0 : angle(rng);
    row.mass = mass(rng);
    row.center_of_mass = Eigen::Vector3d(com(rng), com(rng), com(rng));
    row.inertia = random_inertia(rng);
    table.rows.push_back(row);
  }
  table.tip.d = length(rng);
  table.tip.a = length(rng);
  return table;
}

Eigen::VectorXd random_vector(std::mt19937& rng, int n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Eigen::VectorXd::NullaryExpr(n, [&](Eigen::Index) { return u(rng); });
}

void expect_same_tip_and_torques(const KDL::Chain& reference, const KDL::Chain& converted,
                                 std::mt19937& rng, int n, const Eigen::Vector3d& gravity) {
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = random_vector(rng, n, kPi);
    const Eigen::VectorXd qd = random_vector(rng, n, 3.0);
    const Eigen::VectorXd qdd = random_vector(rng, n, 10.0);
    const Eigen::Vector3d x_ref = test::tip_position(reference, q);
    const Eigen::Vector3d x = test::tip_position(converted, q);
    EXPECT_LT((x - x_ref).norm(), 1e-12) << "q = " << q.transpose();
    const Eigen::VectorXd tau_ref = test::torques(reference, q, qd, qdd, gravity);
    const Eigen::VectorXd tau = test::torques(converted, q, qd, qdd, gravity);
    EXPECT_LT((tau - tau_ref).norm(), 1e-10 * (1.0 + tau_ref.norm()))
        << "q = " << q.transpose() << "\nτ(KDL DH) = " << tau_ref.transpose()
        << "\nτ(chain)  = " << tau.transpose();
  }
}

TEST(Dh, TipAndTorquesAsKdlsDhChainAtRandomStates) {
  std::mt19937 rng(2026);
  const Eigen::Vector3d gravity(0.0, 0.0, -9.81);
  for (int n = 1; n <= 4; ++n) {
    for (int table_index = 0; table_index < 10; ++table_index) {
      const DhTable table = edge_table(rng, n);
      const Chain chain = chain_from_dh(table);
      ASSERT_EQ(chain.joints.size(), static_cast<std::size_t>(n));
      expect_same_tip_and_torques(kdl_from_dh(table), kdl_from_chain(chain), rng, n, gravity);
    }
  }
}

TEST(Dh, TorquesChangeWithTheInertiasSoTheComparisonCanFail) {
  // The comparison above would pass if both sides ignored the inertias: a table whose link 2
  // centre of mass moves by 1 mm gives torques that differ by far more than its tolerance.
  std::mt19937 rng(7);
  DhTable table = edge_table(rng, 3);
  const Chain chain = chain_from_dh(table);
  table.rows[1].center_of_mass.x() += 1e-3;
  const Eigen::VectorXd q = random_vector(rng, 3, kPi), zero = Eigen::VectorXd::Zero(3);
  const Eigen::Vector3d g(0.0, 0.0, -9.81);
  const Eigen::VectorXd moved = test::torques(kdl_from_dh(table), q, zero, zero, g);
  const Eigen::VectorXd original = test::torques(kdl_from_chain(chain), q, zero, zero, g);
  EXPECT_GT((moved - original).norm(), 1e-5);
}

TEST(Dh, LengthsNamedAfterTheirParametersWithTheSignInTheDirection) {
  DhTable table;
  table.rows.resize(3);
  table.rows[0] = dh_row(0.0, kPi / 2, 0.3);
  table.rows[1] = dh_row(0.4, 0.0, -0.15);  // negative d
  table.rows[2] = dh_row(-0.02, -kPi / 2, 0.0);
  table.tip.d = 0.43;
  const Chain chain = chain_from_dh(table, "arm.dh");
  ASSERT_EQ(chain.joints.size(), 3u);
  // Joint 1: d1 along the base z (the structure that places the chain).
  ASSERT_EQ(chain.joints[0].offset.size(), 1u);
  EXPECT_EQ(chain.joints[0].offset[0].name, "d1");
  EXPECT_DOUBLE_EQ(chain.joints[0].offset[0].value, 0.3);
  EXPECT_LT((chain.joints[0].offset[0].direction - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  // Joint 2: a1 = 0 omitted; d2 = -0.15 along z_1 = Rot(x, π/2) z = -y of J_1, negated: +y.
  ASSERT_EQ(chain.joints[1].offset.size(), 1u);
  EXPECT_EQ(chain.joints[1].offset[0].name, "d2");
  EXPECT_DOUBLE_EQ(chain.joints[1].offset[0].value, 0.15);
  EXPECT_LT((chain.joints[1].offset[0].direction - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  // Joint 3: a2 along x of J_2; d3 = 0 omitted.
  ASSERT_EQ(chain.joints[2].offset.size(), 1u);
  EXPECT_EQ(chain.joints[2].offset[0].name, "a2");
  EXPECT_DOUBLE_EQ(chain.joints[2].offset[0].value, 0.4);
  EXPECT_EQ(chain.joints[2].offset[0].direction, Eigen::Vector3d::UnitX());
  // The tip: a3 = -0.02 along -x, d4 along z_3 = Rot(x, -π/2) z = +y of J_3.
  ASSERT_EQ(chain.tip.size(), 2u);
  EXPECT_EQ(chain.tip[0].name, "a3");
  EXPECT_DOUBLE_EQ(chain.tip[0].value, 0.02);
  EXPECT_EQ(chain.tip[0].direction, -Eigen::Vector3d::UnitX());
  EXPECT_EQ(chain.tip[1].name, "d4");
  EXPECT_LT((chain.tip[1].direction - Eigen::Vector3d::UnitY()).norm(), 1e-15);
  for (const Joint& j : chain.joints) {
    for (const Length& l : j.offset) EXPECT_GT(l.value, 0.0) << l.name;
  }
  EXPECT_EQ(chain.joints[1].name, "joint2");
  EXPECT_EQ(chain.joints[1].where, "arm.dh[1]");
  EXPECT_EQ(chain.source, "arm.dh");
}

TEST(Dh, InertialParametersMovedIntoTheJointFrame) {
  // Link 1 with α = π/2, a = 0.2: the centre of mass r = (0.1, 0.2, 0.3) in DH frame 1 is
  // a x + Rot(x, π/2) r = (0.3, -0.3, 0.2) in J_1, and Iyy of frame 1 becomes Izz of J_1.
  DhTable table;
  DhRow row = dh_row(0.2, kPi / 2, 0.0, 2.0);
  row.center_of_mass = Eigen::Vector3d(0.1, 0.2, 0.3);
  row.inertia = Eigen::Vector3d(0.01, 0.02, 0.03).asDiagonal();
  table.rows.push_back(row);
  const Inertial in = chain_from_dh(table).joints[0].inertial;
  EXPECT_DOUBLE_EQ(in.mass, 2.0);
  EXPECT_LT((in.center_of_mass - Eigen::Vector3d(0.3, -0.3, 0.2)).norm(), 1e-15);
  const Eigen::Matrix3d expected = Eigen::Vector3d(0.01, 0.03, 0.02).asDiagonal();
  EXPECT_LT((in.inertia - expected).norm(), 1e-15);
}

TEST(Dh, Errors) {
  EXPECT_THROW(
      {
        try {
          chain_from_dh(DhTable{}, "arm.dh");
        } catch (const std::invalid_argument& e) {
          EXPECT_STREQ(e.what(), "arm.dh: a DH table needs at least one row");
          throw;
        }
      },
      std::invalid_argument);
  const auto message = [](const DhTable& t) {
    try {
      chain_from_dh(t, "arm.dh");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  DhTable table;
  table.rows.resize(2);
  table.rows[1].d = std::nan("");
  EXPECT_EQ(message(table), "arm.dh[1].d: must be a finite number, got nan");
  table.rows[1].d = 0.0;
  table.rows[1].mass = -1e-9;  // just below 0
  EXPECT_EQ(message(table), "arm.dh[1].mass: must be >= 0 kg, got -1e-09");
  table.rows[1].mass = 0.0;  // on the limit: accepted (the PUMA's link 1)
  EXPECT_EQ(message(table), "no error");
  table.rows[0].inertia(0, 1) = 1e-3;
  EXPECT_EQ(message(table),
            "arm.dh[0].inertia: must be a finite symmetric 3x3 matrix (kg m², about the centre of "
            "mass, DH frame axes)");
}

}  // namespace
}  // namespace aic::chain
