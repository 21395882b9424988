#pragma once

#include <stdexcept>
#include <string>

namespace aic::compare {

/// Input that cannot be compared at all: a missing or unreadable file, a file that is not an
/// aic-trace, a malformed tolerance file or option. The message names the file (and, for YAML,
/// the line and column) and the reason. aic-compare maps it to exit status 2.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace aic::compare
