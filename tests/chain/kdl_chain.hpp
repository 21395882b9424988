#pragma once
// KDL chains for the tests: one built from an aic::chain::Chain, the reference the readers are
// held against (KDL, an independent implementation of the kinematics and of Newton–Euler).

#include <Eigen/Geometry>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <stdexcept>

#include "aic/chain/chain.hpp"
#include "aic/chain/dh.hpp"

namespace aic::chain::test {

// A DH row with its geometry and mass set, the rest at its defaults.
inline DhRow dh_row(double a, double alpha, double d, double mass = 0.0) {
  DhRow row;
  row.a = a;
  row.alpha = alpha;
  row.d = d;
  row.mass = mass;
  return row;
}

inline KDL::Vector kdl(const Eigen::Vector3d& v) {
  return KDL::Vector(v.x(), v.y(), v.z());
}

inline KDL::Rotation kdl(const Eigen::Matrix3d& r) {
  return KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1),
                       r(2, 2));
}

inline Eigen::Vector3d sum(const std::vector<Length>& lengths) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (const Length& l : lengths) p += l.value * l.direction;
  return p;
}

// The inertia `inertia` about the centre of mass `c` (both in the segment's frame) as KDL's.
inline KDL::RigidBodyInertia kdl_inertia(double mass, const Eigen::Vector3d& c,
                                         const Eigen::Matrix3d& inertia) {
  return KDL::RigidBodyInertia(mass, kdl(c),
                               KDL::RotationalInertia(inertia(0, 0), inertia(1, 1), inertia(2, 2),
                                                      inertia(0, 1), inertia(0, 2), inertia(1, 2)));
}

// Per joint: a fixed segment to the joint frame (offset, rotation), then the joint about its axis
// carrying the link's inertia in the joint frame; last, a fixed segment to the tip point.
inline KDL::Chain kdl_from_chain(const Chain& chain) {
  KDL::Chain out;
  for (const Joint& j : chain.joints) {
    out.addSegment(KDL::Segment(j.name + ".origin", KDL::Joint(KDL::Joint::Fixed),
                                KDL::Frame(kdl(j.rotation), kdl(sum(j.offset)))));
    out.addSegment(KDL::Segment(
        j.name, KDL::Joint(j.name, KDL::Vector::Zero(), kdl(j.axis), KDL::Joint::RotAxis),
        KDL::Frame::Identity(),
        kdl_inertia(j.inertial.mass, j.inertial.center_of_mass, j.inertial.inertia)));
  }
  out.addSegment(
      KDL::Segment("tip", KDL::Joint(KDL::Joint::Fixed), KDL::Frame(kdl(sum(chain.tip)))));
  return out;
}

inline Eigen::Vector3d tip_position(const KDL::Chain& chain, const Eigen::VectorXd& q) {
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::JntArray jq(chain.getNrOfJoints());
  jq.data = q;
  KDL::Frame f;
  if (fk.JntToCart(jq, f) < 0) throw std::runtime_error("KDL forward kinematics failed");
  return {f.p.x(), f.p.y(), f.p.z()};
}

// τ = M(q) q̈ + C(q, q̇) q̇ + g(q) with gravity `gravity` (m/s², base frame), by KDL's RNE.
inline Eigen::VectorXd torques(const KDL::Chain& chain, const Eigen::VectorXd& q,
                               const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
                               const Eigen::Vector3d& gravity) {
  const unsigned n = chain.getNrOfJoints();
  KDL::ChainIdSolver_RNE rne(chain, kdl(gravity));
  KDL::JntArray jq(n), jqd(n), jqdd(n), tau(n);
  jq.data = q;
  jqd.data = qd;
  jqdd.data = qdd;
  KDL::Wrenches external(chain.getNrOfSegments(), KDL::Wrench::Zero());
  if (rne.CartToJnt(jq, jqd, jqdd, external, tau) < 0) {
    throw std::runtime_error("KDL inverse dynamics failed");
  }
  return tau.data;
}

}  // namespace aic::chain::test
