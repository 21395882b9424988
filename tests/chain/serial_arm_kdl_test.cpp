// The generic serial arm against KDL (Orocos Kinematics and Dynamics Library), an independent
// implementation: Y_d θd against its recursive Newton–Euler torques, M and g against
// ChainDynParam, the forward kinematics against ChainFkSolverPos_recursive; J, J̇ q̇ and Y_k θk
// against central finite differences of the forward kinematics; Y_e θk = Jᵀ f; the base set's
// rank. For the paper's arm, a spatial 3-joint chain of random structure, a PUMA-560-like chain.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <random>

#include "aic/chain/serial_arm.hpp"
#include "chains.hpp"

namespace {

using namespace aic;

KDL::Vector kdl(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

// Joint i's segment: the joint at the joint frame's origin (the offset, in the previous frame)
// about its axis there, the segment's tip frame is the joint frame (rotation · Rot(axis, q)), and
// the link's inertia in it. A last fixed segment carries the tip point.
KDL::Chain to_kdl(const chain::Chain& c) {
  KDL::Chain out;
  for (const auto& j : c.joints) {
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();
    for (const auto& l : j.offset) origin += l.value * l.direction.normalized();
    const Eigen::Matrix3d& r = j.rotation;
    const KDL::Rotation rot(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1),
                            r(2, 2));
    const Eigen::Matrix3d& i = j.inertial.inertia;
    const KDL::RigidBodyInertia inertia(
        j.inertial.mass, kdl(j.inertial.center_of_mass),
        KDL::RotationalInertia(i(0, 0), i(1, 1), i(2, 2), i(0, 1), i(0, 2), i(1, 2)));
    out.addSegment(KDL::Segment(
        j.link, KDL::Joint(j.name, kdl(origin), kdl(r * j.axis.normalized()), KDL::Joint::RotAxis),
        KDL::Frame(rot, kdl(origin)), inertia));
  }
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();
  for (const auto& l : c.tip) tip += l.value * l.direction.normalized();
  out.addSegment(KDL::Segment("tip", KDL::Joint(KDL::Joint::Fixed), KDL::Frame(kdl(tip))));
  return out;
}

template <int N>
KDL::JntArray jnt(const Eigen::Matrix<double, N, 1>& v) {
  KDL::JntArray a(N);
  for (int i = 0; i < N; ++i) a(static_cast<unsigned>(i)) = v[i];
  return a;
}

double relative_error(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / std::max(1e-300, b.norm());
}

// Y_d θd = τ of KDL's Newton–Euler, M and g of ChainDynParam; the forward kinematics of
// ChainFkSolverPos_recursive; at random states; and the rank of Y_d stacked over 50 states.
// The rank of the standard parameterization at the chain's lengths: Y_d · ∂θd/∂π stacked, π the
// inertial symbols (each monomial of θd holds exactly one). The minimal base-parameter count.
int minimal_base_count(const chain::Derivation& d, const chain::Chain& c,
                       const Eigen::MatrixXd& stacked) {
  const auto values = chain::symbol_values(d, c);
  const int p = static_cast<int>(d.parameters.size());
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(p, static_cast<Eigen::Index>(values.size()));
  for (int k = 0; k < p; ++k)
    for (const auto& m : d.parameters[static_cast<std::size_t>(k)]) {
      int inertial = -1;
      double rest = m.coefficient;
      for (int x : m.symbols) {
        const auto kind = d.symbols[static_cast<std::size_t>(x)].kind;
        if (kind != chain::Symbol::Kind::kLength && kind != chain::Symbol::Kind::kGravity) {
          EXPECT_EQ(inertial, -1) << "a monomial with two inertial symbols";
          inertial = x;
        } else {
          rest *= values[static_cast<std::size_t>(x)];
        }
      }
      EXPECT_GE(inertial, 0) << "a monomial without an inertial symbol";
      if (inertial >= 0) jac(k, inertial) += rest;
    }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(stacked * jac);
  const auto sv = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < sv.size(); ++i) rank += sv[i] > 1e-9 * sv[0] ? 1 : 0;
  return rank;
}

template <int N>
void check_against_kdl(const chain::Chain& c, const Eigen::Vector3d& gravity, int expected_p,
                       int expected_minimal) {
  using Arm = chain::SerialArm<N>;
  using V = typename Arm::JointVector;
  const Arm arm(c, gravity);
  ASSERT_EQ(arm.dynamic_parameter_count(), expected_p) << c.source;
  const auto thd = arm.dynamic_parameters(c);
  const auto thk = arm.kinematic_parameters(c);
  const KDL::Chain kc = to_kdl(c);
  KDL::ChainIdSolver_RNE rne(kc, kdl(gravity));
  KDL::ChainDynParam dyn(kc, kdl(gravity));
  KDL::ChainFkSolverPos_recursive fk(kc);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  Eigen::MatrixXd stacked(50 * N, expected_p);
  for (int s = 0; s < 50; ++s) {
    V q, qd, qdd;
    for (int i = 0; i < N; ++i) q[i] = u(rng), qd[i] = u(rng), qdd[i] = u(rng);
    const auto k = arm.configure(q);
    KDL::JntArray tau(N);
    KDL::Wrenches none(kc.getNrOfSegments(), KDL::Wrench::Zero());
    ASSERT_GE(rne.CartToJnt(jnt<N>(q), jnt<N>(qd), jnt<N>(qdd), none, tau), 0);
    const auto y = arm.dynamic_regressor(k, qd, qdd);
    stacked.middleRows(s * N, N) = y;
    EXPECT_LE(relative_error(y * thd, tau.data), 1e-10) << c.source << " Y_d θd vs RNE";
    // The plant's side: M q̈ + C q̇ + g from the same terms.
    const V plant =
        arm.inertia(k, thd) * qdd + arm.coriolis_times_velocity(k, qd, thd) + arm.gravity(k, thd);
    EXPECT_LE(relative_error(plant, tau.data), 1e-10) << c.source << " M q̈ + C q̇ + g vs RNE";
    KDL::JntSpaceInertiaMatrix m(N);
    dyn.JntToMass(jnt<N>(q), m);
    const Eigen::MatrixXd mk = m.data;
    EXPECT_LE((arm.inertia(k, thd) - mk).norm(), 1e-10 * mk.norm()) << c.source << " M";
    KDL::JntArray g(N);
    dyn.JntToGravity(jnt<N>(q), g);
    // Relative to 1 N m where g vanishes (gravity normal to a planar chain's plane).
    EXPECT_LE((arm.gravity(k, thd) - g.data).norm(), 1e-10 * std::max(1.0, g.data.norm()))
        << c.source << " g";
    KDL::Frame tip;
    fk.JntToCart(jnt<N>(q), tip);
    const Eigen::Vector3d x(tip.p.x(), tip.p.y(), tip.p.z());
    const auto axes = arm.task_axes();
    const auto xm = arm.forward_kinematics(k, thk);
    for (int i = 0; i < N; ++i)
      EXPECT_NEAR(xm[i], x[axes[static_cast<std::size_t>(i)]], 1e-12) << c.source << " x";
  }
  // The base set: full column rank p over 50 random states.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(stacked);
  const auto sv = svd.singularValues();
  EXPECT_GT(sv[expected_p - 1], 1e-3 * sv[0]) << c.source << " smallest singular value";
  // The same torques from fewer numbers once the lengths are known: the minimal set.
  EXPECT_EQ(minimal_base_count(arm.derivation(), c, stacked), expected_minimal) << c.source;
}

// J, J̇ q̇, Y_k θk against central differences of the forward kinematics; Y_e θk = Jᵀ f.
template <int N>
void check_kinematics(const chain::Chain& c) {
  using Arm = chain::SerialArm<N>;
  using V = typename Arm::JointVector;
  const Arm arm(c, {0.0, -9.81, 0.0});
  const auto thk = arm.kinematic_parameters(c);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const double h = 1e-5;
  for (int s = 0; s < 30; ++s) {
    V q, qd;
    for (int i = 0; i < N; ++i) q[i] = u(rng), qd[i] = u(rng);
    typename Arm::TaskVector f;
    for (int i = 0; i < N; ++i) f[i] = 10 * u(rng);
    const auto k = arm.configure(q);
    const auto j = arm.jacobian(k, thk);
    auto x_at = [&](const V& qq) ->
        typename Arm::TaskVector { return arm.forward_kinematics(arm.configure(qq), thk); };
    auto j_at = [&](const V& qq) ->
        typename Arm::Jacobian { return arm.jacobian(arm.configure(qq), thk); };
    for (int i = 0; i < N; ++i) {
      const V e = V::Unit(i) * h;
      const Eigen::VectorXd column = (x_at(q + e) - x_at(q - e)) / (2 * h);
      EXPECT_LE((j.col(i) - column).norm(), 1e-8) << c.source << " J column " << i;
    }
    // d/dt (J q̇) along q(t) = q + t q̇ with q̇ constant: J̇ q̇.
    const Eigen::VectorXd jdqd = (j_at(q + h * qd) * qd - j_at(q - h * qd) * qd) / (2 * h);
    EXPECT_LE((arm.jacobian_derivative_times_velocity(k, qd, thk) - jdqd).norm(), 1e-7)
        << c.source << " J̇ q̇";
    const Eigen::VectorXd xdot = (x_at(q + h * qd) - x_at(q - h * qd)) / (2 * h);
    EXPECT_LE((arm.kinematic_regressor(k, qd) * thk - xdot).norm(), 1e-8) << c.source << " Y_k";
    EXPECT_LE((arm.kinematic_regressor(k, qd) * thk - j * qd).norm(), 1e-13) << c.source;
    EXPECT_LE((arm.contact_regressor(k, f) * thk - j.transpose() * f).norm(), 1e-12)
        << c.source << " Y_e";
  }
}

const Eigen::Vector3d kDown(0.0, -9.81, 0.0);

// The paper's arm: Table 1's five.
TEST(AgainstKdl, PaperArm) {
  check_against_kdl<2>(chain::testing::paper_chain(chain::testing::paper_physical()), kDown, 5, 4);
  check_against_kdl<2>(chain::testing::paper_chain(chain::testing::paper_physical()),
                       {0.0, 0.0, -9.81}, 3, 3);
  check_kinematics<2>(chain::testing::paper_chain(chain::testing::paper_physical()));
}

// A planar 2-joint chain with every inertial parameter nonzero (centres of mass off the links'
// lines): per link the moment about the axis and two first moments, the elbow length with both;
// p = 8, the bound of a planar chain (serial_arm.hpp), with gravity in the plane.
TEST(AgainstKdl, PlanarChainWithOffsetCentresOfMass) {
  auto c = chain::testing::paper_chain(chain::testing::paper_physical());
  c.joints[0].inertial.center_of_mass.x() = 0.02;
  c.joints[1].inertial.center_of_mass << -0.03, -0.05, 0.01;
  c.joints[1].inertial.inertia(0, 1) = c.joints[1].inertial.inertia(1, 0) = 0.001;
  check_against_kdl<2>(c, kDown, chain::SerialArm<2>::kMaxDynamicParameters, 6);
  check_against_kdl<2>(c, {0.0, 0.0, -9.81}, 4, 4);
}

// A spatial chain of random structure, inertias and lengths (one per offset), gravity along a
// random direction: p = 23 (the minimal base set of such a chain has 17; the difference is the
// products with a length kept apart from the same inertial parameter without it, as the paper's
// θd2 = l1 m2 lc2 and θd5 = g m2 lc2).
TEST(AgainstKdl, RandomSpatialChain) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const auto c = chain::testing::random_chain(seed);
    check_against_kdl<3>(c, Eigen::Vector3d(0.4, -9.6, 1.3), 23, 17);
    check_kinematics<3>(c);
  }
}

// The largest base set: three lengths in random directions per offset (the offsets of joints 2
// and 3 span space): p = 25 = kMaxDynamicParameters.
TEST(AgainstKdl, GenericChainReachesTheBound) {
  for (unsigned seed : {9u, 10u, 11u}) {
    const auto c = chain::testing::random_chain(seed, 3, 3);
    check_against_kdl<3>(c, Eigen::Vector3d(0.4, -9.6, 1.3),
                         chain::SerialArm<3>::kMaxDynamicParameters, 17);
    check_kinematics<3>(c);
  }
}

// The PUMA 560's geometry (gravity along −z of the base, as it stands): p = 13.
TEST(AgainstKdl, PumaLikeChain) {
  check_against_kdl<3>(chain::testing::puma_like_chain(), {0.0, 0.0, -9.81}, 13, 12);
  check_kinematics<3>(chain::testing::puma_like_chain());
}

}  // namespace
