// Number formatting shared by the scenario messages and the YAML writer.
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

// "[a, b, c]" with each number written as by number().
inline std::string list(const std::vector<double>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ", ";
    out += number(values[i]);
  }
  return out + "]";
}

}  // namespace aic::io::text
