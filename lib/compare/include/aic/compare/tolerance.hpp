#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace aic::compare {

/// How far a candidate trace may move from the reference. A reference sample r at time t passes
/// when some candidate value c within the time window [t - time, t + time] satisfies
/// |c - r| <= absolute + relative * |r|.
struct Tolerance {
  double absolute = 1e-9;  ///< atol, in the dataset's units
  double relative = 1e-6;  ///< rtol, dimensionless
  double time = 0.0;       ///< half-width dt of the tolerance tube in time, s (0: value only)
};

/// The built-in default, used when neither a tolerance file nor an option sets one.
inline constexpr Tolerance kDefaultTolerance{};

/// Some of the fields of a Tolerance; the unset ones are taken from the default tolerance.
struct TolerancePatch {
  std::optional<double> absolute;
  std::optional<double> relative;
  std::optional<double> time;

  /// `base` with the fields that this patch sets replaced.
  [[nodiscard]] Tolerance applied_to(const Tolerance& base) const;
};

/// Tolerance for the datasets whose path matches a glob pattern.
struct ToleranceRule {
  std::string pattern;    ///< glob on dataset paths, starts with '/', see glob_match()
  TolerancePatch values;  ///< fields left unset inherit the default tolerance
  std::string origin;     ///< where the rule was written: "FILE:LINE:COL" or "--tol"
};

/// The default tolerance and the ordered rules; the first rule whose pattern matches a dataset
/// path decides that dataset's tolerance.
struct ToleranceSet {
  Tolerance fallback = kDefaultTolerance;
  std::vector<ToleranceRule> rules;

  /// Index of the first rule matching `path`, or nullopt when the default applies.
  [[nodiscard]] std::optional<std::size_t> find_rule(std::string_view path) const;
  /// The tolerance that applies to the dataset `path`.
  [[nodiscard]] Tolerance resolve(std::string_view path) const;
};

/// The contents of a tolerance file: a default patch and ordered rules.
struct ToleranceFile {
  TolerancePatch default_values;
  std::vector<ToleranceRule> rules;
};

/// Glob match of a dataset path: `*` matches any run of characters other than '/', `**` any run
/// including '/', `?` one character other than '/'; every other character matches itself.
[[nodiscard]] bool glob_match(std::string_view pattern, std::string_view path);

/// Checks a glob pattern (non-empty, starts with '/'); throws Error naming `where` otherwise.
void validate_pattern(std::string_view pattern, std::string_view where);

/// Loads a tolerance file strictly. Format:
///
///     default:            # optional
///       atol: 1.0e-9
///       rtol: 1.0e-6
///       time_tolerance: 0.0
///     datasets:           # optional, first match wins, in this order
///       - pattern: /estimate/*
///         atol: 1.0e-6    # any of atol, rtol, time_tolerance; unset ones inherit the default
///
/// Unknown or repeated keys, values that are not finite non-negative numbers, a missing or bad
/// pattern and YAML syntax errors throw Error with "FILE:LINE:COL: what".
[[nodiscard]] ToleranceFile load_tolerance_file(const std::string& path);

/// The same from YAML text; `name` stands for the file name in messages.
[[nodiscard]] ToleranceFile parse_tolerance_yaml(const std::string& text, const std::string& name);

/// Parses the command-line rule "PATTERN=ATOL,RTOL[,TIME_TOL]" (the value of --tol).
[[nodiscard]] ToleranceRule parse_tolerance_rule(std::string_view text);

/// Combines the sources of tolerances. The default is the built-in kDefaultTolerance overridden
/// by the file's `default`, then by `option_default` (--atol, --rtol, --time-tol); the rules are
/// `option_rules` (--tol, in order) followed by the file's rules, so an option rule wins over a
/// file rule for the same dataset. `file` may be null.
[[nodiscard]] ToleranceSet combine_tolerances(const ToleranceFile* file,
                                              const TolerancePatch& option_default,
                                              const std::vector<ToleranceRule>& option_rules);

/// Parses a tolerance number given as an option value: finite and >= 0, or throws Error naming
/// `option`.
[[nodiscard]] double parse_tolerance_value(std::string_view text, std::string_view option);

}  // namespace aic::compare
