// A serial arm's description: the URDF (aic/chain/urdf.hpp) and the generic model derived from
// it (aic/chain/serial_arm.hpp), for the loader.

#include "serial_description.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "aic/chain/dh.hpp"
#include "aic/chain/serial_arm.hpp"
#include "aic/chain/urdf.hpp"
#include "number_text.hpp"

namespace aic::io::detail {

Eigen::Vector3d gravity_of(const SerialDescription& d) {
  if (d.gravity.size() == 3) return {d.gravity[0], d.gravity[1], d.gravity[2]};
  return {0.0, 0.0, -kStandardGravity};
}

namespace {

// The scenario's DH rows as the chain library's table (dh.hpp).
chain::DhTable dh_table(const SerialDescription& d) {
  chain::DhTable table;
  for (const DhLink& link : d.dh) {
    chain::DhRow row;
    row.a = link.a;
    row.alpha = link.alpha;
    row.d = link.d;
    row.theta_offset = link.offset;
    row.mass = link.mass;
    row.center_of_mass = Eigen::Vector3d(link.center_of_mass.at(0), link.center_of_mass.at(1),
                                         link.center_of_mass.at(2));
    const std::vector<double>& i = link.inertia;
    if (i.size() == 3) {
      row.inertia = Eigen::Vector3d(i[0], i[1], i[2]).asDiagonal();
    } else {  // [Ixx, Iyy, Izz, Ixy, Iyz, Ixz]
      row.inertia << i.at(0), i.at(3), i.at(5), i.at(3), i.at(1), i.at(4), i.at(5), i.at(4),
          i.at(2);
    }
    row.effort_limit = link.effort_limit;
    row.damping = link.viscous;
    row.friction = link.coulomb;
    row.name = link.name.value_or("");
    table.rows.push_back(std::move(row));
  }
  table.tip = {d.dh_tip.d, d.dh_tip.a};
  return table;
}

}  // namespace

std::shared_ptr<const chain::Chain> read_chain(const SerialDescription& d) {
  if (!d.dh.empty()) {
    return std::make_shared<const chain::Chain>(chain::chain_from_dh(dh_table(d), kDhKey));
  }
  chain::UrdfOptions options;
  options.tip = d.tip.value_or("");
  options.split_axes = d.split_axes;
  return std::make_shared<const chain::Chain>(chain::read_urdf(d.urdf, options));
}

SerialDerivation derive_serial(const SerialDescription& d) {
  auto chain = read_chain(d);
  const std::size_t joints = chain->joints.size();
  if (joints != kSerialJoints) {
    throw std::invalid_argument(
        d.urdf + ": the chain has " + std::to_string(joints) +
        " moving joints; a scenario runs a planar chain of 2 (a chain of n joints has a task of "
        "n coordinates, and a scenario's environment and path keys are planar)");
  }
  const chain::SerialArm<2> arm(*chain, gravity_of(d));
  SerialDerivation out;
  out.chain = chain;
  out.dimensions = {2, 2, static_cast<std::size_t>(arm.kinematic_parameter_count()),
                    static_cast<std::size_t>(arm.dynamic_parameter_count())};
  const auto theta_k = arm.kinematic_parameters(*chain);
  const auto theta_d = arm.dynamic_parameters(*chain);
  out.kinematic_parameters.assign(theta_k.data(), theta_k.data() + theta_k.size());
  out.dynamic_parameters.assign(theta_d.data(), theta_d.data() + theta_d.size());
  const auto& length_names = arm.kinematic_parameter_names();
  for (std::size_t k = 0; k < length_names.size(); ++k) {
    out.kinematic_definitions.push_back("θk" + std::to_string(k + 1) + " = " + length_names[k] +
                                        " (m)");
  }
  for (int k = 0; k < arm.dynamic_parameter_count(); ++k) {
    out.dynamic_definitions.push_back(arm.dynamic_parameter_formula(k) + " (" +
                                      arm.dynamic_parameter_units()[static_cast<std::size_t>(k)] +
                                      ")");
  }
  return out;
}

std::optional<std::string> serial_not_positive_definite(const SerialDescription& d,
                                                        const std::vector<double>& theta_d,
                                                        std::string_view symbol) {
  const chain::SerialArm<2> arm(*d.chain, gravity_of(d));
  if (theta_d.size() != static_cast<std::size_t>(arm.dynamic_parameter_count())) return {};
  chain::SerialArm<2>::DynamicParameters th(arm.dynamic_parameter_count());
  for (int k = 0; k < th.size(); ++k) th[k] = theta_d[static_cast<std::size_t>(k)];
  double smallest = 0.0;
  chain::SerialArm<2>::JointVector at = chain::SerialArm<2>::JointVector::Zero();
  bool first = true;
  for (int i = 0; i < kInertiaGrid; ++i) {
    for (int j = 0; j < kInertiaGrid; ++j) {
      const chain::SerialArm<2>::JointVector q(2.0 * std::numbers::pi * i / kInertiaGrid,
                                               2.0 * std::numbers::pi * j / kInertiaGrid);
      const Eigen::Matrix2d m = arm.inertia(arm.configure(q), th);
      const double lowest =
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(m, Eigen::EigenvaluesOnly)
              .eigenvalues()[0];
      if (first || lowest < smallest) {
        smallest = lowest;
        at = q;
        first = false;
      }
    }
  }
  if (smallest > 0.0) return {};
  return "is not positive definite: its smallest eigenvalue is " + text::number(smallest) +
         " at q = [" + text::number(at[0]) + ", " + text::number(at[1]) + "] rad for " +
         std::string(symbol) + " (M sampled every 5° of each joint)";
}

}  // namespace aic::io::detail
