// The project's closed-loop RK4 step for Test 1 against the hand-written yardstick of
// yardstick_test1.hpp, same equations and h = 1e-4 s:
//   build/bench/core/bench_core --benchmark_filter=Yardstick --benchmark_repetitions=5
// BM_Test1StepVersusYardstick alternates blocks of steps of the two and reports the ratio of
// their times (project / yardstick; below 1: the project's step is the faster), so that a
// machine whose speed drifts moves both alike; the times are the thread's CPU time.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>

#include "aic/simulation/paper_tests.hpp"
#include "aic/simulation/rk4.hpp"
#include "aic/simulation/run.hpp"
#include "yardstick_test1.hpp"

namespace {

using namespace aic;
using Loop = simulation::ClosedLoop<model::Planar2R>;
namespace ys = bench::yardstick;

constexpr double kH = 1e-4;

// The CPU time of this thread: a block's time without the time the thread was preempted (the
// machine may be shared).
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
constexpr std::int64_t kRestart = 200000;  // 20 s of simulated time, then start again

ys::State yardstick_start() {
  const auto q0 = simulation::paper::test1_initial_joints();
  return ys::Test1{}.initial_state(q0[0], q0[1]);
}

// The yardstick computes what the project computes: the same state after 2 s, to round-off.
bool yardstick_agrees(const Loop& loop) {
  Loop::State s = loop.initial_state(simulation::paper::test1_initial_joints(), {0, 0});
  simulation::Rk4<Loop::State> rk4;
  simulation::StageDerivative<const Loop> f(loop);  // as the run loop integrates it
  ys::State y = yardstick_start();
  ys::Rk4 yrk4;
  const ys::Test1 test;
  for (std::int64_t k = 0; k < 20000; ++k) {
    const double t = static_cast<double>(k) * kH;
    rk4.step(f, t, s, kH);
    yrk4.step(test, t, y, kH);
  }
  for (int i = 0; i < ys::kSize; ++i) {
    if (!(std::fabs(s[i] - y[static_cast<std::size_t>(i)]) <=
          1e-9 * std::fmax(1.0, std::fabs(s[i]))))
      return false;
  }
  return true;
}

void BM_Test1YardstickRk4Step(benchmark::State& state) {
  const ys::Test1 test;
  const ys::State start = yardstick_start();
  ys::State y = start;
  ys::Rk4 rk4;
  std::int64_t k = 0;
  for (auto _ : state) {
    rk4.step(test, static_cast<double>(k) * kH, y, kH);
    if (++k == kRestart) {
      k = 0;
      y = start;
    }
    benchmark::DoNotOptimize(y.data());
  }
  state.counters["steps_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Test1YardstickRk4Step);

void BM_Test1StepVersusYardstick(benchmark::State& state) {
  const Loop loop = simulation::paper::test1();
  if (!yardstick_agrees(loop)) {
    state.SkipWithError("the yardstick does not compute the project's Test 1 closed loop");
    return;
  }
  const Loop::State start = loop.initial_state(simulation::paper::test1_initial_joints(), {0, 0});
  Loop::State s = start;
  simulation::Rk4<Loop::State> rk4;
  simulation::StageDerivative<const Loop> f(loop);  // as the run loop integrates it
  const ys::Test1 test;
  const ys::State ystart = yardstick_start();
  ys::State y = ystart;
  ys::Rk4 yrk4;
  constexpr std::int64_t kBlock = 2000;
  std::int64_t k = 0;
  double project = 0.0, yardstick = 0.0;
  for (auto _ : state) {
    const double t0 = thread_cpu_seconds();
    for (std::int64_t i = 0; i < kBlock; ++i) {
      rk4.step(f, static_cast<double>(k + i) * kH, s, kH);
      benchmark::DoNotOptimize(s.data());
    }
    const double t1 = thread_cpu_seconds();
    for (std::int64_t i = 0; i < kBlock; ++i) {
      yrk4.step(test, static_cast<double>(k + i) * kH, y, kH);
      benchmark::DoNotOptimize(y.data());
    }
    const double t2 = thread_cpu_seconds();
    project += t1 - t0;
    yardstick += t2 - t1;
    k += kBlock;
    if (k >= kRestart) {
      k = 0;
      s = start;
      y = ystart;
    }
  }
  const double steps = static_cast<double>(state.iterations() * kBlock);
  state.counters["project_ns_per_step"] = 1e9 * project / steps;
  state.counters["yardstick_ns_per_step"] = 1e9 * yardstick / steps;
  state.counters["ratio"] = project / yardstick;
}
BENCHMARK(BM_Test1StepVersusYardstick)->Unit(benchmark::kMillisecond);

}  // namespace
