// The verdict of a run: each criterion at its edge (a metric just inside, on and just outside its
// bound), NaN and an unfinished run failing, no criteria giving no verdict; the loader's checks of
// the verdict section; and the verdict through aic-sim (its summary, the trace) and aic-batch
// (result.json).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "aic/io/scenario.hpp"
#include "aic/io/trace.hpp"
#include "aic/runner/verdict.hpp"
#include "e2e_support.hpp"

namespace {

using namespace e2e;
using aic::runner::judge;

aic::simulation::RunResult result_with(
    const std::string& metric, double value,
    aic::simulation::RunStatus status = aic::simulation::RunStatus::kCompleted) {
  aic::simulation::RunResult r;
  r.status = status;
  r.summary.push_back({metric, {value}, true, "1", ""});
  return r;
}

// Each criterion with a bound of 0.25: the value one ulp inside, on, and one ulp outside it.
TEST(Verdict, EveryCriterionPassesInsideAndOnItsBoundAndFailsJustOutside) {
  const double bound = 0.25;
  const double below = std::nextafter(bound, 0.0), above = std::nextafter(bound, 1.0);
  struct Case {
    std::optional<double> aic::io::Verdict::*key;
    const char* metric;
    bool at_most;
  };
  using V = aic::io::Verdict;
  for (const Case c :
       {Case{&V::max_rms_tracking_error_last_quarter, "rms_tracking_error_last_quarter", true},
        Case{&V::max_rms_impedance_error_last_quarter, "rms_impedance_error_last_quarter", true},
        Case{&V::max_saturation_fraction, "saturation_fraction", true},
        Case{&V::min_contact_fraction, "contact_fraction", false}}) {
    V v;
    v.*c.key = bound;
    for (const double value : {below, bound, above}) {
      const auto verdict = judge(v, result_with(c.metric, value));
      ASSERT_EQ(verdict.criteria.size(), 1u) << c.metric;
      EXPECT_EQ(verdict.criteria[0].metric, c.metric);
      EXPECT_EQ(verdict.criteria[0].value, value);
      const bool expected = value == bound || (c.at_most ? value < bound : value > bound);
      EXPECT_EQ(verdict.criteria[0].pass, expected) << c.metric << " = " << value;
      EXPECT_EQ(verdict.pass(), expected) << c.metric << " = " << value;
      EXPECT_EQ(aic::runner::to_string(verdict), expected ? "pass" : "fail");
    }
  }
}

TEST(Verdict, NanOrAMissingMetricFails) {
  aic::io::Verdict v;
  v.max_saturation_fraction = 1.0;
  const auto nan_metric =
      judge(v, result_with("saturation_fraction", std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(nan_metric.criteria.at(0).pass);
  EXPECT_FALSE(nan_metric.pass());
  const auto missing = judge(v, result_with("contact_fraction", 0.0));
  EXPECT_TRUE(std::isnan(missing.criteria.at(0).value));
  EXPECT_FALSE(missing.pass());
}

// A run that did not complete fails its verdict even when every metric is within its bound.
TEST(Verdict, AnUnfinishedRunFailsWhateverItsMetrics) {
  aic::io::Verdict v;
  v.max_saturation_fraction = 0.5;
  const auto verdict =
      judge(v, result_with("saturation_fraction", 0.1, aic::simulation::RunStatus::kDiverged));
  EXPECT_TRUE(verdict.criteria.at(0).pass);
  EXPECT_FALSE(verdict.pass());
  EXPECT_EQ(aic::runner::to_string(verdict), "fail");
  EXPECT_NE(aic::runner::format_verdict(verdict).find("did not complete"), std::string::npos);
}

TEST(Verdict, NoCriteriaIsNoVerdictNeverAPass) {
  const auto verdict = judge(aic::io::Verdict{}, result_with("saturation_fraction", 0.0));
  EXPECT_FALSE(verdict.judged());
  EXPECT_FALSE(verdict.pass());
  EXPECT_EQ(aic::runner::to_string(verdict), "no criteria");
  EXPECT_TRUE(aic::runner::verdict_metrics(verdict).empty());
  EXPECT_EQ(aic::runner::format_verdict(verdict), "verdict: no criteria\n");
}

// The loader: a fraction within [0, 1] (just outside is an error), a misspelt key, and a contact
// criterion only where there is a surface.
TEST(Verdict, TheLoaderChecksTheSection) {
  const std::string test1 = config("configs/paper/test1_unconstrained.yaml");
  const std::string test2 = config("configs/paper/test2_ring_contact.yaml");
  for (const char* edge : {"0", "1"}) {
    EXPECT_EQ(
        aic::io::load_scenario(test1, {std::string("verdict.max_saturation_fraction=") + edge})
            .verdict.max_saturation_fraction,
        std::stod(edge));
  }
  for (const char* outside : {"-1e-9", "1.000000001"}) {
    try {
      aic::io::load_scenario(test1, {std::string("verdict.max_saturation_fraction=") + outside});
      ADD_FAILURE() << outside << " accepted";
    } catch (const aic::io::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("verdict.max_saturation_fraction: must be from 0 to 1"),
                std::string::npos)
          << e.what();
    }
  }
  try {
    aic::io::load_scenario(test1, {"verdict.max_saturaton_fraction=0.1"});
    ADD_FAILURE() << "a misspelt key accepted";
  } catch (const aic::io::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'max_saturation_fraction'"),
              std::string::npos)
        << e.what();
  }
  try {
    aic::io::load_scenario(test1, {"verdict.min_contact_fraction=0.5"});
    ADD_FAILURE() << "a contact criterion in free space accepted";
  } catch (const aic::io::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "verdict.min_contact_fraction: not allowed with environment.type free"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(aic::io::load_scenario(test2, {"verdict.min_contact_fraction=0.5"})
                .verdict.min_contact_fraction,
            0.5);
  // The same rule for a scenario in memory (validate, as the runner applies it).
  aic::io::Scenario s = aic::io::load_scenario(test1);
  s.verdict.min_contact_fraction = 0.5;
  const auto problems = aic::io::validate(s);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].key, "verdict.min_contact_fraction");
}

// aic-sim: Test 1 (4 s) judged against a bound just above and just below its saturation
// fraction: the verdict in the printed summary, in the trace's attribute and /summary.
TEST(Verdict, AicSimPrintsAndWritesThePassAndTheFailOfEachCriterion) {
  const auto dir = temp_dir("verdict-sim");
  const std::string test1 = config("configs/paper/test1_unconstrained.yaml");
  const auto none = run({test1, "-o", (dir / "none.h5").string(), "--set", "simulation.duration=1",
                         "--set", "verdict={}", "--set", "output.content=summary"},
                        dir);
  ASSERT_EQ(none.exit_code, 0) << none.err;
  EXPECT_NE(none.out.find("verdict: no criteria\n"), std::string::npos) << none.out;
  const aic::io::TraceFile none_trace(dir / "none.h5");
  EXPECT_EQ(none_trace.attribute("verdict"), "no criteria");
  EXPECT_FALSE(none_trace.has_dataset("/summary/verdict_pass"));

  const auto base = run({test1, "-o", (dir / "base.h5").string(), "--set", "simulation.duration=1",
                         "--set", "output.content=summary"},
                        dir);
  ASSERT_EQ(base.exit_code, 0) << base.err;
  const double saturation = summary(aic::io::TraceFile(dir / "base.h5"), "saturation_fraction");
  ASSERT_GT(saturation, 0.0);
  for (const bool passes : {true, false}) {
    const double bound = passes ? saturation : std::nextafter(saturation, 0.0);
    char text[64];
    std::snprintf(text, sizeof text, "%.17g", bound);
    const fs::path out = dir / (passes ? "pass.h5" : "fail.h5");
    const auto r = run(
        {test1, "-o", out.string(), "--set", "simulation.duration=1", "--set",
         "output.content=summary", "--set", std::string("verdict.max_saturation_fraction=") + text},
        dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;  // a failing verdict is not a failed run
    EXPECT_NE(r.out.find(passes ? "verdict: pass (" : "verdict: fail ("), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find(passes ? "saturation_fraction" : "> "), std::string::npos) << r.out;
    const aic::io::TraceFile trace(out);
    EXPECT_EQ(trace.attribute("verdict"), passes ? "pass" : "fail");
    EXPECT_EQ(summary(trace, "verdict_pass"), passes ? 1.0 : 0.0);
    // The paper config's own criterion on x̃ passes in both.
    EXPECT_EQ(summary(trace, "verdict_max_rms_tracking_error_last_quarter"), 1.0);
    EXPECT_EQ(summary(trace, "verdict_max_saturation_fraction"), passes ? 1.0 : 0.0);
  }
}

// aic-batch: result.json holds the verdict and every criterion beside the status.
TEST(Verdict, AicBatchWritesTheVerdictIntoResultJson) {
  const auto dir = temp_dir("verdict-batch");
  const fs::path points = dir / "points.tsv";
  {
    std::ofstream out(points);
    const std::string base = config("configs/paper/test1_unconstrained.yaml");
    out << (dir / "fail").string() << "\thash-fail\t" << base
        << "\tsimulation.duration=1\toutput.content=summary\tverdict.max_saturation_fraction=0\n";
    out << (dir / "none").string() << "\thash-none\t" << base
        << "\tsimulation.duration=1\toutput.content=summary\tverdict={}\n";
  }
  const auto r = run_shell(quote(AIC_BATCH), {points.string(), "-j", "1"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string fail = slurp(dir / "fail" / "result.json");
  EXPECT_NE(fail.find("\"status\": \"completed\""), std::string::npos) << fail;
  EXPECT_NE(fail.find("\"verdict\": \"fail\""), std::string::npos) << fail;
  EXPECT_NE(fail.find("\"max_saturation_fraction\": {\"metric\": \"saturation_fraction\", "
                      "\"relation\": \"<=\", \"bound\": 0.0, \"value\": "),
            std::string::npos)
      << fail;
  EXPECT_NE(fail.find("\"pass\": false}"), std::string::npos) << fail;
  EXPECT_NE(fail.find("\"verdict_pass\": 0.0"), std::string::npos) << fail;
  const std::string none = slurp(dir / "none" / "result.json");
  EXPECT_NE(none.find("\"verdict\": \"no criteria\",\n \"criteria\": {}"), std::string::npos)
      << none;
}

}  // namespace
