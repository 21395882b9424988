// The batch engine's overhead per point: points of 0.01 s of Test 1 (100 RK4 steps, about 40 µs
// of simulation), each run as aic-batch runs it (its folder, log.txt, the trace, result.json),
// summary only (argument 0) or with the full trace (1):
//   build/bench/runner/bench_runner --benchmark_repetitions=5
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "aic/runner/batch.hpp"

namespace {

namespace fs = std::filesystem;

// Strings built by appends (GCC 12 warns falsely, -Wrestrict, on chains of +).
std::string joined(std::initializer_list<std::string_view> parts) {
  std::string out;
  for (const auto part : parts) out.append(part);
  return out;
}

std::string test1() {
  return joined({AIC_SOURCE_DIR, "/configs/paper/test1_unconstrained.yaml"});
}

void BM_BatchPointOverhead(benchmark::State& state) {
  aic::runner::keep_freed_memory_for_reuse();  // as aic-batch does
  const bool traces = state.range(0) != 0;
  const fs::path folder =
      fs::temp_directory_path() / joined({"aic-bench-batch-", std::to_string(::getpid())});
  fs::create_directories(folder);
  aic::runner::BatchPoint point{
      {},
      std::string(1, '-'),
      test1(),
      {"simulation.duration=0.01", traces ? "output.content=traces" : "output.content=summary"}};
  std::size_t k = 0;
  for (auto _ : state) {
    point.folder = folder / std::to_string(k++);  // a new folder each, as in a sweep
    const auto outcome = aic::runner::run_point(point, nullptr);
    if (outcome.status != "completed") {
      state.SkipWithError(
          joined({"the point ended ", outcome.status, ": ", outcome.message}).c_str());
      break;
    }
  }
  fs::remove_all(folder);
}
BENCHMARK(BM_BatchPointOverhead)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// 64 such points (summary only) through run_batch on two threads: the engine's throughput.
void BM_BatchTwoThreads(benchmark::State& state) {
  aic::runner::keep_freed_memory_for_reuse();
  const fs::path folder =
      fs::temp_directory_path() / joined({"aic-bench-batch2-", std::to_string(::getpid())});
  std::vector<aic::runner::BatchPoint> points;
  for (int i = 0; i < 64; ++i) {
    points.push_back({folder / std::to_string(i),
                      std::string(1, '-'),
                      test1(),
                      {"simulation.duration=0.01", "output.content=summary"}});
  }
  int round = 0;
  for (auto _ : state) {
    state.PauseTiming();  // new folders each round, as in a sweep
    ++round;
    for (std::size_t i = 0; i < points.size(); ++i)
      points[i].folder = folder / joined({std::to_string(round), "-", std::to_string(i)});
    state.ResumeTiming();
    const auto ran = aic::runner::run_batch(points, 2, nullptr, nullptr);
    benchmark::DoNotOptimize(ran);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(points.size()));
  fs::remove_all(folder);
}
BENCHMARK(BM_BatchTwoThreads)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
