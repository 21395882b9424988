#include "aic/runner/verdict.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

namespace aic::runner {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string relation(const CriterionResult& c) {
  if (c.at_most) return c.pass ? " ≤ " : " > ";
  return c.pass ? " ≥ " : " < ";
}

}  // namespace

bool VerdictResult::pass() const {
  if (!judged() || !completed) return false;
  for (const auto& c : criteria)
    if (!c.pass) return false;
  return true;
}

VerdictResult judge(const io::Verdict& verdict, const simulation::RunResult& result) {
  VerdictResult out;
  out.completed = result.status == simulation::RunStatus::kCompleted;
  auto metric = [&result](const std::string& name) {
    for (const auto& m : result.summary)
      if (m.name == name && m.values.size() == 1) return m.values[0];
    return std::numeric_limits<double>::quiet_NaN();
  };
  auto add = [&](const char* name, const char* metric_name, bool at_most,
                 const std::optional<double>& bound) {
    if (!bound) return;
    CriterionResult c{name, metric_name, at_most, *bound, metric(metric_name), false};
    c.pass = at_most ? c.value <= c.bound : c.value >= c.bound;  // false for a NaN
    out.criteria.push_back(std::move(c));
  };
  add("max_rms_tracking_error_last_quarter", "rms_tracking_error_last_quarter", true,
      verdict.max_rms_tracking_error_last_quarter);
  add("max_rms_impedance_error_last_quarter", "rms_impedance_error_last_quarter", true,
      verdict.max_rms_impedance_error_last_quarter);
  add("max_saturation_fraction", "saturation_fraction", true, verdict.max_saturation_fraction);
  add("min_contact_fraction", "contact_fraction", false, verdict.min_contact_fraction);
  return out;
}

std::string to_string(const VerdictResult& verdict) {
  if (!verdict.judged()) return "no criteria";
  return verdict.pass() ? "pass" : "fail";
}

std::vector<simulation::Metric> verdict_metrics(const VerdictResult& verdict) {
  std::vector<simulation::Metric> out;
  if (!verdict.judged()) return out;
  out.push_back({"verdict_pass",
                 {verdict.pass() ? 1.0 : 0.0},
                 true,
                 "1",
                 "1: the run completed and passed every verdict_* criterion, 0: it did not"});
  for (const auto& c : verdict.criteria) {
    out.push_back({"verdict_" + c.name,
                   {c.pass ? 1.0 : 0.0},
                   true,
                   "1",
                   "1: " + c.metric + (c.at_most ? " <= " : " >= ") + number(c.bound) +
                       " (pass), 0: not (fail)"});
  }
  return out;
}

std::string format_verdict(const VerdictResult& verdict) {
  std::string s = "verdict: " + to_string(verdict);
  if (!verdict.judged()) return s + "\n";
  s += " (";
  if (!verdict.completed) s += "the run did not complete; ";
  for (std::size_t i = 0; i < verdict.criteria.size(); ++i) {
    const auto& c = verdict.criteria[i];
    s += (i ? "; " : "") + c.metric + " " + number(c.value) + relation(c) + number(c.bound) + ": " +
         (c.pass ? "pass" : "fail");
  }
  return s + ")\n";
}

}  // namespace aic::runner
