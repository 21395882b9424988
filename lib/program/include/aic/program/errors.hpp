#pragma once
// What the programs (aic-sim, aic-batch, aic-compare) and the runner's threads do with an
// exception nothing else handled: one line that says what failed, never std::terminate.

#include <exception>
#include <iostream>
#include <new>
#include <string>

namespace aic::program {

// What failed, on one line: "out of memory" for std::bad_alloc, otherwise the exception's
// what() with its line breaks turned into spaces.
inline std::string describe(const std::exception& e) {
  if (dynamic_cast<const std::bad_alloc*>(&e) != nullptr) return "out of memory";
  std::string text = e.what();
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

// The same for the exception being handled (called in a catch block), whatever its type.
inline std::string describe_current_exception() {
  try {
    throw;
  } catch (const std::exception& e) {
    return describe(e);
  } catch (...) {
    return "unexpected error (an exception of unknown type)";
  }
}

// Runs a program's `body` (which returns its exit code). An exception that escapes it is reported
// as "PROGRAM: WHAT FAILED" on stderr and ends the program with `exit_code`.
template <class Body>
int run_main(const char* program, int exit_code, Body&& body) noexcept {
  try {
    return body();
  } catch (...) {
    try {
      std::cerr << program << ": " << describe_current_exception() << "\n";
    } catch (...) {  // stderr itself failed: the exit code is all that is left
    }
    return exit_code;
  }
}

}  // namespace aic::program
