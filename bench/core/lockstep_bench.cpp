// Points of the physical Test 1 in lockstep (simulation/lockstep.hpp) against the same points
// run one at a time, summary only: whole runs of 2 s (20 000 RK4 steps), the family's numbers
// varied as a Monte Carlo varies them. The counter points_per_second compares them per point.
//   cmake --build build --target bench_core && build/bench/core/bench_core
//   --benchmark_filter=Lockstep
#include <benchmark/benchmark.h>

#include <vector>

#include "aic/simulation/lockstep.hpp"
#include "aic/simulation/paper_tests.hpp"

namespace {

using namespace aic;
using Arm = model::Planar2R;
using Loop = simulation::ClosedLoop<Arm>;

struct NoSamples {
  template <class State, class Signals>
  void sample(const State&, const Signals&) {}
  void progress(double) {}
};

// Eight points of the physical Test 1 with the masses, lengths and the first gain varied.
std::vector<Loop> family() {
  std::vector<Loop> loops;
  for (int i = 0; i < 8; ++i) {
    auto plant = simulation::paper::plant();
    plant.dynamic_parameters[0] *= 1.0 + 0.01 * i;
    plant.dynamic_parameters[3] *= 1.0 - 0.01 * i;
    plant.kinematic_parameters[0] += 0.001 * i;
    auto c = simulation::paper::test1_controller();
    c.proportional_gain *= 1.0 + 0.02 * i;
    loops.emplace_back(plant, c, environment::FreeSpace{}, simulation::paper::test1_path());
  }
  return loops;
}

simulation::RunOptions options() {
  simulation::RunOptions o;
  o.duration = 2.0;
  o.time_step = 1e-4;
  return o;
}

void BM_Test1PointsAlone(benchmark::State& state) {
  const auto loops = family();
  const auto q0 = simulation::paper::test1_initial_joints();
  std::size_t i = 0;
  for (auto _ : state) {
    NoSamples none;
    const Loop& loop = loops[i++ % loops.size()];
    auto r = simulation::simulate(loop, loop.initial_state(q0, {0, 0}), options(), none);
    benchmark::DoNotOptimize(r.summary.data());
  }
  state.counters["points_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Test1PointsAlone)->Unit(benchmark::kMillisecond);

template <int W>
void BM_Test1PointsInLockstep(benchmark::State& state) {
  const auto loops = family();
  const auto q0 = simulation::paper::test1_initial_joints();
  std::vector<simulation::LockstepPoint<Arm, NoSamples>> points;
  for (int j = 0; j < W; ++j) {
    const Loop& loop = loops[static_cast<std::size_t>(j) % loops.size()];
    points.push_back({&loop, loop.initial_state(q0, {0, 0}), nullptr});
  }
  for (auto _ : state) {
    auto r = simulation::simulate_lockstep<W, Arm, NoSamples>(
        std::span<const simulation::LockstepPoint<Arm, NoSamples>>(points), options());
    benchmark::DoNotOptimize(r.data());
  }
  state.counters["points_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * W, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Test1PointsInLockstep<2>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Test1PointsInLockstep<4>)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Test1PointsInLockstep<8>)->Unit(benchmark::kMillisecond);

}  // namespace
