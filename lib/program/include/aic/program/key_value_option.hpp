#pragma once
// An option that takes one word KEY=VALUE (aic-sim --set, aic-compare --tol) given as two words,
// "--set KEY VALUE": the option parser takes KEY as the option's value and VALUE as one more
// positional argument, and the program would only say it got too many files. This finds the
// mistake on the command line itself, so that the program can say what it is.

#include <optional>
#include <string>
#include <string_view>

namespace aic::program {

namespace detail {

// A word the shell passes as it is (no quotes needed).
inline bool shell_plain(std::string_view word) {
  if (word.empty()) return false;
  for (const char c : word) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       std::string_view("._-+/=:,@%").find(c) != std::string_view::npos;
    if (!plain) return false;
  }
  return true;
}

inline std::string shell_word(const std::string& word) {
  if (shell_plain(word)) return word;
  std::string quoted = "'";
  for (const char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// An option word ("-o", "--quiet"), not a negative number.
inline bool option_word(std::string_view word) {
  return word.size() > 1 && word[0] == '-' && !(word[1] >= '0' && word[1] <= '9') && word[1] != '.';
}

// The next word could be the VALUE the user meant: not an option and not a scenario file.
inline bool looks_like_a_value(std::string_view word) {
  if (option_word(word)) return false;
  auto ends_with = [word](std::string_view end) {
    return word.size() >= end.size() && word.substr(word.size() - end.size()) == end;
  };
  return !ends_with(".yaml") && !ends_with(".yml");
}

}  // namespace detail

// The first value of the long option `option` (e.g. "--set", given as "--set VALUE" or
// "--set=VALUE") in argv that has no '=': "--set takes FORM (got 'KEY'; did you mean
// --set KEY=VALUE?)", the suggestion only when the next word looks like the value meant.
// Nothing when every value of the option holds a '=', and for an option word where its value
// should be (the option parser says the value is missing). Called before the option parser, which
// would otherwise take a negative VALUE ("-1e-3") for an unknown option.
inline std::optional<std::string> key_value_mistake(int argc, const char* const* argv,
                                                    const std::string& option,
                                                    const std::string& form) {
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word == "--") break;  // what follows is positional
    std::string value;
    int next = i + 1;
    if (word == option) {
      if (i + 1 >= argc) return std::nullopt;  // the option parser says the value is missing
      value = argv[i + 1];
      next = i + 2;
    } else if (word.rfind(option + "=", 0) == 0) {
      value = word.substr(option.size() + 1);
    } else {
      continue;
    }
    if (word == option && detail::option_word(value)) return std::nullopt;
    if (value.find('=') == std::string::npos) {
      std::string message = option + " takes " + form + " (got '" + value + "'";
      if (next < argc && detail::looks_like_a_value(argv[next])) {
        message +=
            "; did you mean " + option + " " + detail::shell_word(value + "=" + argv[next]) + "?";
      }
      return message + ")";
    }
    if (word == option) ++i;  // its value is not an option of its own
  }
  return std::nullopt;
}

}  // namespace aic::program
