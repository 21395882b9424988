#include "fuzz_support.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>

#include "aic/io/scenario.hpp"

namespace aic::fuzz {

namespace {

std::filesystem::path& scratch_path() {
  static std::filesystem::path path;
  return path;
}

void remove_scratch() {
  std::error_code ec;
  if (!scratch_path().empty()) std::filesystem::remove(scratch_path(), ec);
}

}  // namespace

const std::filesystem::path& scratch_file(const std::uint8_t* data, std::size_t size,
                                          const std::string& suffix) {
  std::filesystem::path& path = scratch_path();
  if (path.empty()) {
    path = std::filesystem::temp_directory_path() /
           ("aic-fuzz-" + std::to_string(::getpid()) + suffix);
    std::atexit(remove_scratch);
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write the scratch file %s\n", path.c_str());
    std::abort();
  }
  return path;
}

std::string source_file(const std::string& relative) {
  const std::filesystem::path path = std::filesystem::path(AIC_SOURCE_DIR) / relative;
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in || text.str().empty()) {
    std::fprintf(stderr, "fuzz: cannot read %s\n", path.c_str());
    std::abort();
  }
  return text.str();
}

void expect_round_trip(const io::Scenario& scenario) {
  const std::string resolved = io::to_yaml(scenario);
  try {
    if (!(io::parse_scenario(resolved, "resolved.yaml") == scenario)) {
      std::fprintf(stderr, "the resolved scenario reads back differently:\n%s\n", resolved.c_str());
      std::abort();
    }
  } catch (const io::ConfigError& e) {
    std::fprintf(stderr, "the resolved scenario does not load: %s\n%s\n", e.what(),
                 resolved.c_str());
    std::abort();
  }
}

}  // namespace aic::fuzz
