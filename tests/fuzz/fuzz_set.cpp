// Fuzz target: the `--set dotted.key=VALUE` overrides (aic-sim --set, the points of aic-batch).
// The input's first byte picks a shipped scenario as the base; the rest is one override a line.
// Every input either loads or is rejected with a ConfigError, and a loaded scenario survives its
// round trip through to_yaml.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "aic/io/scenario.hpp"
#include "fuzz_support.hpp"

namespace {

constexpr std::array kBases = {
    "configs/paper/test1_unconstrained.yaml",    "configs/paper/test2_ring_contact.yaml",
    "configs/paper/test1_physical_arm.yaml",     "configs/digital/test1_1khz.yaml",
    "configs/robust/test2_1khz_projection.yaml", "configs/examples/wall_setpoint.yaml",
    "configs/paper/test1_tanh_pd.yaml",          "configs/examples/horizontal_arm_ring.yaml",
};

const std::vector<std::string>& bases() {
  static const std::vector<std::string> texts = [] {
    std::vector<std::string> t;
    for (const char* file : kBases) t.push_back(aic::fuzz::source_file(file));
    return t;
  }();
  return texts;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string& base = bases()[data[0] % kBases.size()];
  std::vector<std::string> overrides;
  std::string line;
  for (std::size_t i = 1; i < size; ++i) {
    const char c = static_cast<char>(data[i]);
    if (c == '\n') {
      overrides.push_back(line);
      line.clear();
    } else {
      line.push_back(c);
    }
  }
  if (!line.empty()) overrides.push_back(line);
  aic::io::Scenario scenario;
  try {
    scenario = aic::io::parse_scenario(base, "base.yaml", overrides);
  } catch (const aic::io::ConfigError&) {
    return 0;
  }
  aic::fuzz::expect_round_trip(scenario);
  return 0;
}
