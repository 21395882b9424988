// Fuzz target: the scenario loader on YAML text (aic-sim FILE reads a file the same way). Every
// input either loads or is rejected with a ConfigError; a loaded scenario must also survive its
// own round trip (to_yaml, then loading that), which --print-config and aic-batch --resolve rely
// on.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "aic/io/scenario.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  aic::io::Scenario scenario;
  try {
    scenario = aic::io::parse_scenario(text, "fuzz.yaml");
  } catch (const aic::io::ConfigError&) {
    return 0;
  }
  aic::fuzz::expect_round_trip(scenario);
  return 0;
}
