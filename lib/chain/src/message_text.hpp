// The chain library's message helpers (library-internal): the parts of a message written one
// after another, and a number as messages show it.
#pragma once

#include <sstream>
#include <string>

namespace aic::chain::detail {

// The parts written one after another (numbers as an ostream writes them).
template <class... Parts>
std::string cat(const Parts&... parts) {
  std::ostringstream s;
  (s << ... << parts);
  return s.str();
}

// A number as messages show it (the shortest of %g's six digits).
inline std::string number_text(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

}  // namespace aic::chain::detail
