#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "aic/compare/compare.hpp"
#include "aic/compare/error.hpp"
#include "aic/compare/report.hpp"
#include "trace_writer.hpp"

namespace aic::compare {
namespace {

using testing::DatasetSpec;
using testing::make_trace;
using testing::TraceSpec;

class CompareTest : public ::testing::Test {
 protected:
  // Writes both specs to HDF5, reads them back and compares them.
  Report run(const TraceSpec& reference, const TraceSpec& candidate,
             const ToleranceSet& tolerances = {}) {
    const auto ref_file = dir_.file("ref-" + std::to_string(count_) + ".h5");
    const auto cand_file = dir_.file("cand-" + std::to_string(count_) + ".h5");
    ++count_;
    testing::write_trace(ref_file, reference);
    testing::write_trace(cand_file, candidate);
    return compare(read_trace(ref_file.string()), read_trace(cand_file.string()), tolerances);
  }

  static const DatasetResult& result_for(const Report& report, const std::string& path) {
    for (const DatasetResult& d : report.datasets) {
      if (d.path == path) return d;
    }
    throw std::invalid_argument("no result for " + path);
  }

  static ToleranceSet only(double atol, double rtol, double dt = 0.0) {
    ToleranceSet set;
    set.fallback = {atol, rtol, dt};
    return set;
  }

  testing::TempDir dir_;
  int count_ = 0;
};

TEST_F(CompareTest, IdenticalFilesPass) {
  const TraceSpec spec = make_trace();
  const Report report = run(spec, spec, only(0.0, 0.0));
  EXPECT_TRUE(report.passed);
  EXPECT_TRUE(report.problems.empty());
  ASSERT_EQ(report.datasets.size(), 3u);
  for (const DatasetResult& d : report.datasets) {
    EXPECT_TRUE(d.passed) << d.path;
    EXPECT_EQ(d.failing_samples, 0u);
    EXPECT_EQ(d.samples, 101u);
    ASSERT_TRUE(d.worst.has_value());
    EXPECT_LE(d.worst->excess, 0.0);
  }
  EXPECT_TRUE(report.scenario_differences.empty());
  EXPECT_TRUE(report.candidate_only.empty());
}

TEST_F(CompareTest, DatasetsAreComparedButTimeAndSummaryAreNot) {
  const TraceSpec reference = make_trace();
  TraceSpec candidate = reference;
  candidate.summary[0].values[0] = 99.0;  // summaries are not traces
  const Report report = run(reference, candidate, only(0.0, 0.0));
  EXPECT_TRUE(report.passed);
  std::vector<std::string> paths;
  for (const DatasetResult& d : report.datasets) paths.push_back(d.path);
  EXPECT_EQ(paths, (std::vector<std::string>{"/error/tracking", "/joint/position", "/lyapunov/V"}));
}

TEST_F(CompareTest, OneSamplePerturbedPastToleranceFailsNamingDatasetColumnAndTime) {
  const TraceSpec reference = make_trace();
  TraceSpec candidate = reference;
  const std::size_t row = 37;
  const double r = candidate.dataset("/joint/position").values[row * 2 + 1];
  candidate.dataset("/joint/position").values[row * 2 + 1] = r + 1e-3;
  const Report report = run(reference, candidate, only(1e-4, 0.0));
  EXPECT_FALSE(report.passed);
  EXPECT_EQ(report.failed_datasets(), 1u);
  const DatasetResult& d = result_for(report, "/joint/position");
  EXPECT_FALSE(d.passed);
  EXPECT_EQ(d.failing_samples, 1u);
  EXPECT_EQ(d.samples, 101u);
  ASSERT_TRUE(d.first_failure_time.has_value());
  EXPECT_DOUBLE_EQ(*d.first_failure_time, reference.time[row]);
  ASSERT_TRUE(d.worst.has_value());
  EXPECT_EQ(d.worst->column, 1u);
  EXPECT_EQ(d.worst->row, row);
  EXPECT_DOUBLE_EQ(d.worst->time, reference.time[row]);
  EXPECT_DOUBLE_EQ(d.worst->reference, r);
  EXPECT_DOUBLE_EQ(d.worst->candidate, r + 1e-3);
  EXPECT_NEAR(d.worst->excess, 1e-3 - 1e-4, 1e-12);
  EXPECT_NEAR(d.max_difference, 1e-3, 1e-12);
  EXPECT_TRUE(result_for(report, "/error/tracking").passed);
  EXPECT_EQ(result_for(report, "/error/tracking").max_difference, 0.0);
  EXPECT_TRUE(result_for(report, "/lyapunov/V").passed);
}

TEST_F(CompareTest, FirstFailureTimeIsTheEarliestAndCountIsPerSample) {
  const TraceSpec reference = make_trace();
  TraceSpec candidate = reference;
  auto& values = candidate.dataset("/joint/position").values;
  values[80 * 2 + 0] += 1.0;  // largest, later
  values[20 * 2 + 1] += 0.1;  // first
  values[20 * 2 + 0] += 0.1;  // same sample, other column: still one failing sample
  const Report report = run(reference, candidate, only(1e-6, 0.0));
  const DatasetResult& d = result_for(report, "/joint/position");
  EXPECT_EQ(d.failing_samples, 2u);
  EXPECT_DOUBLE_EQ(*d.first_failure_time, reference.time[20]);
  EXPECT_EQ(d.worst->row, 80u);
  EXPECT_EQ(d.worst->column, 0u);
}

TEST_F(CompareTest, PerturbationInsideTolerancePasses) {
  const TraceSpec reference = make_trace();
  TraceSpec candidate = reference;
  candidate.dataset("/lyapunov/V").values[7] += 0.5e-4;  // inside atol = 1e-4
  const Report report = run(reference, candidate, only(1e-4, 0.0));
  EXPECT_TRUE(report.passed);
  const DatasetResult& d = result_for(report, "/lyapunov/V");
  EXPECT_TRUE(d.passed);
  EXPECT_EQ(d.failing_samples, 0u);
  EXPECT_EQ(d.worst->row, 7u);  // the closest call, reported with its (negative) excess
  EXPECT_NEAR(d.worst->excess, 0.5e-4 - 1e-4, 1e-12);
}

TEST_F(CompareTest, RelativeToleranceScalesWithTheReferenceValue) {
  const TraceSpec reference = make_trace();
  TraceSpec candidate = reference;
  candidate.dataset("/lyapunov/V").values[0] += 5e-3;    // V = 10: allowed 1e-2
  candidate.dataset("/lyapunov/V").values[100] += 5e-3;  // V = 10 e^-1: allowed 3.7e-3
  const Report report = run(reference, candidate, only(0.0, 1e-3));
  const DatasetResult& d = result_for(report, "/lyapunov/V");
  EXPECT_EQ(d.failing_samples, 1u);
  EXPECT_EQ(d.worst->row, 100u);
}

TEST_F(CompareTest, ShorterCandidateFails) {
  const TraceSpec reference = make_trace(101);
  const TraceSpec candidate = make_trace(81);  // same grid, stops at t = 0.8
  const Report report = run(reference, candidate);
  EXPECT_FALSE(report.passed);
  ASSERT_EQ(report.problems.size(), 1u);
  EXPECT_NE(report.problems[0].find("does not cover the reference span [0, 1] s"),
            std::string::npos)
      << report.problems[0];
  for (const DatasetResult& d : report.datasets) {
    EXPECT_FALSE(d.passed) << d.path;
    EXPECT_EQ(d.uncovered_samples, 20u);
    EXPECT_EQ(d.failing_samples, 20u);
    EXPECT_DOUBLE_EQ(*d.first_failure_time, reference.time[81]);
  }
}

TEST_F(CompareTest, CandidateStartingLateFails) {
  const TraceSpec reference = make_trace(101);
  const TraceSpec candidate = make_trace(91, 0.01, 0.1);
  const Report report = run(reference, candidate, only(1.0, 1.0));
  EXPECT_FALSE(report.passed);
  EXPECT_EQ(result_for(report, "/lyapunov/V").uncovered_samples, 10u);
  EXPECT_DOUBLE_EQ(*result_for(report, "/lyapunov/V").first_failure_time, 0.0);
}

TEST_F(CompareTest, LongerCandidateOnTheSameGridPasses) {
  const TraceSpec reference = make_trace(101);
  const TraceSpec candidate = make_trace(151);
  const Report report = run(reference, candidate, only(0.0, 0.0));
  EXPECT_TRUE(report.passed);
  EXPECT_EQ(report.candidate_samples, 151u);
}

TEST_F(CompareTest, SpanShortByRoundingOnlyIsCovered) {
  const TraceSpec reference = make_trace(101);
  TraceSpec candidate = reference;
  candidate.time.back() -= 1e-13;
  const Report report = run(reference, candidate, only(1e-12, 0.0));
  EXPECT_TRUE(report.passed) << (report.problems.empty() ? "" : report.problems[0]);
}

TEST_F(CompareTest, NaNInTheCandidateFails) {
  const TraceSpec reference = make_trace();
  TraceSpec candidate = reference;
  candidate.dataset("/error/tracking").values[50 * 2] = std::nan("");
  const Report report = run(reference, candidate, only(1.0, 1.0));
  EXPECT_FALSE(report.passed);
  const DatasetResult& d = result_for(report, "/error/tracking");
  EXPECT_EQ(d.nonfinite_mismatches, 1u);
  EXPECT_EQ(d.failing_samples, 1u);
  EXPECT_TRUE(std::isinf(d.worst->excess));
  EXPECT_TRUE(std::isnan(d.worst->candidate));
  EXPECT_DOUBLE_EQ(d.worst->time, reference.time[50]);
}

TEST_F(CompareTest, InfinityInTheCandidateFails) {
  const TraceSpec reference = make_trace();
  TraceSpec candidate = reference;
  candidate.dataset("/lyapunov/V").values[3] = std::numeric_limits<double>::infinity();
  const Report report = run(reference, candidate, only(1e9, 1e9));
  EXPECT_FALSE(report.passed);
  EXPECT_EQ(result_for(report, "/lyapunov/V").nonfinite_mismatches, 1u);
}

TEST_F(CompareTest, NaNInBothAtTheSamePlacePasses) {
  TraceSpec reference = make_trace();
  reference.dataset("/lyapunov/V").values[10] = std::nan("");
  const Report report = run(reference, reference, only(0.0, 0.0));
  EXPECT_TRUE(report.passed);
}

TEST_F(CompareTest, NaNOnlyInTheReferenceFails) {
  TraceSpec reference = make_trace();
  const TraceSpec candidate = reference;
  reference.dataset("/lyapunov/V").values[10] = std::nan("");
  const Report report = run(reference, candidate, only(1.0, 1.0));
  EXPECT_FALSE(report.passed);
  EXPECT_EQ(result_for(report, "/lyapunov/V").nonfinite_mismatches, 1u);
}

TEST_F(CompareTest, MissingDatasetFails) {
  const TraceSpec reference = make_trace();
  TraceSpec candidate = reference;
  candidate.datasets.erase(candidate.datasets.begin());  // /joint/position
  const Report report = run(reference, candidate);
  EXPECT_FALSE(report.passed);
  const DatasetResult& d = result_for(report, "/joint/position");
  EXPECT_FALSE(d.passed);
  EXPECT_EQ(d.problem, "missing from the candidate");
  EXPECT_TRUE(result_for(report, "/lyapunov/V").passed);
}

TEST_F(CompareTest, DatasetOnlyInTheCandidateIsListedButDoesNotFail) {
  const TraceSpec reference = make_trace();
  TraceSpec candidate = reference;
  candidate.datasets.push_back({"/extra/thing", 1, std::vector<double>(101, 1.0), false});
  const Report report = run(reference, candidate);
  EXPECT_TRUE(report.passed);
  EXPECT_EQ(report.candidate_only, std::vector<std::string>{"/extra/thing"});
}

TEST_F(CompareTest, DifferentColumnCountFails) {
  const TraceSpec reference = make_trace();
  TraceSpec candidate = reference;
  auto& d = candidate.dataset("/error/tracking");
  d.columns = 1;
  d.values.resize(101);
  const Report report = run(reference, candidate);
  EXPECT_FALSE(report.passed);
  EXPECT_EQ(result_for(report, "/error/tracking").problem,
            "column count differs: reference 2, candidate 1");
}

TEST_F(CompareTest, VectorAndSingleColumnMatrixAreTheSameShape) {
  const TraceSpec reference = make_trace();
  TraceSpec candidate = reference;
  candidate.dataset("/lyapunov/V").as_matrix = true;
  EXPECT_TRUE(run(reference, candidate, only(0.0, 0.0)).passed);
}

// A linear signal sampled on a grid shifted by half a step is reproduced by interpolation.
TEST_F(CompareTest, ShiftedTimeGridIsInterpolatedLinearly) {
  auto linear = [](std::size_t n, double start, double dt) {
    TraceSpec spec;
    DatasetSpec line{"/task/position", 2, {}, false};
    for (std::size_t i = 0; i < n; ++i) {
      const double t = start + static_cast<double>(i) * dt;
      spec.time.push_back(t);
      line.values.insert(line.values.end(), {2.0 * t - 1.0, -0.5 * t + 3.0});
    }
    spec.datasets = {line};
    return spec;
  };
  const TraceSpec reference = linear(100, 0.005, 0.01);  // 0.005 ... 0.995
  const TraceSpec candidate = linear(101, 0.0, 0.01);    // 0 ... 1
  const Report report = run(reference, candidate, only(1e-12, 0.0));
  EXPECT_TRUE(report.passed);
  EXPECT_LT(std::abs(result_for(report, "/task/position").worst->excess + 1e-12), 1e-12);
  // A non-linear signal on the same grids is not reproduced exactly: interpolation is real.
  TraceSpec curved_ref = reference, curved_cand = candidate;
  for (std::size_t i = 0; i < 100; ++i) {
    curved_ref.datasets[0].values[2 * i] = reference.time[i] * reference.time[i];
  }
  for (std::size_t i = 0; i < 101; ++i) {
    curved_cand.datasets[0].values[2 * i] = candidate.time[i] * candidate.time[i];
  }
  const Report curved = run(curved_ref, curved_cand, only(1e-12, 0.0));
  EXPECT_FALSE(curved.passed);
  // Linear interpolation of t^2 over a step h at mid-step is off by h^2/4.
  EXPECT_NEAR(result_for(curved, "/task/position").worst->excess, 0.01 * 0.01 / 4, 1e-9);
}

TEST_F(CompareTest, FinerCandidateGridIsInterpolatedBetweenItsSamples) {
  const TraceSpec reference = make_trace(100, 0.01, 0.0005);  // mid-way between candidate samples
  const TraceSpec candidate = make_trace(1001, 0.001);
  // Linear interpolation over a step h at mid-step is off by |f''| h^2 / 8: at most 1.25e-7 for
  // sin/cos and 1.25e-6 for V = 10 exp(-t) over 1 ms steps ...
  EXPECT_TRUE(run(reference, candidate, only(1.3e-6, 0.0)).passed);
  // ... and by about that much, so a much tighter tolerance sees it.
  const Report tight = run(reference, candidate, only(1e-9, 0.0));
  EXPECT_FALSE(tight.passed);
  EXPECT_GT(result_for(tight, "/joint/position").worst->excess, 5e-8);
}

// A step (an event) one sample late fails value-only, but passes a tube one step wide.
TEST_F(CompareTest, TimeTubeLetsAStepShiftedByOneSamplePass) {
  auto step = [](std::size_t at) {
    TraceSpec spec;
    DatasetSpec force{"/contact/force", 1, {}, false};
    for (std::size_t i = 0; i < 101; ++i) {
      spec.time.push_back(static_cast<double>(i) * 0.01);
      force.values.push_back(i < at ? 0.0 : 5.0);
    }
    spec.datasets = {force};
    return spec;
  };
  const TraceSpec reference = step(50);
  const TraceSpec candidate = step(51);
  const Report value_only = run(reference, candidate, only(1e-6, 0.0));
  EXPECT_FALSE(value_only.passed);
  EXPECT_EQ(value_only.datasets[0].failing_samples, 1u);
  EXPECT_DOUBLE_EQ(*value_only.datasets[0].first_failure_time, 0.5);
  EXPECT_NEAR(value_only.datasets[0].worst->excess, 5.0 - 1e-6, 1e-12);

  const Report tube = run(reference, candidate, only(1e-6, 0.0, 0.01));
  EXPECT_TRUE(tube.passed);
  EXPECT_EQ(tube.datasets[0].failing_samples, 0u);

  // Two samples late is outside a one-sample tube ...
  const Report late = run(reference, step(52), only(1e-6, 0.0, 0.01));
  EXPECT_FALSE(late.passed);
  EXPECT_EQ(late.datasets[0].failing_samples, 1u);
  // ... and inside a two-sample one, also when the step comes early.
  EXPECT_TRUE(run(reference, step(52), only(1e-6, 0.0, 0.02)).passed);
  EXPECT_TRUE(run(reference, step(48), only(1e-6, 0.0, 0.02)).passed);
}

TEST_F(CompareTest, TimeTubeUsesInterpolatedWindowEnds) {
  // Candidate ramps 0 -> 1 between t = 0.50 and t = 0.51; the reference steps to 1 at t = 0.50.
  // With dt = 0.004 the window around t = 0.50 reaches c(0.504) = 0.4 only.
  TraceSpec reference, candidate;
  DatasetSpec r{"/x/y", 1, {}, false}, c{"/x/y", 1, {}, false};
  for (std::size_t i = 0; i < 101; ++i) {
    const double t = static_cast<double>(i) * 0.01;
    reference.time.push_back(t);
    candidate.time.push_back(t);
    r.values.push_back(i < 50 ? 0.0 : 1.0);
    c.values.push_back(i <= 50 ? 0.0 : 1.0);
  }
  reference.datasets = {r};
  candidate.datasets = {c};
  const Report narrow = run(reference, candidate, only(0.5, 0.0, 0.004));
  EXPECT_FALSE(narrow.passed);
  EXPECT_NEAR(narrow.datasets[0].worst->candidate, 0.4, 1e-9);
  EXPECT_NEAR(narrow.datasets[0].worst->excess, 0.6 - 0.5, 1e-9);
  EXPECT_TRUE(run(reference, candidate, only(0.5, 0.0, 0.006)).passed);  // reaches 0.6
}

TEST_F(CompareTest, TimeTubeFailsWhenTheCandidateHasNaNInsideTheWindow) {
  const TraceSpec reference = make_trace();
  TraceSpec candidate = reference;
  candidate.dataset("/lyapunov/V").values[40] = std::nan("");
  const Report report = run(reference, candidate, only(1.0, 0.0, 0.015));
  const DatasetResult& d = result_for(report, "/lyapunov/V");
  EXPECT_FALSE(d.passed);
  // Rows 39 to 41 hold sample 40 inside their window; the window ends of rows 38 and 42 fall
  // between sample 40 and a neighbour, where the candidate curve is undefined too.
  EXPECT_EQ(d.failing_samples, 5u);
  EXPECT_DOUBLE_EQ(*d.first_failure_time, reference.time[38]);
  EXPECT_TRUE(std::isnan(d.worst->candidate));
}

TEST_F(CompareTest, TimeTubeOnALargeWindowMatchesBruteForce) {
  TraceSpec reference = make_trace(301, 0.01);
  TraceSpec candidate = make_trace(601, 0.005);
  // An oscillating candidate shifted in value: the tube admits a sample when the candidate's
  // min/max over the window brackets r within tolerance.
  auto& values = candidate.dataset("/lyapunov/V").values;
  for (std::size_t k = 0; k < values.size(); ++k) {
    values[k] += 0.3 * std::sin(37.0 * candidate.time[k]);
  }
  const double dt = 0.037, atol = 0.05;
  const Report report = run(reference, candidate, only(atol, 0.0, dt));
  std::size_t expected_failures = 0;
  const auto& r = reference.dataset("/lyapunov/V").values;
  for (std::size_t i = 0; i < r.size(); ++i) {
    const double t = reference.time[i];
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    auto consider = [&](double s) {  // the candidate's interpolated value at time s
      const double x = s / 0.005;
      const auto k = std::min<std::size_t>(static_cast<std::size_t>(x), values.size() - 2);
      const double w = x - static_cast<double>(k);
      const double v = values[k] + w * (values[k + 1] - values[k]);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    };
    consider(std::max(t - dt, 0.0));
    consider(std::min(t + dt, 3.0));
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (candidate.time[k] > t - dt && candidate.time[k] < t + dt) {
        lo = std::min(lo, values[k]);
        hi = std::max(hi, values[k]);
      }
    }
    const double distance = std::max({0.0, lo - r[i], r[i] - hi});
    if (distance > atol) ++expected_failures;
  }
  EXPECT_GT(expected_failures, 0u);
  EXPECT_LT(expected_failures, r.size());
  EXPECT_EQ(result_for(report, "/lyapunov/V").failing_samples, expected_failures);
}

TEST_F(CompareTest, DivergedCandidateFails) {
  const TraceSpec reference = make_trace();
  TraceSpec candidate = reference;
  candidate.status = "diverged";
  candidate.status_message = "state not finite at t = 0.5 s";
  const Report report = run(reference, candidate);
  EXPECT_FALSE(report.passed);
  EXPECT_EQ(report.failed_datasets(), 0u);
  ASSERT_EQ(report.problems.size(), 1u);
  EXPECT_NE(report.problems[0].find("status is 'diverged': state not finite at t = 0.5 s"),
            std::string::npos)
      << report.problems[0];
}

TEST_F(CompareTest, ReferenceThatDidNotCompleteFails) {
  TraceSpec reference = make_trace();
  const TraceSpec candidate = reference;
  reference.status = "interrupted";
  const Report report = run(reference, candidate);
  EXPECT_FALSE(report.passed);
  ASSERT_EQ(report.problems.size(), 1u);
  EXPECT_EQ(report.problems[0].rfind("reference ", 0), 0u);
}

TEST_F(CompareTest, MissingStatusFails) {
  const TraceSpec reference = make_trace();
  TraceSpec candidate = reference;
  candidate.status.reset();
  const Report report = run(reference, candidate);
  EXPECT_FALSE(report.passed);
  ASSERT_EQ(report.problems.size(), 1u);
  EXPECT_NE(report.problems[0].find("has no 'status' attribute"), std::string::npos);
}

TEST_F(CompareTest, ToleranceRulesArePickedByGlobFirstMatchWins) {
  const TraceSpec reference = make_trace();
  TraceSpec candidate = reference;
  for (double& v : candidate.dataset("/error/tracking").values) v += 0.01;
  for (double& v : candidate.dataset("/joint/position").values) v += 0.01;
  ToleranceSet set;
  set.fallback = {1e-9, 0.0, 0.0};
  set.rules = {{"/error/tracking", {0.02, std::nullopt, std::nullopt}, "first"},
               {"/error/*", {1e-9, std::nullopt, std::nullopt}, "second"},
               {"/lyapunov/*", {1.0, std::nullopt, std::nullopt}, "third"},
               {"/nothing/*", {1.0, std::nullopt, std::nullopt}, "fourth"}};
  const Report report = run(reference, candidate, set);
  EXPECT_TRUE(result_for(report, "/error/tracking").passed);  // the first rule, not the second
  EXPECT_EQ(result_for(report, "/error/tracking").tolerance_from, "/error/tracking (first)");
  EXPECT_FALSE(result_for(report, "/joint/position").passed);  // default
  EXPECT_EQ(result_for(report, "/joint/position").tolerance_from, "default");
  EXPECT_DOUBLE_EQ(result_for(report, "/lyapunov/V").tolerance.absolute, 1.0);
  ASSERT_EQ(report.unused_rules.size(), 2u);
  EXPECT_EQ(report.unused_rules[0].pattern, "/error/*");
  EXPECT_EQ(report.unused_rules[1].pattern, "/nothing/*");
}

TEST_F(CompareTest, DifferingScenarioKeysAndVersionsAreReported) {
  TraceSpec reference = make_trace();
  TraceSpec candidate = reference;
  reference.scenario =
      "arm:\n  kinematic_parameters: [0.45, 0.45]\n  model: planar2r\n"
      "simulation:\n  duration: 20\n  time_step: 1.0e-4\n";
  candidate.scenario =
      "arm:\n  kinematic_parameters: [0.45, 0.5]\n  model: planar2r\n"
      "simulation:\n  duration: 20.0\n  time_step: 0.0001\noutput:\n  decimation: 10\n";
  candidate.source_revision = "def456";
  const Report report = run(reference, candidate);
  EXPECT_TRUE(report.passed);  // informational only
  ASSERT_EQ(report.scenario_differences.size(), 2u);
  EXPECT_EQ(report.scenario_differences[0].key, "arm.kinematic_parameters");
  EXPECT_EQ(report.scenario_differences[0].reference, "[0.45, 0.45]");
  EXPECT_EQ(report.scenario_differences[0].candidate, "[0.45, 0.5]");
  EXPECT_EQ(report.scenario_differences[1].key, "output.decimation");
  EXPECT_FALSE(report.scenario_differences[1].reference.has_value());
  EXPECT_EQ(report.scenario_differences[1].candidate, "10");
  EXPECT_TRUE(report.source_revision.differs());
  EXPECT_FALSE(report.software_version.differs());
}

TEST(ScenarioDifferences, NestedSequencesOfMappingsAreIndexed) {
  const auto diff = scenario_differences("a:\n  - {x: 1, y: 2}\n  - {x: 3}\n",
                                         "a:\n  - {x: 1, y: 5}\n  - {x: 3}\n");
  ASSERT_EQ(diff.size(), 1u);
  EXPECT_EQ(diff[0].key, "a[0].y");
  EXPECT_EQ(diff[0].reference, "2");
  EXPECT_EQ(diff[0].candidate, "5");
}

TEST(ScenarioDifferences, InvalidYamlIsAnError) {
  EXPECT_THROW((void)scenario_differences("a: [1\n", "a: 1\n"), Error);
}

TEST_F(CompareTest, TextReportShowsTheFailingDatasetTimeAndVerdict) {
  const TraceSpec reference = make_trace();
  TraceSpec candidate = reference;
  candidate.dataset("/lyapunov/V").values[25] += 1.0;
  const Report report = run(reference, candidate, only(1e-3, 0.0));
  std::ostringstream text;
  write_text(text, report);
  const std::string out = text.str();
  EXPECT_NE(out.find("/lyapunov/V"), std::string::npos);
  EXPECT_NE(out.find("FAIL    1/101"), std::string::npos) << out;
  EXPECT_NE(out.find("0.25"), std::string::npos) << out;
  EXPECT_NE(out.find("\nFAIL: 1 of 3 datasets outside tolerance\n"), std::string::npos) << out;
}

TEST_F(CompareTest, JsonReportHoldsTheNumbersAndWritesNaNAsAString) {
  const TraceSpec reference = make_trace();
  TraceSpec candidate = reference;
  candidate.dataset("/lyapunov/V").values[25] = std::nan("");
  const Report report = run(reference, candidate);
  std::ostringstream json;
  write_json(json, report);
  const std::string out = json.str();
  EXPECT_NE(out.find("\"passed\": false"), std::string::npos);
  EXPECT_NE(out.find("\"path\": \"/lyapunov/V\", \"passed\": false"), std::string::npos) << out;
  EXPECT_NE(out.find("\"candidate\": \"NaN\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"excess\": \"Infinity\""), std::string::npos) << out;
  EXPECT_EQ(out.find("nan"), std::string::npos) << out;
}

}  // namespace
}  // namespace aic::compare
