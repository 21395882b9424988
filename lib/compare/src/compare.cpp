#include "aic/compare/compare.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

namespace aic::compare {

std::size_t Report::failed_datasets() const {
  return static_cast<std::size_t>(std::count_if(datasets.begin(), datasets.end(),
                                                [](const DatasetResult& d) { return !d.passed; }));
}

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::string seconds(double t) {
  std::ostringstream out;
  out.precision(10);
  out << t;
  return out.str();
}

// A point on the candidate's piecewise-linear curve: value = c[segment] + weight (c[segment+1] -
// c[segment]); weight 0 and 1 pick a sample exactly, so that equal grids compare sample by sample.
struct GridPoint {
  std::size_t segment = 0;
  double weight = 0.0;
};

// Locates times t (non-decreasing over calls, within the candidate's span) on the candidate grid.
class GridCursor {
 public:
  explicit GridCursor(const std::vector<double>& time) : time_(time) {}

  GridPoint locate(double t) {
    const std::size_t n = time_.size();
    if (n == 1) return {};
    while (segment_ + 2 < n && time_[segment_ + 1] <= t) ++segment_;
    const double t0 = time_[segment_];
    const double t1 = time_[segment_ + 1];
    if (t <= t0) return {segment_, 0.0};
    if (t >= t1) return {segment_, 1.0};
    return {segment_, (t - t0) / (t1 - t0)};
  }

 private:
  const std::vector<double>& time_;
  std::size_t segment_ = 0;
};

double value_at(const TraceDataset& data, std::size_t column, GridPoint p) {
  const double a = data.at(p.segment, column);
  if (p.weight == 0.0) return a;
  const double b = data.at(p.segment + 1, column);
  if (p.weight == 1.0) return b;
  return a + p.weight * (b - a);
}

// Where each reference row falls on the candidate grid, shared by every dataset.
struct Alignment {
  std::size_t covered_begin = 0;  // reference rows [covered_begin, covered_end) are within the
  std::size_t covered_end = 0;    // candidate's span (up to the epsilon)
  std::vector<GridPoint> at;      // per reference row; meaningful for covered rows
};

double clamp_to(double t, const std::vector<double>& span) {
  return std::clamp(t, span.front(), span.back());
}

Alignment align(const std::vector<double>& ref_time, const std::vector<double>& cand_time,
                double epsilon) {
  Alignment a;
  const std::size_t n = ref_time.size();
  a.at.resize(n);
  std::size_t i = 0;
  while (i < n && ref_time[i] < cand_time.front() - epsilon) ++i;
  a.covered_begin = i;
  GridCursor cursor(cand_time);
  for (; i < n && ref_time[i] <= cand_time.back() + epsilon; ++i) {
    a.at[i] = cursor.locate(clamp_to(ref_time[i], cand_time));
  }
  a.covered_end = i;
  return a;
}

// The tolerance tube of half-width dt around each covered reference row: the candidate curve at
// the window ends and the candidate samples strictly inside the window.
struct Tube {
  std::vector<GridPoint> low, high;
  std::vector<std::size_t> inner_begin, inner_end;
};

Tube make_tube(const std::vector<double>& ref_time, const std::vector<double>& cand_time,
               const Alignment& alignment, double dt) {
  Tube tube;
  const std::size_t n = ref_time.size();
  tube.low.resize(n);
  tube.high.resize(n);
  tube.inner_begin.assign(n, 0);
  tube.inner_end.assign(n, 0);
  GridCursor low_cursor(cand_time), high_cursor(cand_time);
  std::size_t begin = 0, end = 0;
  const std::size_t m = cand_time.size();
  for (std::size_t i = alignment.covered_begin; i < alignment.covered_end; ++i) {
    const double t = clamp_to(ref_time[i], cand_time);
    const double low = std::max(t - dt, cand_time.front());
    const double high = std::min(t + dt, cand_time.back());
    tube.low[i] = low_cursor.locate(low);
    tube.high[i] = high_cursor.locate(high);
    while (begin < m && cand_time[begin] <= low) ++begin;
    end = std::max(end, begin);
    while (end < m && cand_time[end] < high) ++end;
    tube.inner_begin[i] = begin;
    tube.inner_end[i] = end;
  }
  return tube;
}

// Indices of a sliding window kept in order of value, front = extreme (min or max). Each sample
// enters once, so a buffer of the candidate's length suffices.
class MonotoneWindow {
 public:
  void reset(std::size_t capacity) {
    buffer_.resize(capacity);
    head_ = tail_ = 0;
  }
  template <typename Before>
  void push(std::size_t k, const std::vector<double>& values, Before before) {
    while (tail_ > head_ && !before(values[buffer_[tail_ - 1]], values[k])) --tail_;
    buffer_[tail_++] = k;
  }
  void drop_before(std::size_t k) {
    while (tail_ > head_ && buffer_[head_] < k) ++head_;
  }
  [[nodiscard]] bool empty() const { return tail_ == head_; }
  [[nodiscard]] std::size_t front() const { return buffer_[head_]; }

 private:
  std::vector<std::size_t> buffer_;
  std::size_t head_ = 0, tail_ = 0;
};

// Reusable per-dataset buffers, allocated once per comparison.
struct Workspace {
  std::vector<char> row_failed;
  std::vector<double> column;           // one candidate column, contiguous
  std::vector<std::size_t> bad_prefix;  // number of non-finite samples before k
  MonotoneWindow minimum, maximum;
};

struct Tracker {
  DatasetResult& result;
  std::vector<char>& row_failed;
  const std::vector<double>& ref_time;
  double from;

  // `distance` = |candidate - reference|, `allowed` the tolerance there; a NaN/inf mismatch is
  // recorded with an infinite excess.
  void record(std::size_t row, std::size_t column, double reference, double candidate,
              double distance, double allowed) {
    if (ref_time[row] < from) return;
    result.max_difference = std::max(result.max_difference, distance);
    record_excess(row, column, reference, candidate, distance - allowed);
  }
  void mismatch(std::size_t row, std::size_t column, double reference, double candidate) {
    if (ref_time[row] < from) return;
    ++result.nonfinite_mismatches;
    record_excess(row, column, reference, candidate, kInfinity);
  }
  void record_excess(std::size_t row, std::size_t column, double reference, double candidate,
                     double excess) {
    if (!result.worst || excess > result.worst->excess) {
      result.worst = Violation{excess, reference, candidate, ref_time[row], row, column};
    }
    if (excess > 0.0) row_failed[row] = 1;
  }
};

void compare_values(const TraceDataset& ref, const TraceDataset& cand,
                    const std::vector<double>& ref_time, const Alignment& alignment,
                    const Tube* tube, const Tolerance& tol, double from, Workspace& work,
                    DatasetResult& result) {
  const std::size_t m = cand.rows;
  Tracker tracker{result, work.row_failed, ref_time, from};
  for (std::size_t col = 0; col < ref.columns; ++col) {
    if (tube) {
      work.column.resize(m);
      work.bad_prefix.resize(m + 1);
      work.bad_prefix[0] = 0;
      for (std::size_t k = 0; k < m; ++k) {
        work.column[k] = cand.at(k, col);
        work.bad_prefix[k + 1] = work.bad_prefix[k] + (std::isfinite(work.column[k]) ? 0 : 1);
      }
      work.minimum.reset(m);
      work.maximum.reset(m);
    }
    std::size_t pushed = 0;
    for (std::size_t i = alignment.covered_begin; i < alignment.covered_end; ++i) {
      const double r = ref.at(i, col);
      if (!std::isfinite(r)) {
        // NaN matches NaN, an infinity the same infinity, at the same time.
        const double c = value_at(cand, col, alignment.at[i]);
        const bool same = std::isnan(r) ? std::isnan(c) : c == r;
        if (!same) tracker.mismatch(i, col, r, c);
        continue;
      }
      const double allowed = tol.absolute + tol.relative * std::abs(r);
      if (!tube) {
        const double c = value_at(cand, col, alignment.at[i]);
        if (!std::isfinite(c)) {
          tracker.mismatch(i, col, r, c);
        } else {
          tracker.record(i, col, r, c, std::abs(c - r), allowed);
        }
        continue;
      }
      // Tube: the candidate curve over [t - dt, t + dt] takes every value between its minimum
      // and maximum there, which lie at the window ends or at samples inside.
      const std::size_t begin = tube->inner_begin[i];
      const std::size_t end = tube->inner_end[i];
      for (; pushed < end; ++pushed) {
        if (!std::isfinite(work.column[pushed])) continue;
        work.minimum.push(pushed, work.column, [](double a, double b) { return a < b; });
        work.maximum.push(pushed, work.column, [](double a, double b) { return a > b; });
      }
      work.minimum.drop_before(begin);
      work.maximum.drop_before(begin);
      const double low_end = value_at(cand, col, tube->low[i]);
      const double high_end = value_at(cand, col, tube->high[i]);
      const std::size_t bad = work.bad_prefix[end] - work.bad_prefix[std::min(begin, end)];
      if (bad > 0 || !std::isfinite(low_end) || !std::isfinite(high_end)) {
        double c = std::isfinite(low_end) ? high_end : low_end;
        for (std::size_t k = begin; std::isfinite(c) && k < end; ++k) c = work.column[k];
        tracker.mismatch(i, col, r, c);  // c: a non-finite value inside the tube
        continue;
      }
      double lowest = std::min(low_end, high_end);
      double highest = std::max(low_end, high_end);
      if (!work.minimum.empty()) lowest = std::min(lowest, work.column[work.minimum.front()]);
      if (!work.maximum.empty()) highest = std::max(highest, work.column[work.maximum.front()]);
      const double closest = std::clamp(r, lowest, highest);
      tracker.record(i, col, r, closest, std::abs(closest - r), allowed);
    }
  }
}

std::string rule_description(const ToleranceRule& rule) {
  return rule.pattern + " (" + rule.origin + ")";
}

void check_status(const TraceFile& trace, const char* role, std::vector<std::string>& problems) {
  const auto& status = trace.attributes.status;
  if (!status) {
    problems.push_back(std::string(role) + " " + trace.file + " has no 'status' attribute");
  } else if (*status != "completed") {
    std::string message = std::string(role) + " " + trace.file + " status is '" + *status + "'";
    const auto& detail = trace.attributes.status_message;
    if (detail && !detail->empty()) message += ": " + *detail;
    problems.push_back(message);
  }
}

}  // namespace

Report compare(const TraceFile& reference, const TraceFile& candidate,
               const ToleranceSet& tolerances, double from) {
  Report report;
  report.from = from;
  report.reference_file = reference.file;
  report.candidate_file = candidate.file;
  const auto& ra = reference.attributes;
  const auto& ca = candidate.attributes;
  report.status = {ra.status, ca.status};
  report.status_message = {ra.status_message, ca.status_message};
  report.software_version = {ra.software_version, ca.software_version};
  report.source_revision = {ra.source_revision, ca.source_revision};
  report.reference_start = reference.time.front();
  report.reference_end = reference.time.back();
  report.candidate_start = candidate.time.front();
  report.candidate_end = candidate.time.back();
  report.reference_samples = reference.time.size();
  report.candidate_samples = candidate.time.size();

  check_status(reference, "reference", report.problems);
  check_status(candidate, "candidate", report.problems);

  if (ra.scenario && ca.scenario) {
    try {
      report.scenario_differences = scenario_differences(*ra.scenario, *ca.scenario);
    } catch (const std::exception& e) {
      report.scenario_notes.push_back(std::string("stored scenarios not compared: ") + e.what());
    }
  } else if (ra.scenario.has_value() != ca.scenario.has_value()) {
    report.scenario_notes.push_back(std::string("only the ") +
                                    (ra.scenario ? "reference" : "candidate") +
                                    " has a 'scenario' attribute");
  }

  const double span = reference.time.back() - reference.time.front();
  const double epsilon = kRelativeTimeEpsilon * std::max(1.0, span);
  const Alignment alignment = align(reference.time, candidate.time, epsilon);
  const std::size_t n = reference.time.size();
  const std::size_t uncovered = n - (alignment.covered_end - alignment.covered_begin);
  if (uncovered > 0) {
    report.problems.push_back(
        "candidate time span [" + seconds(candidate.time.front()) + ", " +
        seconds(candidate.time.back()) + "] s does not cover the reference span [" +
        seconds(reference.time.front()) + ", " + seconds(reference.time.back()) + "] s (" +
        std::to_string(uncovered) + " of " + std::to_string(n) + " reference samples outside)");
  }

  std::map<double, Tube> tubes;  // by time tolerance
  std::vector<char> rule_used(tolerances.rules.size(), 0);
  Workspace work;
  for (const TraceDataset& ref : reference.datasets) {
    DatasetResult result;
    result.path = ref.path;
    result.columns = ref.columns;
    result.samples = ref.rows;
    const auto rule = tolerances.find_rule(ref.path);
    if (rule) {
      rule_used[*rule] = 1;
      result.tolerance = tolerances.rules[*rule].values.applied_to(tolerances.fallback);
      result.tolerance_from = rule_description(tolerances.rules[*rule]);
    } else {
      result.tolerance = tolerances.fallback;
      result.tolerance_from = "default";
    }
    const TraceDataset* cand = candidate.find(ref.path);
    if (!cand) {
      result.problem = "missing from the candidate";
    } else if (cand->columns != ref.columns) {
      result.problem = "column count differs: reference " + std::to_string(ref.columns) +
                       ", candidate " + std::to_string(cand->columns);
    } else {
      work.row_failed.assign(n, 0);
      for (std::size_t i = 0; i < alignment.covered_begin; ++i) work.row_failed[i] = 1;
      for (std::size_t i = alignment.covered_end; i < n; ++i) work.row_failed[i] = 1;
      result.uncovered_samples = uncovered;
      const Tube* tube = nullptr;
      if (result.tolerance.time > 0.0) {
        auto it = tubes.find(result.tolerance.time);
        if (it == tubes.end()) {
          it = tubes
                   .emplace(result.tolerance.time, make_tube(reference.time, candidate.time,
                                                             alignment, result.tolerance.time))
                   .first;
        }
        tube = &it->second;
      }
      compare_values(ref, *cand, reference.time, alignment, tube, result.tolerance, from, work,
                     result);
      for (std::size_t i = 0; i < n; ++i) {
        if (!work.row_failed[i]) continue;
        if (!result.first_failure_time) result.first_failure_time = reference.time[i];
        ++result.failing_samples;
      }
    }
    result.passed = result.problem.empty() && result.failing_samples == 0;
    report.datasets.push_back(std::move(result));
  }

  for (const TraceDataset& cand : candidate.datasets) {
    if (!reference.find(cand.path)) report.candidate_only.push_back(cand.path);
  }
  for (std::size_t k = 0; k < tolerances.rules.size(); ++k) {
    if (!rule_used[k]) {
      report.unused_rules.push_back({tolerances.rules[k].pattern, tolerances.rules[k].origin});
    }
  }
  report.passed = report.problems.empty() && report.failed_datasets() == 0;
  return report;
}

namespace {

std::string column_label(const std::string& name, std::size_t i) {
  std::string label;
  if (name.find("kinematic") != std::string::npos) {
    label = "\u03b8k";
  } else if (name.find("dynamic") != std::string::npos) {
    label = "\u03b8d";
  } else if (name.find("torque") != std::string::npos) {
    label = "\u03c4";
  } else {
    label.append(1, '[').append(std::to_string(i)).append(1, ']');
    return label;
  }
  label.append(std::to_string(i + 1));
  return label;
}

}  // namespace

std::vector<SummaryRow> summary_rows(const TraceFile& reference, const TraceFile& candidate) {
  std::map<std::string, std::pair<const SummaryMetric*, const SummaryMetric*>> names;
  for (const auto& m : reference.summary) names[m.name].first = &m;
  for (const auto& m : candidate.summary) names[m.name].second = &m;
  std::vector<SummaryRow> rows;
  for (const auto& [name, pair] : names) {
    const auto [r, c] = pair;
    const std::size_t width = std::max(r ? r->values.size() : 0, c ? c->values.size() : 0);
    const bool scalar = (!r || r->values.size() == 1) && (!c || c->values.size() == 1);
    for (std::size_t i = 0; i < width; ++i) {
      SummaryRow row;
      row.label = name;
      if (!scalar) row.label.append(1, ' ').append(column_label(name, i));
      row.units = r ? r->units : c->units;
      if (r && i < r->values.size()) row.reference = r->values[i];
      if (c && i < c->values.size()) row.candidate = c->values[i];
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

}  // namespace aic::compare
