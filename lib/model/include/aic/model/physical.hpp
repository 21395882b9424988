#pragma once
// The physical description of the two-link arm of Section 5 (planar2r and planar2r_horizontal)
// and the one place where its base parameters θk and θd are derived from it.
//
// Link i (i = 1, 2) has length l_i, mass m_i, its centre of mass on the line from joint i to
// joint i+1 at the distance lc_i from joint i, and the moment of inertia I_i about the axis
// through its centre of mass normal to the plane of motion. An optional payload at the tip (the
// end of link 2) is a mass m_p there, with its own moment of inertia I_p about the tip (I_p = 0:
// a point mass). Gravity g acts along −x2 (q = 0 hangs straight down) for planar2r; it is normal
// to the plane, hence absent, for planar2r_horizontal.
//
// The payload is rigidly attached to link 2, so the dynamics is that of a two-link arm whose
// second link carries m_p at the distance l2: the arm's M, C, g keep their form and only link 2's
// first and second moments about joint 2 change,
//   m2 lc2 → m2 lc2 + m_p l2,   m2 lc2² + I2 → m2 lc2² + I2 + m_p l2² + I_p,   m2 → m2 + m_p.
// The base parameters (Table 1's; the misprint noted in the paper's θd1 corrected) are
//   θk1 = l1,  θk2 = l2,
//   θd1 = m1 lc1² + I1 + (m2 + m_p) l1² + J2,
//   θd2 = l1 (m2 lc2 + m_p l2),
//   θd3 = J2,                                  J2 = m2 lc2² + I2 + m_p l2² + I_p,
//   θd4 = g (m1 lc1 + (m2 + m_p) l1),
//   θd5 = g (m2 lc2 + m_p l2),
// (θd4, θd5 for planar2r only) so that M(q; θd) = [θd1 + 2 θd2 cos q2, θd3 + θd2 cos q2;
// θd3 + θd2 cos q2, θd3] and g(q; θd) = [θd4 sin q1 + θd5 sin(q1+q2); θd5 sin(q1+q2)].
// With Reyes and Kelly's published values (see docs/model.md) they reproduce Table 1.

#include <Eigen/Core>

namespace aic::model {

struct PhysicalParameters {
  Eigen::Vector2d link_lengths = Eigen::Vector2d::Zero();     // l1, l2 (m)
  Eigen::Vector2d link_masses = Eigen::Vector2d::Zero();      // m1, m2 (kg)
  Eigen::Vector2d centers_of_mass = Eigen::Vector2d::Zero();  // lc1, lc2 from joint i (m)
  Eigen::Vector2d link_inertias = Eigen::Vector2d::Zero();    // I1, I2 about the CoM (kg m²)
  double payload_mass = 0.0;                                  // m_p at the tip (kg)
  double payload_inertia = 0.0;                               // I_p about the tip (kg m²)
  double gravity = 9.81;                                      // g (m/s²), planar2r only
};

// θk = [l1, l2] (m).
inline Eigen::Vector2d kinematic_parameters_of(const PhysicalParameters& a) {
  return a.link_lengths;
}

// θd of the vertical arm, [θd1, θd2, θd3] (N m s²/rad), [θd4, θd5] (N m); the horizontal arm's
// θd is the first three.
inline Eigen::Matrix<double, 5, 1> dynamic_parameters_of(const PhysicalParameters& a) {
  const double l1 = a.link_lengths[0], l2 = a.link_lengths[1];
  const double m1 = a.link_masses[0], m2 = a.link_masses[1];
  const double lc1 = a.centers_of_mass[0], lc2 = a.centers_of_mass[1];
  const double i1 = a.link_inertias[0], i2 = a.link_inertias[1];
  const double mp = a.payload_mass;
  // Link 2 with its payload: mass, first moment and inertia about joint 2.
  const double mass2 = m2 + mp;
  const double moment2 = m2 * lc2 + mp * l2;
  const double inertia2 = m2 * lc2 * lc2 + i2 + mp * l2 * l2 + a.payload_inertia;
  Eigen::Matrix<double, 5, 1> th;
  th << m1 * lc1 * lc1 + i1 + mass2 * l1 * l1 + inertia2,  //
      l1 * moment2,                                        //
      inertia2,                                            //
      a.gravity * (m1 * lc1 + mass2 * l1),                 //
      a.gravity * moment2;
  return th;
}

}  // namespace aic::model
