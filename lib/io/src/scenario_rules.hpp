// The loader's semantic step (scenario_rules.cpp): the rules that relate several fields of a
// scenario the reader has read, appended to `problems` as "FILE:LINE:COL: dotted.key: ...".
// It completes the scenario too: a physical arm's θk, θd, gravity's default, a wall's unit
// normal. Library-internal.
#pragma once

#include <string>
#include <vector>

#include "aic/io/scenario.hpp"
#include "scenario_reader.hpp"

namespace aic::io::detail {

void check_rules(const ScenarioReader& reader, std::vector<std::string>& problems,
                 Scenario& scenario);

}  // namespace aic::io::detail
