#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "aic/compare/tolerance.hpp"
#include "aic/compare/trace.hpp"

namespace aic::compare {

/// The reference sample that came closest to, or went furthest past, its tolerance.
struct Violation {
  double excess = 0.0;     ///< distance - allowed; > 0 outside tolerance, +inf for NaN/inf mismatch
  double reference = 0.0;  ///< the reference value r
  double candidate = 0.0;  ///< the candidate value compared with r (the closest one in the tube)
  double time = 0.0;       ///< reference time of the sample, s
  std::size_t row = 0;     ///< reference row
  std::size_t column = 0;  ///< column of the dataset (0 for a vector)
};

/// The comparison of one dataset of the reference with the candidate.
struct DatasetResult {
  std::string path;
  bool passed = false;
  Tolerance tolerance;         ///< the tolerance that applied
  std::string tolerance_from;  ///< "default" or "PATTERN (ORIGIN)" of the rule that matched
  /// Set when the dataset could not be compared sample by sample (missing from the candidate,
  /// different column count); then it failed and the counts below are zero.
  std::string problem;
  std::size_t columns = 0;
  std::size_t samples = 0;                   ///< reference rows
  std::size_t failing_samples = 0;           ///< rows with at least one column outside tolerance
  std::size_t nonfinite_mismatches = 0;      ///< values that are NaN/inf in one file only
  std::size_t uncovered_samples = 0;         ///< rows beyond the candidate's time span (failing)
  std::optional<double> first_failure_time;  ///< s
  /// Largest |c - r| over the values that are finite in both (in the tube: the distance from r to
  /// the closest candidate value in the window); 0 when none were compared.
  double max_difference = 0.0;
  std::optional<Violation> worst;  ///< max excess over all compared values
};

/// A scenario key whose value differs between the two files; nullopt when the key is absent.
struct ScenarioDifference {
  std::string key;  ///< dotted, e.g. "simulation.duration"
  std::optional<std::string> reference;
  std::optional<std::string> candidate;
};

/// What a file-level attribute was in each file (nullopt: absent).
struct AttributePair {
  std::optional<std::string> reference;
  std::optional<std::string> candidate;
  [[nodiscard]] bool differs() const { return reference != candidate; }
};

/// A tolerance rule that matched no dataset of the reference (probably a misspelled pattern).
struct UnusedRule {
  std::string pattern;
  std::string origin;
};

/// The whole comparison of two trace files.
struct Report {
  std::string reference_file;
  std::string candidate_file;
  bool passed = false;
  /// File-level failures (status not completed, time span not covered), each a sentence.
  std::vector<std::string> problems;
  std::vector<DatasetResult> datasets;      ///< one per reference trace dataset, by path
  std::vector<std::string> candidate_only;  ///< datasets only the candidate has
  AttributePair status;
  AttributePair status_message;
  AttributePair software_version;
  AttributePair source_revision;
  std::vector<ScenarioDifference> scenario_differences;
  /// Set when a stored scenario could not be parsed as YAML; the difference list is then empty.
  std::vector<std::string> scenario_notes;
  std::vector<UnusedRule> unused_rules;
  double reference_start = 0.0, reference_end = 0.0;  ///< reference time span, s
  double candidate_start = 0.0, candidate_end = 0.0;  ///< candidate time span, s
  std::size_t reference_samples = 0, candidate_samples = 0;
  /// Samples before this reference time are not judged (--from); -inf: all are.
  double from = -std::numeric_limits<double>::infinity();

  [[nodiscard]] std::size_t failed_datasets() const;
};

/// The candidate's time span must reach the reference's ends within this many seconds per second
/// of reference span (at least this many seconds): 1e-9.
inline constexpr double kRelativeTimeEpsilon = 1e-9;

/// Compares `candidate` with `reference` on the reference's time grid (linear interpolation of
/// the candidate), dataset by dataset with the tolerance `tolerances` resolves for each path.
/// Reference samples before `from` (s) are not judged: the transient can be judged apart.
[[nodiscard]] Report compare(const TraceFile& reference, const TraceFile& candidate,
                             const ToleranceSet& tolerances,
                             double from = -std::numeric_limits<double>::infinity());

/// One summary metric (or one column of a vector metric) of both runs.
struct SummaryRow {
  std::string label;  ///< e.g. "rms_tracking_error", "final_dynamic_estimate θd2"
  std::string units;
  std::optional<double> reference, candidate;  ///< nullopt: absent from that file
};

/// The /summary metrics of both files side by side, by name, vector metrics one row per column
/// named after its axis (θk1.., θd1.., τ1.., else [i]).
[[nodiscard]] std::vector<SummaryRow> summary_rows(const TraceFile& reference,
                                                   const TraceFile& candidate);

/// Why two traces are not of one arm, or nullopt when they are: what `aic-plot compare` checks,
/// the number of columns of /joint/position (n), /task/position (m), /estimate/kinematic (p) and
/// /estimate/dynamic (r), a dataset absent from one but not the other included. The model's name
/// may differ (the paper's arm as planar2r and as a serial chain from its URDF). The text names
/// both: "arm.model M, n = 2, m = 2, p = 2, r = 5 against ...".
[[nodiscard]] std::optional<std::string> arm_difference(const TraceFile& reference,
                                                        const TraceFile& candidate);

/// Lists the scenario keys whose values differ between two YAML texts. Both are flattened to
/// dotted keys (a sequence of scalars is one value, written in flow style; other sequences give
/// key[i]); numbers are compared by value. Throws Error when a text is not valid YAML.
[[nodiscard]] std::vector<ScenarioDifference> scenario_differences(const std::string& reference,
                                                                   const std::string& candidate);

}  // namespace aic::compare
