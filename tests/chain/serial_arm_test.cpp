// The generic serial arm against the closed-form paper arm (planar2r, planar2r_horizontal):
// the paper's arm written as a Chain gives Table 1's θd in its order and the same M, C q̇, g,
// regressors and kinematics; the regressor is free of the lengths; bad chains are refused.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <string>

#include "aic/chain/serial_arm.hpp"
#include "aic/model/planar2r.hpp"
#include "aic/model/planar2r_horizontal.hpp"
#include "chains.hpp"

namespace {

using namespace aic;
using chain::testing::paper_chain;
using chain::testing::paper_physical;
using Arm2 = chain::SerialArm<2>;
using Arm3 = chain::SerialArm<3>;
const Eigen::Vector3d kGravityDown(0.0, -9.81, 0.0);

template <class A, class B>
void expect_near_relative(const A& a, const B& b, double tol, const std::string& what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  const double scale = std::max(1.0, b.cwiseAbs().maxCoeff());
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), tol * scale) << what << "\n" << a << "\nvs\n" << b;
}

struct State {
  Eigen::Vector2d q, qd, qdd, f;
};

std::vector<State> random_states(unsigned seed, int count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  std::vector<State> s(static_cast<std::size_t>(count));
  for (auto& x : s) {
    x.q = {u(rng), u(rng)};
    x.qd = {u(rng), u(rng)};
    x.qdd = {u(rng), u(rng)};
    x.f = {10 * u(rng), 10 * u(rng)};
  }
  return s;
}

// Everything the controller and the plant use, generic against closed form, at random states.
template <class Closed>
void expect_same_as(const Arm2& arm, const Closed& closed,
                    const typename Closed::DynamicParameters& thd_closed,
                    const Arm2::DynamicParameters& thd, const Arm2::KinematicParameters& thk) {
  const typename Closed::KinematicParameters thk_closed = thk;
  for (const auto& s : random_states(7, 50)) {
    const auto k = arm.configure(s.q);
    const auto kc = closed.configure(s.q);
    expect_near_relative(arm.inertia(k, thd), closed.inertia(kc, thd_closed), 1e-12, "M");
    expect_near_relative(arm.coriolis_times_velocity(k, s.qd, thd),
                         closed.coriolis_times_velocity(kc, s.qd, thd_closed), 1e-12, "C q̇");
    expect_near_relative(arm.gravity(k, thd), closed.gravity(kc, thd_closed), 1e-12, "g");
    expect_near_relative(arm.dynamic_regressor(k, s.qd, s.qdd),
                         closed.dynamic_regressor(kc, s.qd, s.qdd), 1e-12, "Y_d");
    expect_near_relative(arm.forward_kinematics(k, thk), closed.forward_kinematics(kc, thk_closed),
                         1e-12, "x");
    expect_near_relative(arm.joint_origins(k, thk), closed.joint_origins(kc, thk_closed), 1e-12,
                         "joint origins");
    expect_near_relative(arm.jacobian(k, thk), closed.jacobian(kc, thk_closed), 1e-12, "J");
    expect_near_relative(arm.jacobian_derivative_times_velocity(k, s.qd, thk),
                         closed.jacobian_derivative_times_velocity(kc, s.qd, thk_closed), 1e-12,
                         "J̇ q̇");
    expect_near_relative(arm.kinematic_regressor(k, s.qd), closed.kinematic_regressor(kc, s.qd),
                         1e-12, "Y_k");
    expect_near_relative(arm.contact_regressor(k, s.f), closed.contact_regressor(kc, s.f), 1e-12,
                         "Y_e");
  }
}

void expect_parameters_relative(const Arm2::DynamicParameters& th,
                                const Eigen::VectorXd& expected) {
  ASSERT_EQ(th.size(), expected.size());
  for (int k = 0; k < th.size(); ++k)
    EXPECT_NEAR(th[k], expected[k], 1e-12 * std::fabs(expected[k])) << "θd" << k + 1;
}

TEST(PaperArm, DynamicParametersAreTable1sInItsOrder) {
  const Arm2 arm(paper_chain(paper_physical()), kGravityDown);
  ASSERT_EQ(arm.dynamic_parameter_count(), 5);
  ASSERT_EQ(arm.kinematic_parameter_count(), 2);
  const auto th = arm.dynamic_parameters(paper_chain(paper_physical()));
  expect_parameters_relative(th, model::dynamic_parameters_of(paper_physical()));
  EXPECT_EQ(arm.kinematic_parameters(paper_chain(paper_physical())), Eigen::Vector2d(0.45, 0.45));
  // By name, with their units: the lengths inside products with inertial parameters.
  EXPECT_EQ(arm.dynamic_parameter_formula(0), "θd1 = J1zz + l_elbow²·m2 + J2zz");
  EXPECT_EQ(arm.dynamic_parameter_formula(1), "θd2 = −l_elbow·h2y");
  EXPECT_EQ(arm.dynamic_parameter_formula(2), "θd3 = J2zz");
  EXPECT_EQ(arm.dynamic_parameter_formula(3), "θd4 = −g·h1y + g·l_elbow·m2");
  EXPECT_EQ(arm.dynamic_parameter_formula(4), "θd5 = −g·h2y");
  EXPECT_EQ(arm.dynamic_parameter_units(),
            (std::vector<std::string>{"N m s²/rad", "N m s²/rad", "N m s²/rad", "N m", "N m"}));
  EXPECT_EQ(arm.kinematic_parameter_names(), (std::vector<std::string>{"elbow", "tip"}));
  EXPECT_EQ(arm.task_axes(), (std::array<int, 2>{0, 1}));
}

TEST(PaperArm, MatchesPlanar2rAtRandomStates) {
  const auto chain = paper_chain(paper_physical());
  const Arm2 arm(chain, kGravityDown);
  const model::Planar2R closed{};
  expect_same_as(arm, closed, model::dynamic_parameters_of(paper_physical()),
                 arm.dynamic_parameters(chain), arm.kinematic_parameters(chain));
}

// With other lengths, masses and a payload the five keep their form: physical.hpp's payload
// formulas (m2 lc2 → m2 lc2 + m_p l2, J2 → J2 + m_p l2² + I_p, m2 → m2 + m_p).
TEST(PaperArm, PayloadAtTheTipMatchesThePhysicalFormulas) {
  auto a = paper_physical();
  a.link_lengths << 0.52, 0.38;
  a.payload_mass = 1.7;
  a.payload_inertia = 0.004;
  const auto chain = paper_chain(a);
  const Arm2 arm(chain, kGravityDown);
  ASSERT_EQ(arm.dynamic_parameter_count(), 5);
  expect_parameters_relative(arm.dynamic_parameters(chain), model::dynamic_parameters_of(a));
  const model::Planar2R closed{};
  expect_same_as(arm, closed, model::dynamic_parameters_of(a), arm.dynamic_parameters(chain),
                 arm.kinematic_parameters(chain));
}

// Gravity normal to the plane: g(q) ≡ 0 and θd is planar2r_horizontal's three.
TEST(PaperArm, GravityNormalToThePlaneGivesTheHorizontalArmsThree) {
  const auto chain = paper_chain(paper_physical());
  for (const double sign : {-1.0, 1.0}) {
    const Arm2 arm(chain, {0.0, 0.0, sign * 9.81});
    ASSERT_EQ(arm.dynamic_parameter_count(), 3);
    const Eigen::VectorXd expected = model::dynamic_parameters_of(paper_physical()).head<3>();
    expect_parameters_relative(arm.dynamic_parameters(chain), expected);
    const model::Planar2RHorizontal closed{};
    expect_same_as(arm, closed, expected, arm.dynamic_parameters(chain),
                   arm.kinematic_parameters(chain));
  }
}

// The plane of motion normal to base x or y: the task is the tip's (y, z) or (z, x). Joint 1's
// rotation permutes the axes cyclically (z → x, x → y, y → z, or z → y, ...), so in those
// coordinates the arm is the paper's.
TEST(PaperArm, PlanesNormalToXOrYTakeTheRightHandedCoordinates) {
  Eigen::Matrix3d to_x, to_y;
  to_x << 0, 0, 1, 1, 0, 0, 0, 1, 0;  // columns: x → y, y → z, z → x
  to_y = to_x.transpose();            // z → y, x → z, y → x
  const std::array<std::pair<Eigen::Matrix3d, std::array<int, 2>>, 2> cases{
      {{to_x, {1, 2}}, {to_y, {2, 0}}}};
  for (const auto& [rotation, axes] : cases) {
    auto chain = paper_chain(paper_physical());
    chain.joints[0].rotation = rotation;
    const Arm2 arm(chain, rotation * kGravityDown);
    EXPECT_EQ(arm.task_axes(), axes);
    ASSERT_EQ(arm.dynamic_parameter_count(), 5);
    const model::Planar2R closed{};
    expect_same_as(arm, closed, model::dynamic_parameters_of(paper_physical()),
                   arm.dynamic_parameters(chain), arm.kinematic_parameters(chain));
  }
}

TEST(PaperArm, InverseKinematicsMatchesPlanar2r) {
  const auto chain = paper_chain(paper_physical());
  const Arm2 arm(chain, kGravityDown);
  const auto thk = arm.kinematic_parameters(chain);
  const model::Planar2R closed{};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3.1, 3.1);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector2d q(u(rng), u(rng));
    const Eigen::Vector2d x = closed.forward_kinematics(closed.configure(q), Eigen::Vector2d(thk));
    for (const auto elbow : {model::Elbow::kPositive, model::Elbow::kNegative}) {
      const auto expected = closed.inverse_kinematics(x, Eigen::Vector2d(thk), elbow);
      const auto got = arm.inverse_kinematics(x, thk, elbow);
      ASSERT_TRUE(expected && got);
      const Eigen::Vector2d wrapped(std::remainder((*expected)[0], 2 * std::numbers::pi),
                                    (*expected)[1]);
      EXPECT_LE((*got - wrapped).cwiseAbs().maxCoeff(), 1e-9) << x.transpose();
    }
  }
  // Just inside the outer boundary of the workspace, and just outside it.
  EXPECT_TRUE(arm.inverse_kinematics({0.0, -0.9 + 1e-9}, thk, model::Elbow::kPositive));
  EXPECT_FALSE(arm.inverse_kinematics({0.0, -0.9 - 1e-6}, thk, model::Elbow::kPositive));
  EXPECT_FALSE(arm.inverse_kinematics({0.3, 1.2}, thk, model::Elbow::kNegative));
}

// The lengths live in θd only: two arms that differ only in their lengths have the same Y_d at
// the same state, and different θd.
TEST(Regressor, DoesNotDependOnTheLengths) {
  auto a = paper_physical();
  const Arm2 paper(paper_chain(a), kGravityDown);
  a.link_lengths << 0.61, 0.27;
  const Arm2 other(paper_chain(a), kGravityDown);
  for (const auto& s : random_states(11, 20))
    EXPECT_EQ(paper.dynamic_regressor(paper.configure(s.q), s.qd, s.qdd),
              other.dynamic_regressor(other.configure(s.q), s.qd, s.qdd));
  const auto th_paper = paper.dynamic_parameters(paper_chain(paper_physical()));
  const auto th_other = other.dynamic_parameters(paper_chain(a));
  EXPECT_NE(th_paper[1], th_other[1]);  // θd2 = m2 l1 lc2
  EXPECT_EQ(th_paper[2], th_other[2]);  // θd3 = J2 has no length

  // The same for a spatial chain: only the lengths differ.
  auto c = chain::testing::random_chain(5);
  const Arm3 one(c, {0.3, -9.7, 1.1});
  for (auto& j : c.joints)
    for (auto& l : j.offset) l.value *= 1.37;
  for (auto& l : c.tip) l.value *= 0.8;
  const Arm3 two(c, {0.3, -9.7, 1.1});
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng)), qd(u(rng), u(rng), u(rng)),
        qdd(u(rng), u(rng), u(rng));
    EXPECT_EQ(one.dynamic_regressor(one.configure(q), qd, qdd),
              two.dynamic_regressor(two.configure(q), qd, qdd));
  }
  EXPECT_GT(
      (one.dynamic_parameters(chain::testing::random_chain(5)) - two.dynamic_parameters(c)).norm(),
      1e-3);
}

// The joints' origins of a spatial chain: joint i turns x − o_i, so J's column i is
// z_i × (x − o_i) (J is held against finite differences and KDL elsewhere); the first joint's
// origin, the base offset, does not move.
TEST(JointOrigins, EachJointTurnsTheTipAboutItsOrigin) {
  for (unsigned seed : {3u, 5u, 8u}) {
    const auto c = chain::testing::random_chain(seed, 3, 2);
    const Arm3 arm(c, kGravityDown);
    const auto thk = arm.kinematic_parameters(c);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    Eigen::Vector3d first = Eigen::Vector3d::Constant(std::nan(""));
    for (int n = 0; n < 20; ++n) {
      const Eigen::Vector3d q(u(rng), u(rng), u(rng));
      const auto k = arm.configure(q);
      const Eigen::Matrix3d o = arm.joint_origins(k, thk);
      const Eigen::Vector3d x = arm.forward_kinematics(k, thk);
      const Arm3::Jacobian j = arm.jacobian(k, thk);
      for (int i = 0; i < 3; ++i) {
        expect_near_relative(j.col(i), k.axes.col(i).cross(x - o.col(i)), 1e-12,
                             "J column " + std::to_string(i) + ", seed " + std::to_string(seed));
      }
      if (n == 0) first = o.col(0);
      EXPECT_EQ(o.col(0), first) << "the first joint's origin moved";
    }
  }
}

// ---- Errors -------------------------------------------------------------------------------

std::string error_of(const auto& construct) {
  try {
    construct();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Errors, TwoJointsMustBePlanarAlongABaseAxis) {
  auto c = paper_chain(paper_physical());
  c.joints[1].axis = Eigen::Vector3d(0.0, 0.1, 1.0).normalized();
  EXPECT_EQ(error_of([&] { Arm2(c, kGravityDown); }),
            "joint 'elbow' (paper.urdf:20): its axis is not parallel to that of joint 'shoulder' "
            "(paper.urdf:10): a 2-joint chain must be planar (n = m = 2)");
  // Parallel to each other, but not along a coordinate axis of the base.
  c = paper_chain(paper_physical());
  c.joints[0].rotation = chain::testing::rot_x(0.3);
  EXPECT_EQ(error_of([&] { Arm2(c, kGravityDown); }),
            "joint 'shoulder' (paper.urdf:10): a 2-joint chain must be planar with its joint axes "
            "along a base-frame coordinate axis; this axis is not");
  // Just inside: an axis 1e-12 off the base axis is taken as along it.
  c = paper_chain(paper_physical());
  c.joints[0].rotation = chain::testing::rot_x(1e-12);
  EXPECT_EQ(error_of([&] { Arm2(c, kGravityDown); }), "(no error)");
}

TEST(Errors, ThreeParallelAxesArePlanar) {
  auto c = chain::testing::random_chain(1);
  for (auto& j : c.joints) {
    j.rotation.setIdentity();
    j.axis = Eigen::Vector3d::UnitY();
  }
  EXPECT_EQ(error_of([&] { Arm3(c, kGravityDown); }),
            "joint 'joint3' (random.urdf:3): all three joint axes are parallel: the chain is "
            "planar, its tip moves in a plane (m = 2 ≠ n = 3)");
  c.joints[2].axis = Eigen::Vector3d(0.0, 1.0, 1e-6).normalized();  // just not parallel
  EXPECT_EQ(error_of([&] { Arm3(c, kGravityDown); }), "(no error)");
}

TEST(Errors, JointCountMustBeTheModels) {
  EXPECT_EQ(error_of([&] { Arm3(paper_chain(paper_physical()), kGravityDown); }),
            "paper.urdf: the chain has 2 joints; this model needs 3 (n = m = 3)");
  EXPECT_EQ(error_of([&] { Arm2(chain::testing::random_chain(1), kGravityDown); }),
            "random1: the chain has 3 joints; this model needs 2 (n = m = 2)");
  EXPECT_EQ(error_of([&] { Arm3(chain::testing::random_chain(1, 4), kGravityDown); }),
            "random1: the chain has 4 joints; this model needs 3 (n = m = 3)");
}

TEST(Errors, ZeroAxisOrDirectionAndBadRotation) {
  auto c = paper_chain(paper_physical());
  c.joints[1].axis.setZero();
  EXPECT_EQ(error_of([&] { Arm2(c, kGravityDown); }),
            "joint 'elbow' (paper.urdf:20): the axis is zero or not finite");
  c = paper_chain(paper_physical());
  c.joints[1].offset[0].direction.setZero();
  EXPECT_EQ(error_of([&] { Arm2(c, kGravityDown); }),
            "joint 'elbow' (paper.urdf:20): the direction of length 'elbow' is zero or not finite");
  c = paper_chain(paper_physical());
  c.joints[1].rotation(0, 0) = 2.0;
  EXPECT_EQ(error_of([&] { Arm2(c, kGravityDown); }),
            "joint 'elbow' (paper.urdf:20): its rotation is not a rotation matrix");
  c = paper_chain(paper_physical());
  c.joints[0].inertial.mass = -1.0;
  EXPECT_EQ(error_of([&] { Arm2(c, kGravityDown); }),
            "joint 'shoulder' (paper.urdf:10): the mass of link 'upper_arm' is negative or not "
            "finite");
}

// θk holds at most kMaxKinematicParameters = 9 lengths: 9 is accepted, 10 refused.
TEST(Errors, TooManyLengths) {
  auto c = chain::testing::random_chain(4, 3, 3);  // 3 per offset: joints 2, 3 and the tip
  EXPECT_EQ(Arm3(c, kGravityDown).kinematic_parameter_count(), Arm3::kMaxKinematicParameters);
  c.tip.push_back({"extra", 0.1, Eigen::Vector3d::UnitX()});
  EXPECT_EQ(error_of([&] { Arm3(c, kGravityDown); }),
            "random4: 10 lengths of joints 2.. and the tip (θk), more than the model's bound of 9");
}

// A planar chain's θk holds at most 6 lengths (two offsets of three): 6 accepted, 7 refused.
TEST(Errors, TooManyLengthsOfAPlanarChain) {
  auto c = paper_chain(paper_physical());  // one length at the elbow, one at the tip
  for (auto* offset : {&c.joints[1].offset, &c.tip}) {
    offset->push_back({"x", 0.01, Eigen::Vector3d::UnitX()});
    offset->push_back({"z", 0.01, Eigen::Vector3d::UnitZ()});
  }
  EXPECT_EQ(Arm2(c, kGravityDown).kinematic_parameter_count(), Arm2::kMaxKinematicParameters);
  c.tip.push_back({"extra", 0.1, Eigen::Vector3d::UnitX()});
  EXPECT_EQ(
      error_of([&] { Arm2(c, kGravityDown); }),
      c.source + ": 7 lengths of joints 2.. and the tip (θk), more than the model's bound of 6");
}

// θd and θk of another chain: only with this model's structure.
TEST(Errors, ParametersOfAChainWithAnotherStructure) {
  const auto chain = paper_chain(paper_physical());
  const Arm2 arm(chain, kGravityDown);
  auto other = chain;
  other.joints[1].axis = -other.joints[1].axis;
  EXPECT_EQ(error_of([&] { arm.dynamic_parameters(other); }),
            "joint 'elbow' (paper.urdf:20): its axis differs from the model's");
  other = chain;
  other.tip.push_back({"more", 0.1, Eigen::Vector3d::UnitX()});
  EXPECT_EQ(error_of([&] { arm.kinematic_parameters(other); }),
            "paper.urdf: tip: 2 lengths, the model's structure has 1");
  // A centre of mass off the link's line, where the model's structure has it on the line.
  other = chain;
  other.joints[1].inertial.center_of_mass.x() = 0.01;
  EXPECT_EQ(error_of([&] { arm.dynamic_parameters(other); }),
            "joint 'elbow' (paper.urdf:20): h2x of link 'forearm' is 0.038800000000000001, but it "
            "is zero in the chain the model was derived from (a zero is structure)");
  // Other values of the same structure are fine.
  other = paper_chain(paper_physical());
  other.joints[1].inertial.mass = 5.0;
  other.tip[0].value = 0.3;
  EXPECT_EQ(error_of([&] { arm.dynamic_parameters(other); }), "(no error)");
}

// A closed loop configures q once for its plant and its controller when their arms configure
// alike (model::same_configuration): models of the same structure, whatever its values; with a
// joint axis turned, a length's direction or a joint frame's rotation changed, they do not.
TEST(Configuration, SharedOnlyBetweenModelsOfTheSameStructure) {
  const auto chain = paper_chain(paper_physical());
  const Arm2 arm(chain, kGravityDown);
  auto other = chain;
  other.joints[1].inertial.mass = 5.0;
  other.tip[0].value = 0.3;
  const Arm2 same(other, kGravityDown);
  EXPECT_TRUE(model::same_configuration(arm, same));
  const Eigen::Vector2d q(0.7, -1.9);
  const auto a = arm.configure(q), b = same.configure(q);
  EXPECT_EQ(a.phi, b.phi);
  EXPECT_EQ(a.w.leftCols(2), b.w.leftCols(2));
  other = chain;
  other.joints[1].axis = -other.joints[1].axis;
  EXPECT_FALSE(model::same_configuration(arm, Arm2(other, kGravityDown)));
  other = chain;
  other.tip[0].direction = Eigen::Vector3d::UnitX();
  EXPECT_FALSE(model::same_configuration(arm, Arm2(other, kGravityDown)));

  const Eigen::Vector3d down(0.0, 0.0, -9.81);
  const auto puma = chain::testing::puma_like_chain();
  const Arm3 arm3(puma, down);
  auto other3 = puma;
  other3.joints[2].inertial.mass *= 2.0;
  EXPECT_TRUE(model::same_configuration(arm3, Arm3(other3, down)));
  other3 = puma;
  other3.joints[2].rotation = chain::testing::rot_x(0.3) * other3.joints[2].rotation;
  EXPECT_FALSE(model::same_configuration(arm3, Arm3(other3, down)));
  other3 = puma;
  other3.joints[1].axis = -other3.joints[1].axis;
  EXPECT_FALSE(model::same_configuration(arm3, Arm3(other3, down)));

  // The closed forms hold no data: always.
  EXPECT_TRUE(model::same_configuration(model::Planar2R{}, model::Planar2R{}));
}

}  // namespace
