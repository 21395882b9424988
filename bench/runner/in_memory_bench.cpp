// runner::run of the paper's Test 1 (20 s, 200 000 RK4 steps) in memory, every step's row kept:
// the in-process C++ run that aic.run (the Python module) is measured against
// (bench/python/run_test1.py, docs/python.md):
//   build/bench/runner/bench_run_in_memory --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <string>

#include "aic/io/scenario.hpp"
#include "aic/runner/runner.hpp"

namespace {

void BM_RunInMemoryTest1(benchmark::State& state) {
  const auto scenario = aic::io::load_scenario(
      std::string(AIC_SOURCE_DIR) + "/configs/paper/test1_unconstrained.yaml", {});
  for (auto _ : state) {
    const aic::runner::RunOutput out = aic::runner::run(scenario, aic::runner::RunRequest{});
    if (out.result.status != aic::simulation::RunStatus::kCompleted) {
      state.SkipWithError("the run did not complete");
      break;
    }
    benchmark::DoNotOptimize(out.traces.values.data());
  }
}
BENCHMARK(BM_RunInMemoryTest1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
