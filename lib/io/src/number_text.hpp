// Number formatting (internal to io) shared by the scenario messages and the YAML writer.
#pragma once

#include <charconv>
#include <string>
#include <system_error>
#include <vector>

namespace aic::io::text {

// Shortest text that reads back as exactly the same double.
inline std::string number(double value) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (ec != std::errc()) return "?";
  return std::string(buffer, end);
}

// The same, always with a decimal point and a signed exponent ("20000.0", "1.0e-04"), so that
// YAML 1.1 readers (PyYAML) also take it for a float rather than an integer or a string.
inline std::string yaml_number(double value) {
  std::string s = number(value);
  const std::size_t e = s.find('e');
  if (e == std::string::npos) {
    if (s.find_first_of(".ni") == std::string::npos) s += ".0";  // not nan/inf
  } else if (s.find('.') == std::string::npos) {
    s.insert(e, ".0");
  }
  return s;
}

// "[a, b, c]" with each number written as by number() (or yaml_number()).
inline std::string list(const std::vector<double>& values, bool yaml = false) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ", ";
    out += yaml ? yaml_number(values[i]) : number(values[i]);
  }
  return out + "]";
}

}  // namespace aic::io::text
