// The scenario tests' input: a valid scenario held as lines and edited one line at a time, so
// that the line of every expected `s.yaml:LINE:COL` message is fixed in the test that expects
// it, and the problems its loading reports.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "aic/io/scenario.hpp"

namespace aic::io::scenario_text {

// Edits of Base: replace line n (1-based), insert after line n, or remove line n.
template <const std::vector<std::string>& Base>
struct Text {
  std::vector<std::string> lines = Base;
  Text& replace(std::size_t n, std::string line) {
    lines.at(n - 1) = std::move(line);
    return *this;
  }
  Text& insert_after(std::size_t n, std::string line) {
    lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(n), std::move(line));
    return *this;
  }
  Text& remove(std::size_t n) {
    lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(n - 1));
    return *this;
  }
  std::string str() const {
    std::string s;
    for (const auto& l : lines) s += l + "\n";
    return s;
  }
};

// Every problem loading `yaml` (as s.yaml, with the --set overrides) reports; none if it loads.
inline std::vector<std::string> problems_of(const std::string& yaml,
                                            const std::vector<std::string>& overrides = {}) {
  try {
    parse_scenario(yaml, "s.yaml", overrides);
  } catch (const ConfigError& e) {
    return e.problems();
  }
  return {};
}

template <const std::vector<std::string>& Base>
std::vector<std::string> problems_of(const Text<Base>& text,
                                     const std::vector<std::string>& overrides = {}) {
  return problems_of(text.str(), overrides);
}

}  // namespace aic::io::scenario_text
