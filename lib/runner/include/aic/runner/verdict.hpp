#pragma once
// A run's verdict: its /summary metrics judged against the criteria of the scenario's verdict
// section (io::Verdict). Each criterion bounds one metric from above (max_…) or below (min_…);
// a value on its bound passes, a NaN (the metric could not be computed) fails. The run passes
// when it completed and passes every criterion; with no criteria it has no verdict.

#include <string>
#include <vector>

#include "aic/io/scenario.hpp"
#include "aic/simulation/run.hpp"
#include "aic/simulation/trace_format.hpp"

namespace aic::runner {

struct CriterionResult {
  std::string name;     // the verdict section's key, e.g. "max_saturation_fraction"
  std::string metric;   // the /summary metric it bounds, e.g. "saturation_fraction"
  bool at_most = true;  // true: metric ≤ bound; false: metric ≥ bound
  double bound = 0.0;
  double value = 0.0;  // the metric's value (NaN when the summary lacks it)
  bool pass = false;
};

struct VerdictResult {
  std::vector<CriterionResult> criteria;  // in the schema's order; empty: no criteria
  bool completed = false;                 // the run's status was completed
  bool judged() const { return !criteria.empty(); }
  bool pass() const;  // judged, completed and every criterion passed
};

// The criteria of `verdict` judged on the run's summary and status.
VerdictResult judge(const io::Verdict& verdict, const simulation::RunResult& result);

// "pass", "fail" or "no criteria".
std::string to_string(const VerdictResult& verdict);

// The /summary datasets of the verdict (none without criteria): `verdict_pass` (1 pass, 0 fail),
// `verdict_<criterion>` for each criterion (1 pass, 0 fail), their descriptions stating the bound.
std::vector<simulation::Metric> verdict_metrics(const VerdictResult& verdict);

// One line for the terminal, e.g. "verdict: fail (saturation_fraction 0.42 > 0.05: fail; ...)".
std::string format_verdict(const VerdictResult& verdict);

}  // namespace aic::runner
