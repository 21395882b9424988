#pragma once
// A serial chain of revolute joints given as a table of standard (distal) Denavit–Hartenberg rows
// (docs/arms.md, "DH table"), converted into chain.hpp's Chain.
//
// Row i (1-based) gives the pose of DH frame i in frame i-1:
//   A_i(q_i) = Rot(z, q_i + theta_offset) · Trans(z, d) · Trans(x, a) · Rot(x, alpha),
// joint i turning about z_{i-1}. Each row also gives link i's inertial parameters in DH frame i,
// as Corke's Robotics Toolbox does: its mass, its centre of mass r in frame i and its inertia about
// the centre of mass in frame i's axes.
//
// The conversion. Chain joint i's frame is J_i = F_{i-1} · Trans(z, d_i) · Rot(z, θ_i): its
// origin on joint i's axis z_{i-1}, its z along that axis, turning with link i, so that
// F_i = J_i · Trans(x, a_i) · Rot(x, α_i). Joint i's offset in J_{i-1} is therefore
// a_{i-1} x + d_i Rot(x, α_{i-1}) z, its rotation Rot(x, α_{i-1}) Rot(z, theta_offset_i) (for i =
// 1: d_1 z and Rot(z, theta_offset_1)), its axis z; link i's centre of mass in J_i is a_i x +
// Rot(x, α_i) r_i and its inertia Rot(x, α_i) I_i Rot(x, α_i)ᵀ. The tip is the point d_tip z_n +
// a_tip x_n of frame n, in J_n: a_n x + d_tip Rot(x, α_n) z + a_tip x.
//
// Lengths: every nonzero d_i and a_i is one Length named "d<i>" or "a<i>" (the tip's "d<n+1>",
// "a<n+1>"), value |d_i| or |a_i|, the sign in the direction; zero ones are omitted.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "aic/chain/chain.hpp"

namespace aic::chain {

struct DhRow {
  double a = 0.0;                                            // m, along x_i
  double alpha = 0.0;                                        // rad, about x_i
  double d = 0.0;                                            // m, along z_{i-1}
  double theta_offset = 0.0;                                 // rad: θ_i = q_i + theta_offset
  double mass = 0.0;                                         // kg, of link i
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  // m, in DH frame i
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // kg m², about the centre of mass, frame i
  std::optional<double> effort_limit;                 // N m
  double damping = 0.0;                               // N m s/rad
  double friction = 0.0;                              // N m
  std::string name;                                   // empty: "joint<i>"
};

// The tip: the point d z_n + a x_n of the last DH frame n (the next row's d and a).
struct DhTip {
  double d = 0.0;  // m
  double a = 0.0;  // m
};

struct DhTable {
  std::vector<DhRow> rows;
  DhTip tip;
};

// Converts the table. `source` names the table (the scenario key): Chain::source, and
// Joint::where = "SOURCE[k]" for the k-th row (0-based, as the scenario's list). Throws
// std::invalid_argument ("SOURCE[k].FIELD: ...") for an empty table, a value that is not finite,
// a negative mass or an inertia that is not symmetric.
Chain chain_from_dh(const DhTable& table, const std::string& source = "arm.dh");

}  // namespace aic::chain
