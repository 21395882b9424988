#pragma once
// Chains the serial-arm tests derive models from, built by hand: the paper's arm (Section 5 with
// Reyes and Kelly's physical values, docs/model.md), a spatial 3-joint chain of random structure
// and parameters, and a PUMA-560-like chain (standard DH geometry of its first three joints).

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "aic/chain/chain.hpp"
#include "aic/model/physical.hpp"

namespace aic::chain::testing {

// Reyes and Kelly's values (docs/model.md, "Table 1 from the published arm").
inline model::PhysicalParameters paper_physical() {
  model::PhysicalParameters a;
  a.link_lengths << 0.45, 0.45;
  a.link_masses << 23.902, 3.880;
  a.centers_of_mass << 0.091, 0.048;
  a.link_inertias << 1.266, 0.093;
  a.gravity = 9.81;
  return a;
}

// A rigid body (mass, centre of mass, inertia about it) merged into a link's inertial.
inline void merge(Inertial& link, double mass, const Eigen::Vector3d& at,
                  const Eigen::Matrix3d& inertia) {
  const double m = link.mass + mass;
  const Eigen::Vector3d c = (link.mass * link.center_of_mass + mass * at) / m;
  auto shifted = [&c](double mi, const Eigen::Vector3d& ci, const Eigen::Matrix3d& ii) {
    const Eigen::Vector3d r = ci - c;
    return Eigen::Matrix3d(
        ii + mi * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose()));
  };
  link.inertia = shifted(link.mass, link.center_of_mass, link.inertia) + shifted(mass, at, inertia);
  link.mass = m;
  link.center_of_mass = c;
}

// The paper's arm as a Chain: axes z, joint 2 at l1 along −y of joint 1's frame, the tip at l2
// along −y of joint 2's, centres of mass on those lines, the payload (if any) at the tip.
inline Chain paper_chain(const model::PhysicalParameters& a) {
  Chain c;
  c.source = "paper.urdf";
  c.base = "base";
  c.tip_link = "tip";
  for (int i = 0; i < 2; ++i) {
    Joint j;
    j.name = i == 0 ? "shoulder" : "elbow";
    j.link = i == 0 ? "upper_arm" : "forearm";
    j.where = "paper.urdf:" + std::to_string(10 + 10 * i);
    if (i == 1) j.offset.push_back({"elbow", a.link_lengths[0], -Eigen::Vector3d::UnitY()});
    j.inertial.mass = a.link_masses[i];
    j.inertial.center_of_mass = {0.0, -a.centers_of_mass[i], 0.0};
    // Only the moment about the axis enters a planar arm's dynamics; the others are a rod's.
    j.inertial.inertia =
        Eigen::Vector3d(0.5 * a.link_inertias[i], 0.02 * a.link_inertias[i], a.link_inertias[i])
            .asDiagonal();
    c.joints.push_back(j);
  }
  c.tip.push_back({"tip", a.link_lengths[1], -Eigen::Vector3d::UnitY()});
  if (a.payload_mass > 0.0)
    merge(c.joints[1].inertial, a.payload_mass, {0.0, -a.link_lengths[1], 0.0},
          Eigen::Vector3d(0.0, 0.0, a.payload_inertia).asDiagonal());
  return c;
}

inline Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

inline Eigen::Vector3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

// A physical rigid body: principal moments that satisfy the triangle inequality, random axes.
inline Inertial random_inertial(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Inertial in;
  in.mass = 1.0 + 4.0 * u(rng);
  in.center_of_mass = Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 0.4;
  const double a = 0.05 + 0.1 * u(rng), b = 0.05 + 0.1 * u(rng);
  const double c = std::fabs(a - b) + (a + b - std::fabs(a - b)) * (0.1 + 0.8 * u(rng));
  const Eigen::Matrix3d r = random_rotation(rng);
  in.inertia = r * Eigen::Vector3d(a, b, c).asDiagonal() * r.transpose();
  return in;
}

// A spatial chain of `joints` revolute joints with random axes, rotations, `lengths` lengths per
// offset in random directions (joint 1's offset too), random inertials.
inline Chain random_chain(unsigned seed, int joints = 3, int lengths = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Chain c;
  c.source = "random" + std::to_string(seed);
  for (int i = 0; i < joints; ++i) {
    Joint j;
    j.name = "joint" + std::to_string(i + 1);
    j.link = "link" + std::to_string(i + 1);
    j.where = "random.urdf:" + std::to_string(i + 1);
    for (int k = 0; k < lengths; ++k)
      j.offset.push_back({"l" + std::to_string(i + 1) + static_cast<char>('a' + k),
                          0.1 + 0.4 * u(rng), random_unit(rng)});
    j.rotation = random_rotation(rng);
    j.axis = random_unit(rng);
    j.inertial = random_inertial(rng);
    c.joints.push_back(j);
  }
  for (int k = 0; k < lengths; ++k)
    c.tip.push_back(
        {"tip" + std::string(1, static_cast<char>('a' + k)), 0.1 + 0.3 * u(rng), random_unit(rng)});
  return c;
}

inline Eigen::Matrix3d rot_x(double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

// The PUMA 560's first three joints in standard DH (a2 = 0.4318, a3 = 0.0203, d3 = 0.15005,
// d4 = 0.4318 to the wrist centre, twists π/2, 0, −π/2): joint i+1's frame sits at d_i z + a_i x
// of joint i's, rotated by Rot_x(α_i). Inertial values of the order of the PUMA's, not its.
inline Chain puma_like_chain() {
  Chain c;
  c.source = "puma_like";
  const double pi = std::numbers::pi;
  for (int i = 0; i < 3; ++i) {
    Joint j;
    j.name = "joint" + std::to_string(i + 1);
    j.link = "link" + std::to_string(i + 1);
    j.where = "arm.dh[" + std::to_string(i) + "]";
    c.joints.push_back(j);
  }
  c.joints[1].rotation = rot_x(pi / 2);
  c.joints[2].offset.push_back({"a2", 0.4318, Eigen::Vector3d::UnitX()});
  c.tip.push_back({"a3", 0.0203, Eigen::Vector3d::UnitX()});
  c.tip.push_back({"d3", 0.15005, Eigen::Vector3d::UnitZ()});
  c.tip.push_back({"d4", 0.4318, rot_x(-pi / 2) * Eigen::Vector3d::UnitZ()});
  c.joints[0].inertial.mass = 10.0;
  c.joints[0].inertial.center_of_mass = {0.0, 0.0, 0.1};
  c.joints[0].inertial.inertia = Eigen::Vector3d(0.3, 0.3, 0.35).asDiagonal();
  c.joints[1].inertial.mass = 17.4;
  c.joints[1].inertial.center_of_mass = {0.068, 0.006, -0.016};
  c.joints[1].inertial.inertia = Eigen::Vector3d(0.13, 0.524, 0.539).asDiagonal();
  c.joints[2].inertial.mass = 4.8;
  c.joints[2].inertial.center_of_mass = {0.0, -0.070, 0.014};
  c.joints[2].inertial.inertia = Eigen::Vector3d(0.066, 0.0125, 0.086).asDiagonal();
  return c;
}

}  // namespace aic::chain::testing
