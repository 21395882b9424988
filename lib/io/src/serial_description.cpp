// A serial arm's description: the URDF (aic/chain/urdf.hpp) or DH table (aic/chain/dh.hpp) and
// the generic model derived from it (aic/chain/serial_arm.hpp), for the loader.

#include "serial_description.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "aic/chain/dh.hpp"
#include "aic/chain/serial_arm.hpp"
#include "aic/chain/urdf.hpp"
#include "number_text.hpp"

namespace aic::io {

Eigen::Vector3d gravity_of(const SerialDescription& d) {
  if (d.gravity.size() == 3) return {d.gravity[0], d.gravity[1], d.gravity[2]};
  return {0.0, 0.0, -kStandardGravity};
}

}  // namespace aic::io

namespace aic::io::detail {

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

namespace {

// The generic model of the chain, for its number of joints (2 or 3; kSerialJoints).
template <class F>
decltype(auto) with_serial_arm(const chain::Chain& chain, const Eigen::Vector3d& gravity, F&& f) {
  if (chain.joints.size() == 3) return f(chain::SerialArm<3>(chain, gravity));
  return f(chain::SerialArm<2>(chain, gravity));
}

template <int N>
void derive(const chain::SerialArm<N>& arm, const chain::Chain& chain, SerialDerivation& out) {
  out.dimensions = {N, N, static_cast<std::size_t>(arm.kinematic_parameter_count()),
                    static_cast<std::size_t>(arm.dynamic_parameter_count())};
  const auto theta_k = arm.kinematic_parameters(chain);
  const auto theta_d = arm.dynamic_parameters(chain);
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
}

// The lowest eigenvalue of M(q; θd) over the grid, and where. M does not depend on q1 (turning
// the whole chain about its first axis changes no kinetic energy): q1 = 0, the others sampled.
template <int N>
std::pair<double, typename chain::SerialArm<N>::JointVector> lowest_inertia(
    const chain::SerialArm<N>& arm, const typename chain::SerialArm<N>::DynamicParameters& th) {
  using JointVector = typename chain::SerialArm<N>::JointVector;
  using Matrix = Eigen::Matrix<double, N, N>;
  double smallest = 0.0;
  JointVector at = JointVector::Zero();
  bool first = true;
  int points = 1;
  for (int i = 1; i < N; ++i) points *= kInertiaGrid;
  for (int point = 0; point < points; ++point) {
    JointVector q = JointVector::Zero();
    for (int i = 1, code = point; i < N; ++i, code /= kInertiaGrid)
      q[i] = 2.0 * std::numbers::pi * (code % kInertiaGrid) / kInertiaGrid;
    const Matrix m = arm.inertia(arm.configure(q), th);
    const double lowest =
        Eigen::SelfAdjointEigenSolver<Matrix>(m, Eigen::EigenvaluesOnly).eigenvalues()[0];
    if (first || lowest < smallest) {
      smallest = lowest;
      at = q;
      first = false;
    }
  }
  return {smallest, at};
}

}  // namespace

SerialDerivation derive_serial(const SerialDescription& d) {
  auto chain = read_chain(d);
  const std::size_t joints = chain->joints.size();
  if (joints < 2 || joints > kSerialJoints) {
    // A file's name leads the message; a table's key is where the loader reports it already.
    throw std::invalid_argument(
        (d.dh.empty() ? chain->source + ": " : std::string()) + "the chain has " +
        std::to_string(joints) +
        " moving joints; a scenario runs a chain of 2 (a planar task x = [x1, x2]) or 3 (a "
        "spatial task x = [x1, x2, x3]): the task is the tip position, of as many coordinates as "
        "the chain has joints");
  }
  SerialDerivation out;
  out.chain = chain;
  with_serial_arm(*chain, gravity_of(d), [&](const auto& arm) { derive(arm, *chain, out); });
  return out;
}

std::optional<std::string> serial_not_positive_definite(const SerialDescription& d,
                                                        const std::vector<double>& theta_d,
                                                        std::string_view symbol) {
  return with_serial_arm(
      *d.chain, gravity_of(d), [&](const auto& arm) -> std::optional<std::string> {
        using Arm = std::decay_t<decltype(arm)>;
        if (theta_d.size() != static_cast<std::size_t>(arm.dynamic_parameter_count())) return {};
        typename Arm::DynamicParameters th(arm.dynamic_parameter_count());
        for (int k = 0; k < th.size(); ++k) th[k] = theta_d[static_cast<std::size_t>(k)];
        const auto [smallest, at] = lowest_inertia(arm, th);
        if (smallest > 0.0) return {};
        std::string where;
        for (int i = 0; i < at.size(); ++i) where += (i ? ", " : "") + text::number(at[i]);
        return "is not positive definite: its smallest eigenvalue is " + text::number(smallest) +
               " at q = [" + where + "] rad for " + std::string(symbol) +
               " (M sampled every 5° of each joint but the first, on which it does not depend)";
      });
}

}  // namespace aic::io::detail
