// The URDF reader (urdf.hpp): the shipped arms read as the paper's planar2r and as the PUMA's DH
// table, fixed links merged without changing kinematics or dynamics (held against KDL chains of
// the unmerged file), and every refusal with its message (file, line, element, what aic accepts).
#include "aic/chain/urdf.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

#include "aic/chain/dh.hpp"
#include "aic/model/planar2r.hpp"
#include "kdl_chain.hpp"

namespace aic::chain {
namespace {

using test::dh_row;
using test::kdl;
using test::kdl_from_chain;

constexpr double kPi = std::numbers::pi;
const std::string kArms = std::string(AIC_SOURCE_DIR) + "/configs/arms/";

Eigen::VectorXd random_vector(std::mt19937& rng, int n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Eigen::VectorXd::NullaryExpr(n, [&](Eigen::Index) { return u(rng); });
}

std::string error_of(const std::string& text, const UrdfOptions& options = {}) {
  try {
    read_urdf_string(text, "arm.urdf", options);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

// ---------------------------------------------------------------------------------------------
// The paper's arm.

TEST(PaperUrdf, LengthsMassesInertiasLimitsAndFrictionAsDocsModelMd) {
  const Chain chain = read_urdf(kArms + "paper_2r.urdf");
  EXPECT_EQ(chain.base, "base");
  EXPECT_EQ(chain.tip_link, "tip");
  ASSERT_EQ(chain.joints.size(), 2u);
  const Joint& j1 = chain.joints[0];
  const Joint& j2 = chain.joints[1];
  EXPECT_EQ(j1.name, "shoulder");
  EXPECT_EQ(j2.name, "elbow");
  EXPECT_EQ(j1.where, kArms + "paper_2r.urdf:18");
  EXPECT_EQ(j2.where, kArms + "paper_2r.urdf:33");
  EXPECT_TRUE(j1.offset.empty());  // joint 1 at the base origin
  ASSERT_EQ(j2.offset.size(), 1u);
  EXPECT_EQ(j2.offset[0].name, "elbow");
  EXPECT_DOUBLE_EQ(j2.offset[0].value, 0.45);  // l1
  EXPECT_EQ(j2.offset[0].direction, -Eigen::Vector3d::UnitY());
  ASSERT_EQ(chain.tip.size(), 1u);
  EXPECT_EQ(chain.tip[0].name, "tip");
  EXPECT_DOUBLE_EQ(chain.tip[0].value, 0.45);  // l2
  EXPECT_EQ(chain.tip[0].direction, -Eigen::Vector3d::UnitY());
  for (const Joint* j : {&j1, &j2}) {
    EXPECT_EQ(j->axis, Eigen::Vector3d::UnitZ());
    EXPECT_EQ(j->rotation, Eigen::Matrix3d::Identity());
  }
  EXPECT_DOUBLE_EQ(j1.inertial.mass, 23.902);
  EXPECT_DOUBLE_EQ(j2.inertial.mass, 3.880);
  EXPECT_LT((j1.inertial.center_of_mass - Eigen::Vector3d(0, -0.091, 0)).norm(), 1e-15);
  EXPECT_LT((j2.inertial.center_of_mass - Eigen::Vector3d(0, -0.048, 0)).norm(), 1e-15);
  EXPECT_NEAR(j1.inertial.inertia(2, 2), 1.266, 1e-14);
  EXPECT_NEAR(j2.inertial.inertia(2, 2), 0.093, 1e-14);
  EXPECT_EQ(j1.effort_limit, 150.0);
  EXPECT_EQ(j2.effort_limit, 15.0);
  EXPECT_DOUBLE_EQ(j1.damping, 2.288);
  EXPECT_DOUBLE_EQ(j2.damping, 0.175);
  EXPECT_DOUBLE_EQ(j1.friction, (7.17 + 8.049) / 2);
  EXPECT_DOUBLE_EQ(j2.friction, 1.734);
}

TEST(PaperUrdf, KinematicsAndTorquesArePlanar2rsWithTheReyesKellyParameters) {
  // planar2r's x(q), and its τ = Y_d θd with θd from the physical values (docs/model.md), against
  // KDL's chain of the file with gravity (0, -9.81, 0).
  const Chain chain = read_urdf(kArms + "paper_2r.urdf");
  const KDL::Chain kdl_chain = kdl_from_chain(chain);
  model::PhysicalParameters physical;
  physical.link_lengths = {0.45, 0.45};
  physical.link_masses = {23.902, 3.880};
  physical.centers_of_mass = {0.091, 0.048};
  physical.link_inertias = {1.266, 0.093};
  physical.gravity = 9.81;
  const model::Planar2R::DynamicParameters theta_d = model::Planar2R::dynamic_parameters(physical);
  const model::Planar2R::KinematicParameters theta_k(0.45, 0.45);
  std::mt19937 rng(23);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector2d q = random_vector(rng, 2, kPi), qd = random_vector(rng, 2, 3.0),
                          qdd = random_vector(rng, 2, 10.0);
    const auto k = model::Planar2R{}.configure(q);
    const Eigen::Vector3d x = test::tip_position(kdl_chain, q);
    const Eigen::Vector2d x_planar = model::Planar2R{}.forward_kinematics(k, theta_k);
    EXPECT_LT((x.head<2>() - x_planar).norm(), 1e-15);
    EXPECT_EQ(x.z(), 0.0);
    const Eigen::VectorXd tau =
        test::torques(kdl_chain, q, qd, qdd, Eigen::Vector3d(0.0, -9.81, 0.0));
    const Eigen::Vector2d tau_planar = model::Planar2R{}.dynamic_regressor(k, qd, qdd) * theta_d;
    EXPECT_LT((tau - tau_planar).norm(), 1e-12 * (1.0 + tau_planar.norm()))
        << "KDL " << tau.transpose() << ", planar2r " << tau_planar.transpose();
  }
}

// ---------------------------------------------------------------------------------------------
// Merging fixed links: a description that gives both the URDF text and the unmerged KDL chain.

struct UrdfJoint {
  std::string name, type, parent, child;
  Eigen::Vector3d xyz, rpy, axis = Eigen::Vector3d::UnitZ();
};
struct UrdfLink {
  std::string name;
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), rpy = Eigen::Vector3d::Zero();
  Eigen::Vector3d principal = Eigen::Vector3d::Zero();  // ixx iyy izz of the inertial frame
  double ixy = 0.0;
};

Eigen::Matrix3d rpy_matrix(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

std::string triple(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(17);
  s << v.x() << ' ' << v.y() << ' ' << v.z();
  return s.str();
}

std::string urdf_text(const std::vector<UrdfLink>& links, const std::vector<UrdfJoint>& joints) {
  std::ostringstream s;
  s.precision(17);
  s << "<?xml version=\"1.0\"?>\n<robot name=\"test\">\n";
  for (const UrdfLink& l : links) {
    s << "  <link name=\"" << l.name << "\">\n";
    if (l.mass > 0.0) {
      s << "    <inertial><origin xyz=\"" << triple(l.com) << "\" rpy=\"" << triple(l.rpy)
        << "\"/><mass value=\"" << l.mass << "\"/><inertia ixx=\"" << l.principal.x() << "\" ixy=\""
        << l.ixy << "\" ixz=\"0\" iyy=\"" << l.principal.y() << "\" iyz=\"0\" izz=\""
        << l.principal.z() << "\"/></inertial>\n";
    }
    s << "  </link>\n";
  }
  for (const UrdfJoint& j : joints) {
    s << "  <joint name=\"" << j.name << "\" type=\"" << j.type << "\">\n    <parent link=\""
      << j.parent << "\"/><child link=\"" << j.child << "\"/>\n    <origin xyz=\"" << triple(j.xyz)
      << "\" rpy=\"" << triple(j.rpy) << "\"/>\n";
    if (j.type != "fixed") {
      s << "    <axis xyz=\"" << triple(j.axis) << "\"/><limit effort=\"10\" velocity=\"1\" "
        << "lower=\"-3\" upper=\"3\"/>\n";
    }
    s << "  </joint>\n";
  }
  s << "</robot>\n";
  return s.str();
}

// The KDL chain of the file as written, one segment per URDF joint on the path to `tip`, each
// carrying its child link's inertia: nothing merged.
KDL::Chain kdl_unmerged(const std::vector<UrdfLink>& links, const std::vector<UrdfJoint>& joints,
                        const std::string& tip) {
  std::vector<const UrdfJoint*> path;
  for (std::string link = tip;;) {
    const UrdfJoint* parent = nullptr;
    for (const UrdfJoint& j : joints) {
      if (j.child == link) parent = &j;
    }
    if (parent == nullptr) break;
    path.insert(path.begin(), parent);
    link = parent->parent;
  }
  KDL::Chain out;
  for (const UrdfJoint* j : path) {
    const Eigen::Matrix3d r = rpy_matrix(j->rpy);
    const KDL::Frame origin(kdl(r), kdl(j->xyz));
    const KDL::Joint joint =
        j->type == "fixed" ? KDL::Joint(j->name, KDL::Joint::Fixed)
                           : KDL::Joint(j->name, kdl(j->xyz), kdl(Eigen::Vector3d(r * j->axis)),
                                        KDL::Joint::RotAxis);
    KDL::RigidBodyInertia inertia = KDL::RigidBodyInertia::Zero();
    for (const UrdfLink& l : links) {
      if (l.name != j->child || l.mass == 0.0) continue;
      Eigen::Matrix3d i = l.principal.asDiagonal();
      i(0, 1) = i(1, 0) = l.ixy;
      const Eigen::Matrix3d ri = rpy_matrix(l.rpy);
      inertia = test::kdl_inertia(l.mass, l.com, ri * i * ri.transpose());
    }
    out.addSegment(KDL::Segment(j->child, joint, origin, inertia));
  }
  return out;
}

// A fixed link in the middle (between joints 1 and 2, with its own mass and a rotated origin), a
// sensor link fixed to link 2 off the path, a base mount and a tool link at the tip.
struct MergeArm {
  std::vector<UrdfLink> links{
      {"world"},
      {"base", 2.0, {0.1, 0.0, 0.05}, {}, {0.1, 0.1, 0.1}},
      {"link1", 3.0, {0.02, 0.1, 0.2}, {0.3, -0.2, 0.1}, {0.05, 0.06, 0.04}, 0.004},
      {"bracket", 1.5, {0.0, 0.05, -0.03}, {0.0, 0.4, 0.0}, {0.02, 0.03, 0.025}},
      {"link2", 2.5, {0.2, 0.0, 0.01}, {}, {0.01, 0.08, 0.08}},
      {"sensor", 0.4, {0.0, 0.0, 0.02}, {0.1, 0.2, 0.3}, {0.001, 0.002, 0.0015}},
      {"link3", 1.2, {0.15, 0.02, 0.0}, {-0.2, 0.0, 0.5}, {0.004, 0.02, 0.02}},
      {"tool", 0.3, {0.0, 0.0, 0.04}, {}, {0.0005, 0.0005, 0.0002}}};
  std::vector<UrdfJoint> joints{
      {"mount", "fixed", "world", "base", {0.0, 0.0, 0.3}, {0.0, 0.0, 0.2}},
      {"j1", "revolute", "base", "link1", {0.0, 0.0, 0.1}, {0.0, 0.0, 0.0}},
      {"bracket_joint", "fixed", "link1", "bracket", {0.05, 0.0, 0.25}, {0.3, 0.0, -0.4}},
      {"j2",
       "revolute",
       "bracket",
       "link2",
       {0.0, 0.1, 0.05},
       {-kPi / 2, 0.0, 0.0},
       Eigen::Vector3d(0.0, 0.6, 0.8)},
      {"sensor_joint", "fixed", "link2", "sensor", {0.1, 0.05, 0.0}, {0.0, 0.5, 0.0}},
      {"j3", "continuous", "link2", "link3", {0.4, 0.0, 0.0}, {0.0, 0.0, kPi / 2}},
      {"tool_joint", "fixed", "link3", "tool", {0.3, 0.0, -0.02}, {0.1, 0.0, 0.0}}};
};

TEST(UrdfMerge, FixedLinksGiveTheForwardKinematicsAndTorquesOfTheUnmergedChain) {
  const MergeArm arm;
  const std::string text = urdf_text(arm.links, arm.joints);
  for (const bool split : {false, true}) {
    const Chain chain = read_urdf_string(text, "merge.urdf", UrdfOptions{"", split});
    ASSERT_EQ(chain.joints.size(), 3u);
    EXPECT_EQ(chain.tip_link, "tool");
    // The bracket's translation is one more Length in j2's offset, the tool's the tip's.
    std::vector<std::string> names;
    for (const Length& l : chain.joints[1].offset) names.push_back(l.name);
    if (split) {
      EXPECT_EQ(names,
                (std::vector<std::string>{"bracket_joint.x", "bracket_joint.z", "j2.y", "j2.z"}));
    } else {
      EXPECT_EQ(names, (std::vector<std::string>{"bracket_joint", "j2"}));
    }
    EXPECT_EQ(chain.tip.size(), split ? 2u : 1u);
    // Masses: link1 + bracket; link2 + sensor; link3 + tool.
    EXPECT_DOUBLE_EQ(chain.joints[0].inertial.mass, 3.0 + 1.5);
    EXPECT_DOUBLE_EQ(chain.joints[1].inertial.mass, 2.5 + 0.4);
    EXPECT_DOUBLE_EQ(chain.joints[2].inertial.mass, 1.2 + 0.3);

    // The sensor is off the path to the tool: KDL's unmerged chain carries its mass on a
    // zero-length fixed segment after link2 instead, which is the same rigid body.
    KDL::Chain unmerged;
    {
      const KDL::Chain to_link2 = kdl_unmerged(arm.links, arm.joints, "link2");
      const KDL::Chain to_tool = kdl_unmerged(arm.links, arm.joints, "tool");
      for (unsigned s = 0; s < to_tool.getNrOfSegments(); ++s) {
        unmerged.addSegment(to_tool.getSegment(s));
        if (s + 1 == to_link2.getNrOfSegments()) {
          // sensor fixed to link2: its inertia in link2's frame.
          const UrdfLink& l = arm.links[5];
          const UrdfJoint& j = arm.joints[4];
          const Eigen::Matrix3d rj = rpy_matrix(j.rpy), ri = rj * rpy_matrix(l.rpy);
          const Eigen::Matrix3d i = l.principal.asDiagonal();
          unmerged.addSegment(
              KDL::Segment("sensor", KDL::Joint(KDL::Joint::Fixed), KDL::Frame::Identity(),
                           test::kdl_inertia(l.mass, j.xyz + rj * l.com, ri * i * ri.transpose())));
        }
      }
    }
    const KDL::Chain merged = kdl_from_chain(chain);
    ASSERT_EQ(unmerged.getNrOfJoints(), 3u);
    std::mt19937 rng(5);
    const Eigen::Vector3d gravity(0.3, -1.0, -9.81);
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd q = random_vector(rng, 3, kPi), qd = random_vector(rng, 3, 3.0),
                            qdd = random_vector(rng, 3, 10.0);
      EXPECT_LT((test::tip_position(merged, q) - test::tip_position(unmerged, q)).norm(), 1e-14);
      const Eigen::VectorXd tau_ref = test::torques(unmerged, q, qd, qdd, gravity);
      const Eigen::VectorXd tau = test::torques(merged, q, qd, qdd, gravity);
      EXPECT_LT((tau - tau_ref).norm(), 1e-10 * (1.0 + tau_ref.norm()))
          << "merged " << tau.transpose() << "\nunmerged " << tau_ref.transpose();
    }
  }
}

TEST(UrdfMerge, LeavingOutAFixedLinksMassChangesTheTorquesSoTheComparisonCanFail) {
  MergeArm arm;
  const Chain chain = read_urdf_string(urdf_text(arm.links, arm.joints), "merge.urdf");
  arm.links[3].mass = 0.0;  // the bracket's mass dropped from the reference
  const KDL::Chain reference = kdl_unmerged(arm.links, arm.joints, "tool");
  const Eigen::VectorXd q = Eigen::Vector3d(0.3, -0.7, 1.1), zero = Eigen::Vector3d::Zero();
  const Eigen::Vector3d g(0.0, 0.0, -9.81);
  EXPECT_GT((test::torques(kdl_from_chain(chain), q, zero, zero, g) -
             test::torques(reference, q, zero, zero, g))
                .norm(),
            1e-3);
}

TEST(UrdfTip, ATipLinkOnTheLastLinkEndsTheChainThere) {
  const MergeArm arm;
  const Chain chain =
      read_urdf_string(urdf_text(arm.links, arm.joints), "merge.urdf", UrdfOptions{"link3", false});
  EXPECT_EQ(chain.tip_link, "link3");
  EXPECT_TRUE(chain.tip.empty());                              // the tip at joint 3's origin
  EXPECT_DOUBLE_EQ(chain.joints[2].inertial.mass, 1.2 + 0.3);  // the tool is still carried
}

// ---------------------------------------------------------------------------------------------
// The PUMA 560's first three joints: the URDF and the DH table give the same chain.

// mdl_puma560's first three rows (Corke and Armstrong-Hélouvry 1994), the wrist's links 4-6
// (0.82 + 0.34 + 0.09 kg) lumped as a point mass at the wrist centre (0, 0, d4) of DH frame 3.
DhTable puma_dh() {
  DhTable t;
  t.rows.resize(3);
  t.rows[0] = dh_row(0.0, kPi / 2, 0.0, 0.0);
  t.rows[0].inertia = Eigen::Vector3d(0.0, 0.35, 0.0).asDiagonal();
  t.rows[1] = dh_row(0.4318, 0.0, 0.0, 17.4);
  t.rows[1].center_of_mass = Eigen::Vector3d(-0.3638, 0.006, 0.2275);
  t.rows[1].inertia = Eigen::Vector3d(0.13, 0.524, 0.539).asDiagonal();
  const double m3 = 4.8, m_wrist = 0.82 + 0.34 + 0.09, d4 = 0.4318;
  const Eigen::Vector3d r3(-0.0203, -0.0141, 0.070), wrist(0.0, 0.0, d4);
  const double m = m3 + m_wrist;
  const Eigen::Vector3d c = (m3 * r3 + m_wrist * wrist) / m;
  const auto shift = [](double mass, const Eigen::Vector3d& p) -> Eigen::Matrix3d {
    return mass * (p.squaredNorm() * Eigen::Matrix3d::Identity() - p * p.transpose());
  };
  t.rows[2] = dh_row(0.0203, -kPi / 2, 0.15005, m);
  t.rows[2].center_of_mass = c;
  t.rows[2].inertia = Eigen::Matrix3d(Eigen::Vector3d(0.066, 0.086, 0.0125).asDiagonal()) +
                      shift(m3, r3 - c) + shift(m_wrist, wrist - c);
  t.tip.d = d4;
  return t;
}

TEST(PumaUrdf, SameKinematicsAndTorquesAsItsDhTable) {
  const Chain urdf = read_urdf(kArms + "puma560_3dof.urdf", UrdfOptions{"", true});
  const Chain dh = chain_from_dh(puma_dh(), "puma560_3dof");
  ASSERT_EQ(urdf.joints.size(), 3u);
  EXPECT_EQ(urdf.tip_link, "wrist_center");
  // The same lengths, one for one: a2 and d3 in joint 3's offset, a3 and d4 at the tip.
  const auto values = [](const std::vector<Length>& ls) {
    std::vector<std::pair<double, Eigen::Vector3d>> out;
    for (const Length& l : ls) out.emplace_back(l.value, l.direction);
    return out;
  };
  for (std::size_t i = 0; i < 3; ++i) {
    const auto u = values(urdf.joints[i].offset), d = values(dh.joints[i].offset);
    ASSERT_EQ(u.size(), d.size()) << "joint " << i + 1;
    for (std::size_t k = 0; k < u.size(); ++k) {
      EXPECT_DOUBLE_EQ(u[k].first, d[k].first);
      EXPECT_LT((u[k].second - d[k].second).norm(), 1e-15);
    }
    EXPECT_LT((urdf.joints[i].rotation - dh.joints[i].rotation).norm(), 1e-15);
    EXPECT_NEAR(urdf.joints[i].inertial.mass, dh.joints[i].inertial.mass, 1e-15);
    EXPECT_LT(
        (urdf.joints[i].inertial.center_of_mass - dh.joints[i].inertial.center_of_mass).norm(),
        1e-15);
    EXPECT_LT((urdf.joints[i].inertial.inertia - dh.joints[i].inertial.inertia).norm(), 1e-14);
  }
  // Friction at the link side (B G², mean |Tc| |G|); no torque limits (continuous joints).
  const double damping[] = {5.801822, 9.496869, 3.980426},
               friction[] = {25.983607, 10.619777, 6.364197};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(urdf.joints[i].damping, damping[i]);
    EXPECT_EQ(urdf.joints[i].friction, friction[i]);
    EXPECT_FALSE(urdf.joints[i].effort_limit);
  }
  std::vector<std::string> tip_names;
  for (const Length& l : urdf.tip) tip_names.push_back(l.name);
  EXPECT_EQ(tip_names, (std::vector<std::string>{"wrist.x", "wrist.y"}));
  ASSERT_EQ(dh.tip.size(), 2u);
  EXPECT_EQ(dh.tip[0].name, "a3");
  EXPECT_EQ(dh.tip[1].name, "d4");
  EXPECT_DOUBLE_EQ(urdf.tip[0].value, dh.tip[0].value);
  EXPECT_DOUBLE_EQ(urdf.tip[1].value, dh.tip[1].value);

  const KDL::Chain from_urdf = kdl_from_chain(urdf), from_dh = kdl_from_chain(dh);
  std::mt19937 rng(560);
  const Eigen::Vector3d gravity(0.0, 0.0, -9.81);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = random_vector(rng, 3, kPi), qd = random_vector(rng, 3, 3.0),
                          qdd = random_vector(rng, 3, 10.0);
    EXPECT_LT((test::tip_position(from_urdf, q) - test::tip_position(from_dh, q)).norm(), 1e-14);
    const Eigen::VectorXd tau_dh = test::torques(from_dh, q, qd, qdd, gravity);
    const Eigen::VectorXd tau = test::torques(from_urdf, q, qd, qdd, gravity);
    EXPECT_LT((tau - tau_dh).norm(), 1e-10 * (1.0 + tau_dh.norm()));
  }
  // At q = 0 (the toolbox's qz, the "L" pose) the wrist centre is at (a2 + a3, d3... ) of the base:
  // x = a2 + a3 = 0.4521, y = -d3 = -0.15005 (z_1 = -y_0 turned), z = d4 = 0.4318.
  EXPECT_LT((test::tip_position(from_urdf, Eigen::Vector3d::Zero()) -
             Eigen::Vector3d(0.4521, -0.15005, 0.4318))
                .norm(),
            1e-15);
}

// ---------------------------------------------------------------------------------------------
// Refusals.

const char* const kAccepts =
    "aic reads a serial chain of revolute or continuous joints from the root link to the tip, "
    "with links attached by fixed joints merged into the link they are fixed to (docs/arms.md)";

// A 2R chain with one joint replaced by `joint2` (written on lines 7-10).
std::string two_link(const std::string& joint2, const std::string& extra = "") {
  return "<?xml version=\"1.0\"?>\n"                                              // 1
         "<robot name=\"r\">\n"                                                   // 2
         "  <link name=\"base\"/>\n"                                              // 3
         "  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child "  // 4
         "link=\"l1\"/><axis xyz=\"0 0 1\"/><limit effort=\"1\" velocity=\"1\"/></joint>\n"
         "  <link name=\"l1\"/>\n"    // 5
         "  <link name=\"l2\"/>\n" +  // 6
         joint2 +
         "\n" + extra + "</robot>\n";
}

TEST(UrdfErrors, PrismaticFloatingAndPlanarJoints) {
  for (const std::string type : {"prismatic", "floating", "planar"}) {
    const std::string limit = type == "prismatic" ? "<limit effort=\"1\" velocity=\"1\"/>" : "";
    EXPECT_EQ(
        error_of(two_link("  <joint name=\"j2\" type=\"" + type +
                          "\"><parent link=\"l1\"/><child link=\"l2\"/>" + limit + "</joint>")),
        "arm.urdf:7: joint 'j2' is " + type + "; " + kAccepts);
  }
}

TEST(UrdfErrors, MimicJoint) {
  EXPECT_EQ(error_of(two_link("  <joint name=\"j2\" type=\"revolute\"><parent link=\"l1\"/>"
                              "<child link=\"l2\"/><limit effort=\"1\" velocity=\"1\"/>"
                              "<mimic joint=\"j1\"/></joint>")),
            std::string("arm.urdf:7: joint 'j2' is a mimic joint (of 'j1'); aic reads "
                        "independent joints only: ") +
                kAccepts);
}

TEST(UrdfErrors, BranchOfMovingJoints) {
  // l1 carries j2 (to l2) and, through the fixed link l1b, j3: both on the same rigid link.
  const std::string j2 =
      "  <joint name=\"j2\" type=\"revolute\"><parent link=\"l1\"/><child link=\"l2\"/>"
      "<limit effort=\"1\" velocity=\"1\"/></joint>";
  const std::string extra =
      "  <link name=\"l1b\"/>\n"  // 8
      "  <joint name=\"f\" type=\"fixed\"><parent link=\"l1\"/><child "
      "link=\"l1b\"/></joint>\n"  // 9
      "  <link name=\"l3\"/>\n"   // 10
      "  <joint name=\"j3\" type=\"continuous\"><parent link=\"l1b\"/><child link=\"l3\"/>"
      "</joint>\n";  // 11
  // Two moving joints on one link.
  EXPECT_EQ(error_of(two_link(j2,
                              "  <link name=\"l3\"/>\n"
                              "  <joint name=\"j3\" type=\"continuous\"><parent "
                              "link=\"l1\"/><child link=\"l3\"/></joint>\n")),
            "arm.urdf:9: joint 'j3' branches the chain: its parent link 'l1' and the parent link "
            "'l1' of the moving joint 'j2' (line 7) are one rigid link; " +
                std::string(kAccepts));
  const std::string message = error_of(two_link(j2, extra));
  // Either of the two moving joints is the one named as the branch, as urdfdom orders a link's
  // child joints; both are named with their lines.
  EXPECT_TRUE(message ==
                  "arm.urdf:11: joint 'j3' branches the chain: its parent link 'l1b' and the "
                  "parent link 'l1' of the moving joint 'j2' (line 7) are one rigid link; " +
                      std::string(kAccepts) ||
              message ==
                  "arm.urdf:7: joint 'j2' branches the chain: its parent link 'l1' and the parent "
                  "link 'l1b' of the moving joint 'j3' (line 11) are one rigid link; " +
                      std::string(kAccepts))
      << message;
}

TEST(UrdfErrors, TipLinkNotOnTheChain) {
  const std::string j2 =
      "  <joint name=\"j2\" type=\"revolute\"><parent link=\"l1\"/><child link=\"l2\"/>"
      "<limit effort=\"1\" velocity=\"1\"/></joint>";
  const std::string camera =
      "  <link name=\"camera\"/>\n"  // 8
      "  <joint name=\"c\" type=\"fixed\"><parent link=\"base\"/><child "
      "link=\"camera\"/></joint>\n";
  EXPECT_EQ(error_of(two_link(j2, camera), UrdfOptions{"hand", false}),
            "arm.urdf: tip link 'hand': no link of that name in the file; the tip must be the "
            "link moved by the last joint 'j2' or a link fixed to it");
  EXPECT_EQ(error_of(two_link(j2, camera), UrdfOptions{"camera", false}),
            "arm.urdf:8: tip link 'camera' is not on the chain's last link: it is fixed to the "
            "base; the tip must be the link moved by the last joint 'j2' or a link fixed to it");
  EXPECT_EQ(error_of(two_link(j2, camera), UrdfOptions{"l1", false}),
            "arm.urdf:5: tip link 'l1' is not on the chain's last link: it moves with joint "
            "'j1'; the tip must be the link moved by the last joint 'j2' or a link fixed to it");
  // On the last link: accepted.
  EXPECT_EQ(error_of(two_link(j2, camera), UrdfOptions{"l2", false}), "no error");
}

TEST(UrdfErrors, SeveralLeavesWithoutATip) {
  const std::string j2 =
      "  <joint name=\"j2\" type=\"revolute\"><parent link=\"l1\"/><child link=\"l2\"/>"
      "<limit effort=\"1\" velocity=\"1\"/></joint>";
  const std::string tools =
      "  <link name=\"a\"/><link name=\"b\"/>\n"
      "  <joint name=\"fa\" type=\"fixed\"><parent link=\"l2\"/><child link=\"a\"/></joint>\n"
      "  <joint name=\"fb\" type=\"fixed\"><parent link=\"l2\"/><child link=\"b\"/></joint>\n";
  EXPECT_EQ(error_of(two_link(j2, tools)),
            "arm.urdf:7: the link moved by the last joint 'j2' ends in 2 leaf links ('a', 'b'): "
            "name the tip link (the tip option)");
  EXPECT_EQ(error_of(two_link(j2, tools), UrdfOptions{"b", false}), "no error");
}

TEST(UrdfErrors, NoMovingJointAndZeroAxis) {
  EXPECT_EQ(error_of("<robot name=\"r\">\n  <link name=\"base\"/>\n</robot>\n"),
            std::string("arm.urdf:2: no revolute or continuous joint from the root link 'base'; ") +
                kAccepts);
  EXPECT_EQ(error_of(two_link("  <joint name=\"j2\" type=\"continuous\"><parent link=\"l1\"/>"
                              "<child link=\"l2\"/><axis xyz=\"0 0 0\"/></joint>")),
            std::string("arm.urdf:7: joint 'j2': the axis has zero length; ") + kAccepts);
}

TEST(UrdfErrors, MissingMalformedAndRefusedFiles) {
  const std::string missing = kArms + "no_such_arm.urdf";
  try {
    read_urdf(missing);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              missing + ": cannot open the URDF file (missing or unreadable)");
  }
  // A device would be read to an end that never comes.
  try {
    read_urdf("/dev/zero");
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "/dev/zero: not a regular file");
  }
  // Malformed XML: the line and column TinyXML reports.
  EXPECT_EQ(error_of("<robot name=\"r\">\n  <link name=\"base\">\n</robot>\n"),
            "arm.urdf:3:1: malformed XML: Error reading end tag.; aic reads a URDF file (an XML "
            "<robot> element)");
  EXPECT_EQ(error_of("<?xml version=\"1.0\"?>\n<model/>\n"),
            "arm.urdf: no <robot> element; aic reads a URDF file");
  // urdfdom refuses a revolute joint without <limit>: its message, the joint's line.
  const std::string message =
      error_of(two_link("  <joint name=\"j2\" type=\"revolute\"><parent link=\"l1\"/><child "
                        "link=\"l2\"/></joint>"));
  EXPECT_EQ(message.rfind("arm.urdf:7: joint 'j2': urdfdom cannot read the file: ", 0), 0u)
      << message;
  EXPECT_NE(message.find(kAccepts), std::string::npos) << message;
}

TEST(UrdfLimits, AnEffortLimitOnlyWhenTheEffortIsPositive) {
  const auto effort = [](const std::string& value) {
    return read_urdf_string(
               two_link("  <joint name=\"j2\" type=\"continuous\"><parent link=\"l1\"/>"
                        "<child link=\"l2\"/><limit effort=\"" +
                        value +
                        "\" velocity=\"1\"/><dynamics damping=\"0.5\" "
                        "friction=\"0.25\"/></joint>"),
               "arm.urdf")
        .joints[1];
  };
  EXPECT_EQ(effort("1e-12").effort_limit, 1e-12);  // just above 0: a limit
  EXPECT_FALSE(effort("0").effort_limit);          // 0: none (URDF's "not given")
  EXPECT_DOUBLE_EQ(effort("0").damping, 0.5);
  EXPECT_DOUBLE_EQ(effort("0").friction, 0.25);
  // A continuous joint without <limit>: none, no friction.
  const Joint j = read_urdf_string(two_link("  <joint name=\"j2\" type=\"continuous\"><parent "
                                            "link=\"l1\"/><child link=\"l2\"/></joint>"),
                                   "arm.urdf")
                      .joints[1];
  EXPECT_FALSE(j.effort_limit);
  EXPECT_EQ(j.damping, 0.0);
  EXPECT_EQ(j.friction, 0.0);
}

TEST(UrdfErrors, NegativeMass) {
  const auto with_mass = [](const std::string& mass) {
    return std::string(
               "<robot name=\"r\">\n  <link name=\"base\"/>\n"
               "  <joint name=\"j1\" type=\"continuous\"><parent link=\"base\"/>"
               "<child link=\"l1\"/></joint>\n  <link name=\"l1\"><inertial><mass "
               "value=\"")
        .append(mass)
        .append(
            "\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" "
            "izz=\"1\"/></inertial></link>\n</robot>\n");
  };
  EXPECT_EQ(error_of(with_mass("-1")), "arm.urdf:4: link 'l1': the mass must be >= 0 kg, got -1");
  EXPECT_EQ(error_of(with_mass("0")), "no error");  // on the limit: accepted
}

}  // namespace
}  // namespace aic::chain
