#pragma once
// A serial chain of revolute joints as a file (URDF, aic/chain/urdf.hpp) or a table of
// Denavit–Hartenberg rows (aic/chain/dh.hpp) describes it, before any model is derived from it
// (aic/chain/serial_arm.hpp): its structure (joint axes, the rotations between joint frames), the
// lengths that place each joint and the tip, and each link's inertial parameters.
//
// Frames. Joint i's frame is fixed to the link it moves; its origin lies on the joint's axis. At
// joint angle q_i the pose of joint i's frame in the previous joint's frame (the base frame for
// i = 1) is
//   T_i(q_i) = Trans(Σ_k ℓ_k u_k) · Rot(rotation) · Rot(axis, q_i),
// the URDF joint's  origin xyz, origin rpy, then the motion about its axis. The tip is the point
// Σ_k ℓ_k u_k of the last joint's frame. The task is the tip's position in the base frame.
//
// Lengths. Every translation of the chain is a sum of lengths ℓ_k (m) along fixed unit vectors
// u_k: the tip position is linear in them, x = W(q) ℓ, so they are the kinematic parameters θk.
// The first joint's offset only places the chain on its base: it moves the tip by a constant that
// no velocity measures (Y_k θk = ẋ cannot see it), so it is part of the known structure, not of θk.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace aic::chain {

// One length of the chain: a translation by `value` along the unit vector `direction`, expressed
// in the frame the offset belongs to (the previous joint's frame, or the last joint's for the tip).
// Readers keep `value` > 0 and put a sign in the direction.
struct Length {
  std::string name;    // how messages, traces and --print-config name it, e.g. "elbow" or "a2"
  double value = 0.0;  // m
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // unit
};

// One link's inertial parameters, in its joint's frame.
struct Inertial {
  double mass = 0.0;                                         // kg
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  // m, in the joint frame
  Eigen::Matrix3d inertia =
      Eigen::Matrix3d::Zero();  // kg m², about the centre of mass, joint-frame axes
};

// One revolute joint and the link it moves (with every link rigidly fixed to that link merged in).
struct Joint {
  std::string name;            // the URDF joint's name, or "joint<i>" for the i-th DH row (1-based)
  std::string link;            // the link it moves (the URDF child link)
  std::vector<Length> offset;  // Σ ℓ_k u_k: the joint frame's origin in the previous frame, q = 0
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // of the joint frame in the previous one
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();         // unit, in the joint frame
  Inertial inertial;                                       // of the link it moves
  std::optional<double> effort_limit;  // |τ_i| bound (N m): URDF <limit effort>
  double damping = 0.0;                // viscous friction (N m s/rad): URDF <dynamics damping>
  double friction = 0.0;               // Coulomb friction (N m): URDF <dynamics friction>
  std::string where;  // where it was described: "FILE:LINE" (URDF) or "arm.dh[i]" (scenario)
};

struct Chain {
  std::string source;         // the file, or the scenario key of the DH table
  std::string base;           // the base link's name
  std::vector<Joint> joints;  // from the base to the tip
  std::vector<Length> tip;    // the tip point in the last joint's frame
  std::string tip_link;       // the link the tip is on (URDF), or "tip"
};

}  // namespace aic::chain
