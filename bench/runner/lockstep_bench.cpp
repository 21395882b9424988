// Points of the physical Test 1 Monte Carlo (configs/sweeps/test1_physical_monte_carlo.yaml's
// draws: link masses ±10 %, lengths ±5 %), summary only, 20 s each, in memory: one at a time
// through runner::run against a lockstep group through runner::run_lockstep, on one core, with
// the lanes this processor has (runner::lockstep_instruction_set(); AIC_LOCKSTEP_ISA=sse2|avx2
// to compare). The counter points_per_second compares them per point:
//   build/bench/runner/bench_lockstep --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "aic/io/scenario.hpp"
#include "aic/runner/runner.hpp"

namespace {

std::vector<aic::io::Scenario> draws(int count) {
  const std::string base = std::string(AIC_SOURCE_DIR) + "/configs/paper/test1_physical_arm.yaml";
  std::mt19937_64 random(21);
  std::uniform_real_distribution<double> m1(21.512, 26.292), m2(3.492, 4.268), l(0.4275, 0.4725);
  std::vector<aic::io::Scenario> out;
  for (int i = 0; i < count; ++i) {
    auto s =
        aic::io::load_scenario(base, {"output.content=summary",
                                      "arm.physical.link_masses=[" + std::to_string(m1(random)) +
                                          ", " + std::to_string(m2(random)) + "]",
                                      "arm.physical.link_lengths=[" + std::to_string(l(random)) +
                                          ", " + std::to_string(l(random)) + "]"});
    out.push_back(std::move(s));
  }
  return out;
}

void BM_MonteCarloPointsAlone(benchmark::State& state) {
  const auto points = draws(aic::runner::lockstep_lanes());
  std::size_t i = 0;
  aic::runner::RunRequest request;
  request.keep_traces = false;
  for (auto _ : state) {
    const auto out = aic::runner::run(points[i++ % points.size()], request);
    benchmark::DoNotOptimize(out.result.summary.data());
  }
  state.counters["points_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MonteCarloPointsAlone)->Unit(benchmark::kMillisecond);

void BM_MonteCarloPointsInLockstep(benchmark::State& state) {
  const auto points = draws(aic::runner::lockstep_lanes());
  aic::runner::RunRequest request;
  request.keep_traces = false;
  const std::vector<aic::runner::RunRequest> requests(points.size(), request);
  for (auto _ : state) {
    const auto out = aic::runner::run_lockstep(points, requests);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["points_per_second"] = benchmark::Counter(
      static_cast<double>(state.iterations() * points.size()), benchmark::Counter::kIsRate);
  state.SetLabel(aic::runner::lockstep_instruction_set() + ", " + std::to_string(points.size()) +
                 " lanes");
}
BENCHMARK(BM_MonteCarloPointsInLockstep)->Unit(benchmark::kMillisecond);

}  // namespace
