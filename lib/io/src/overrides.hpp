// The --set overrides (overrides.cpp). Library-internal.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "scenario_reader.hpp"

namespace aic::io::detail {

// Applies one "dotted.key=VALUE" (VALUE parsed as YAML; a null VALUE removes the key) to `root`,
// records the keys it wrote in `provenance`, and appends what is wrong with it to `problems`.
void apply_override(YAML::Node& root, const std::string& text, Provenance& provenance,
                    std::vector<std::string>& problems);

}  // namespace aic::io::detail
