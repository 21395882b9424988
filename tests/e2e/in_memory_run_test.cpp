// runner::run in memory against the trace file of the same run: every shipped paper and digital
// scenario gives, bit for bit, the datasets and the summary that run_scenario (aic-sim) writes;
// write_trace of the in-memory run writes that file again; a run allocates nothing per step.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "../core/allocation_counter.hpp"
#include "aic/io/scenario.hpp"
#include "aic/io/trace.hpp"
#include "aic/runner/runner.hpp"

namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / ("aic_in_memory_" + std::to_string(getpid()));
  fs::create_directories(folder);
  return folder / name;
}

std::vector<fs::path> shipped_configs() {
  std::vector<fs::path> files;
  for (const char* folder : {"configs/paper", "configs/digital"})
    for (const auto& entry : fs::directory_iterator(fs::path(AIC_SOURCE_DIR) / folder))
      if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Every channel and summary metric (but the two of the wall clock) of `out` against the file
// `trace`, bit for bit, with the shapes, units and descriptions of the datasets.
void expect_file_holds(const aic::runner::RunOutput& out, const fs::path& trace,
                       const std::string& what) {
  const aic::io::TraceFile file(trace);
  ASSERT_FALSE(out.traces.channels.empty()) << what;
  ASSERT_EQ(out.traces.values.size(), out.traces.channels.size()) << what;
  for (std::size_t c = 0; c < out.traces.channels.size(); ++c) {
    const auto& channel = out.traces.channels[c];
    const aic::io::DatasetData data = file.read(channel.path);
    const std::vector<std::size_t> shape =
        channel.vector_valued ? std::vector<std::size_t>{out.traces.rows, channel.columns}
                              : std::vector<std::size_t>{out.traces.rows};
    EXPECT_EQ(data.shape, shape) << what << " " << channel.path;
    EXPECT_EQ(data.units, channel.units) << what << " " << channel.path;
    EXPECT_EQ(data.description, channel.description) << what << " " << channel.path;
    EXPECT_TRUE(same_bits(data.values, out.traces.values[c])) << what << " " << channel.path;
  }
  for (const auto& metric : out.result.summary) {
    if (metric.name == "wall_time" || metric.name == "steps_per_second") continue;  // the clock's
    const aic::io::DatasetData data = file.read("/summary/" + metric.name);
    EXPECT_TRUE(same_bits(data.values, metric.values)) << what << " /summary/" << metric.name;
  }
  EXPECT_EQ(file.attribute("status"), aic::simulation::to_string(out.result.status)) << what;
  EXPECT_EQ(file.attribute("status_message"), out.result.message) << what;
}

aic::runner::RunOutput in_memory(const aic::io::Scenario& scenario) {
  aic::runner::RunRequest request;  // no file
  return aic::runner::run(scenario, request);
}

TEST(InMemoryRun, EveryShippedPaperAndDigitalScenarioEqualsItsTraceFileBitForBit) {
  const auto configs = shipped_configs();
  ASSERT_GE(configs.size(), 10u);
  std::size_t completed = 0;
  for (const auto& config : configs) {
    const std::string what = config.filename().string();
    // Short runs, every step logged: the first 0.15 s of each (the digital ones sample at 1 kHz).
    const auto scenario = aic::io::load_scenario(config, {"simulation.duration=0.15"});
    const aic::runner::RunOutput out = in_memory(scenario);
    EXPECT_TRUE(out.output.empty()) << what;
    EXPECT_EQ(out.traces.rows, out.traces["/time"].size()) << what;
    // Every step logged and the last state (a diverging run, test2_bilateral_ring, fewer).
    const auto rows = static_cast<std::size_t>(
        std::llround(0.15 / scenario.simulation.time_step) / scenario.output.decimation + 1);
    if (out.result.status == aic::simulation::RunStatus::kCompleted) {
      ++completed;
      EXPECT_EQ(out.traces.rows, rows) << what;
    } else {
      EXPECT_LT(out.traces.rows, rows) << what;
    }
    const fs::path trace = scratch(config.stem().string() + ".h5");
    const aic::runner::RunReport report = aic::runner::run_scenario(scenario, trace, nullptr, {});
    ASSERT_EQ(report.output, trace);
    expect_file_holds(out, trace, what);
    EXPECT_EQ(aic::io::TraceFile(trace).attribute("scenario"), aic::io::to_yaml(scenario)) << what;

    // The in-memory run written afterwards is the same file (but for created_utc).
    const fs::path again = scratch(config.stem().string() + "_written.h5");
    EXPECT_EQ(aic::runner::write_trace(out, again), again);
    expect_file_holds(out, again, what + " (write_trace)");
    const aic::io::TraceFile a(trace), b(again);
    EXPECT_EQ(a.datasets(), b.datasets()) << what;
    auto strings = [](const aic::io::TraceFile& f) {
      auto s = f.string_attributes();
      s.erase("created_utc");
      return s;
    };
    EXPECT_EQ(strings(a), strings(b)) << what;
    EXPECT_EQ(a.integer_attributes(), b.integer_attributes()) << what;
    EXPECT_EQ(b.attribute("created_utc"), out.created_utc) << what;
  }
  EXPECT_EQ(completed, configs.size() - 1);  // all but the bilateral ring, which diverges
}

TEST(InMemoryRun, AFileAndTheArraysTogetherHoldTheSameAndASummaryRunKeepsNoChannels) {
  const auto scenario =
      aic::io::load_scenario(fs::path(AIC_SOURCE_DIR) / "configs/digital/test1_1khz.yaml",
                             {"simulation.duration=0.1", "output.decimation=7"});
  aic::runner::RunRequest both;
  both.output = scratch("both.h5");
  const aic::runner::RunOutput out = aic::runner::run(scenario, both);
  EXPECT_EQ(out.output, *both.output);
  EXPECT_EQ(out.traces.rows, 1000u / 7u + 2u);  // every 7th step and the last one
  expect_file_holds(out, *both.output, "both");
  EXPECT_EQ(out.traces.index("/sensor/contact_force"), out.traces.channels.size() - 1);
  EXPECT_THROW(static_cast<void>(out.traces.index("/no/such")), std::out_of_range);

  auto summary_only = scenario;
  summary_only.output.content = aic::io::OutputContent::summary;
  const aic::runner::RunOutput s = in_memory(summary_only);
  EXPECT_TRUE(s.traces.channels.empty());
  EXPECT_EQ(s.traces.rows, 0u);
  EXPECT_FALSE(s.result.summary.empty());
  const fs::path written = aic::runner::write_trace(s, scratch("summary.h5"));
  EXPECT_TRUE(aic::io::TraceFile(written).has_dataset("/summary/rms_impedance_error"));
  EXPECT_FALSE(aic::io::TraceFile(written).has_dataset("/time"));

  aic::runner::RunRequest none;
  none.keep_traces = false;
  const aic::runner::RunOutput bare = aic::runner::run(scenario, none);
  EXPECT_TRUE(bare.traces.channels.empty());
  EXPECT_EQ(bare.result.summary.size(), out.result.summary.size());
  EXPECT_THROW(static_cast<void>(aic::runner::write_trace(bare, scratch("bare.h5"))),
               aic::io::IoError);
  EXPECT_FALSE(fs::exists(scratch("bare.h5")));
}

TEST(InMemoryRun, AnInvalidScenarioIsAConfigErrorBeforeAnyFileExists) {
  auto scenario = aic::io::load_scenario(
      fs::path(AIC_SOURCE_DIR) / "configs/paper/test1_unconstrained.yaml", {});
  scenario.controller.impedance.inertia = {-2.0, 1.0};
  aic::runner::RunRequest request;
  request.output = scratch("never.h5");
  try {
    static_cast<void>(aic::runner::run(scenario, request));
    ADD_FAILURE() << "M_d = -2 ran";
  } catch (const aic::io::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.impedance.inertia"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(*request.output));
}

// The arrays hold the most rows the run can log from the start: a run twice as long allocates
// as often (nothing per step or per row).
TEST(InMemoryRun, ARunTwiceAsLongAllocatesNoMoreTimes) {
  const fs::path config = fs::path(AIC_SOURCE_DIR) / "configs/digital/test1_1khz.yaml";
  auto allocations_of = [&](const char* duration) {
    const auto scenario =
        aic::io::load_scenario(config, {std::string("simulation.duration=") + duration});
    aic::runner::RunRequest request;
    const long before = aic_test::allocations();
    const aic::runner::RunOutput out = aic::runner::run(scenario, request);
    const long count = aic_test::allocations() - before;
    EXPECT_EQ(out.result.status, aic::simulation::RunStatus::kCompleted);
    return count;
  };
  const long short_run = allocations_of("0.1"), long_run = allocations_of("0.2");
  EXPECT_GT(short_run, 0);
  EXPECT_EQ(long_run, short_run);
}

}  // namespace
