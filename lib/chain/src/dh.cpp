#include "aic/chain/dh.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "message_text.hpp"

namespace aic::chain {
namespace {

using detail::cat;
using detail::number_text;

Eigen::Matrix3d rot_x(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX()).toRotationMatrix();
}
Eigen::Matrix3d rot_z(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

// A nonzero `value` along `direction` as a Length (value > 0, the sign in the direction).
void add_length(std::vector<Length>& lengths, const std::string& name, double value,
                const Eigen::Vector3d& direction) {
  if (value == 0.0) return;
  lengths.push_back(
      Length{name, std::abs(value), value > 0.0 ? direction : Eigen::Vector3d(-direction)});
}

void check_finite(const std::string& key, double value) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(key + ": must be a finite number, got " + number_text(value));
  }
}

void check_row(const DhRow& row, const std::string& key) {
  check_finite(key + ".a", row.a);
  check_finite(key + ".alpha", row.alpha);
  check_finite(key + ".d", row.d);
  check_finite(key + ".theta_offset", row.theta_offset);
  check_finite(key + ".mass", row.mass);
  if (row.mass < 0.0) {
    throw std::invalid_argument(key + ".mass: must be >= 0 kg, got " + number_text(row.mass));
  }
  if (!row.center_of_mass.allFinite()) {
    throw std::invalid_argument(key + ".center_of_mass: must be finite");
  }
  if (!row.inertia.allFinite() || row.inertia != row.inertia.transpose()) {
    throw std::invalid_argument(key +
                                ".inertia: must be a finite symmetric 3x3 matrix (kg m², about "
                                "the centre of mass, DH frame axes)");
  }
}

}  // namespace

Chain chain_from_dh(const DhTable& table, const std::string& source) {
  if (table.rows.empty()) {
    throw std::invalid_argument(source + ": a DH table needs at least one row");
  }
  Chain chain;
  chain.source = source;
  chain.base = "base";
  chain.tip_link = "tip";
  check_finite(source + ".tip.d", table.tip.d);
  check_finite(source + ".tip.a", table.tip.a);
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  for (std::size_t k = 0; k < table.rows.size(); ++k) {
    const DhRow& row = table.rows[k];
    const std::string key = cat(source, "[", k, "]");
    check_row(row, key);
    const std::string i = cat(k + 1);
    Joint joint;
    joint.name = row.name.empty() ? "joint" + i : row.name;
    joint.link = "link" + i;
    joint.where = key;
    // J_i in J_{i-1}: Trans(x, a_{i-1}) Rot(x, α_{i-1}) Trans(z, d_i) Rot(z, θ_offset_i).
    Eigen::Matrix3d previous_twist = Eigen::Matrix3d::Identity();
    if (k > 0) {
      const DhRow& previous = table.rows[k - 1];
      add_length(joint.offset, cat("a", k), previous.a, x);
      previous_twist = rot_x(previous.alpha);
    }
    add_length(joint.offset, "d" + i, row.d, previous_twist * z);
    joint.rotation = previous_twist * rot_z(row.theta_offset);
    joint.axis = z;
    // Link i's inertial parameters from DH frame i = J_i Trans(x, a_i) Rot(x, α_i) into J_i.
    const Eigen::Matrix3d twist = rot_x(row.alpha);
    joint.inertial.mass = row.mass;
    joint.inertial.center_of_mass = row.a * x + twist * row.center_of_mass;
    joint.inertial.inertia = twist * row.inertia * twist.transpose();
    joint.effort_limit = row.effort_limit;
    joint.damping = row.damping;
    joint.friction = row.friction;
    chain.joints.push_back(std::move(joint));
  }
  const DhRow& last = table.rows.back();
  const std::string n = cat(table.rows.size());
  const std::string next = cat(table.rows.size() + 1);
  add_length(chain.tip, "a" + n, last.a, x);
  add_length(chain.tip, "d" + next, table.tip.d, rot_x(last.alpha) * z);
  add_length(chain.tip, "a" + next, table.tip.a, x);
  return chain;
}

}  // namespace aic::chain
