// A serial arm's description (arm.description): its URDF read into a chain and the generic model
// derived from it, for the loader's list lengths and the derived θk, θd.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "aic/io/scenario.hpp"

namespace aic::io::detail {

// The longest chain a scenario runs: 2 joints (a planar task) or 3 (a spatial one); a chain of
// n joints has a task of its n tip coordinates.
inline constexpr std::size_t kSerialJoints = 3;

struct SerialDerivation {
  ModelDimensions dimensions;
  std::vector<double> kinematic_parameters;        // θk of the file
  std::vector<double> dynamic_parameters;          // θd of the file
  std::vector<std::string> kinematic_definitions;  // "θk1 = elbow (m)"
  std::vector<std::string> dynamic_definitions;    // "θd2 = l_elbow·h2x (N m s²/rad)"
  std::shared_ptr<const chain::Chain> chain;
};

// The scenario key of a DH table: the chain's source, and its joints' `where` is KEY[i].
inline constexpr const char* kDhKey = "arm.description.dh";

// The chain a description gives: its DH table when it has one, else d.urdf (already absolute).
// Throws std::invalid_argument with what is wrong and where (the readers' messages).
std::shared_ptr<const chain::Chain> read_chain(const SerialDescription& d);

// Reads the chain (read_chain) and derives the model. Throws std::invalid_argument with what
// is wrong and where in the file (the readers' and the derivation's messages).
SerialDerivation derive_serial(const SerialDescription& d);

// Why M(q; θd) of the description's chain is not positive definite, or nothing when it is at
// every q of a grid of kInertiaGrid angles per joint (a serial arm has no exact check over every
// q; the run loop checks each step). `symbol` names θd in the message.
inline constexpr int kInertiaGrid = 72;  // every 5°
std::optional<std::string> serial_not_positive_definite(const SerialDescription& d,
                                                        const std::vector<double>& theta_d,
                                                        std::string_view symbol);

}  // namespace aic::io::detail
