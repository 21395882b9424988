// Closed-loop RK4 steps per second for the paper's tests at h = 1e-4 s.
//   cmake --build build --target bench_core && build/bench/core/bench_core
#include <benchmark/benchmark.h>

#include <unistd.h>
#include <filesystem>

#include "aic/io/scenario.hpp"
#include "aic/runner/runner.hpp"
#include "aic/simulation/paper_tests.hpp"
#include "aic/simulation/rk4.hpp"
#include "aic/simulation/run.hpp"
#include "dynamic_sized.hpp"

namespace {

using namespace aic;
using Loop = simulation::ClosedLoop<model::Planar2R>;

template <class AnyLoop>
void run_steps(benchmark::State& state, const AnyLoop& loop, const typename AnyLoop::State& start) {
  typename AnyLoop::State s = start;
  simulation::Rk4<typename AnyLoop::State> rk4;
  simulation::StageDerivative<const AnyLoop> f(loop);  // as the run loop integrates it
  const double h = 1e-4;
  std::int64_t k = 0;
  for (auto _ : state) {
    rk4.step(f, static_cast<double>(k) * h, s, h);
    ++k;
    if (k == 200000) {  // restart every 20 s of simulated time so the state stays realistic
      k = 0;
      s = start;
    }
    benchmark::DoNotOptimize(s.data());
  }
  state.counters["steps_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Test1Rk4Step(benchmark::State& state) {
  const Loop loop = simulation::paper::test1();
  run_steps(state, loop, loop.initial_state(simulation::paper::test1_initial_joints(), {0, 0}));
}
BENCHMARK(BM_Test1Rk4Step);

// The same with Planar2R behind the dynamic-sized adaptor of tests/core/dynamic_sized.hpp
// (r, p = Eigen::Dynamic, at most 2 and 5): what run-time parameter counts cost per step.
void BM_Test1Rk4StepDynamicSized(benchmark::State& state) {
  const auto loop = test_models::dynamic_sized(simulation::paper::test1());
  run_steps(state, loop, loop.initial_state(simulation::paper::test1_initial_joints(), {0, 0}));
}
BENCHMARK(BM_Test1Rk4StepDynamicSized);

void BM_Test2Rk4Step(benchmark::State& state) {
  const Loop loop = simulation::paper::test2();
  run_steps(state, loop, loop.initial_state(simulation::paper::test2_initial_joints(), {0, 0}));
}
BENCHMARK(BM_Test2Rk4Step);

// The same with the total form of Ĵ̇ q̇ (the θ̂k-rate part included).
void BM_Test2Rk4StepTotalJacobianRate(benchmark::State& state) {
  auto c = simulation::paper::test2_controller();
  c.jacobian_rate = control::JacobianRate::kTotal;
  const Loop loop(simulation::paper::plant(), c, simulation::paper::test2_ring(),
                  simulation::paper::test2_path());
  run_steps(state, loop, loop.initial_state(simulation::paper::test2_initial_joints(), {0, 0}));
}
BENCHMARK(BM_Test2Rk4StepTotalJacobianRate);

void BM_Test1DerivativeEvaluation(benchmark::State& state) {
  const Loop loop = simulation::paper::test1();
  const Loop::State s = loop.initial_state(simulation::paper::test1_initial_joints(), {0.1, -0.2});
  Loop::State ds;
  double t = 0.0;
  for (auto _ : state) {
    loop.derivative(t, s, ds);
    t += 1e-4;
    benchmark::DoNotOptimize(ds.data());
  }
}
BENCHMARK(BM_Test1DerivativeEvaluation);

// A whole 20 s Test 1 run (200 000 steps) with the summary but no trace: the bare integration.
struct NoTrace {
  void sample(const Loop::State&, const Loop::Signals&) {}
  void progress(double) {}
};

void BM_Test1WholeRunBare(benchmark::State& state) {
  const Loop loop = simulation::paper::test1();
  simulation::RunOptions opt;
  opt.duration = simulation::paper::kTest1Duration;
  opt.time_step = simulation::paper::kTest1TimeStep;
  opt.decimation = 10;
  NoTrace obs;
  for (auto _ : state) {
    auto r = simulation::simulate(
        loop, loop.initial_state(simulation::paper::test1_initial_joints(), {0, 0}), opt, obs);
    benchmark::DoNotOptimize(r.steps);
  }
}
BENCHMARK(BM_Test1WholeRunBare)->Unit(benchmark::kMillisecond);

// The same 20 s Test 1 run by the digital controller at 1 kHz (T_s = 10 h) with ideal sensors:
// the controller's law once a sample, the plant alone in the RK4 stages.
void BM_Test1WholeRunBareDigital1kHz(benchmark::State& state) {
  const Loop loop = simulation::paper::test1();
  simulation::RunOptions opt;
  opt.duration = simulation::paper::kTest1Duration;
  opt.time_step = simulation::paper::kTest1TimeStep;
  opt.decimation = 10;
  NoTrace obs;
  for (auto _ : state) {
    simulation::SampledLoop<model::Planar2R> digital(loop, opt.time_step, 10, 0);
    auto r = simulation::simulate(
        digital, digital.initial_state(simulation::paper::test1_initial_joints(), {0, 0}), opt,
        obs);
    benchmark::DoNotOptimize(r.steps);
  }
}
BENCHMARK(BM_Test1WholeRunBareDigital1kHz)->Unit(benchmark::kMillisecond);

// The same run as aic-sim does it: from the shipped scenario file, with the trace written to
// HDF5 at the default decimation and compression.
void BM_Test1WholeRunWithTrace(benchmark::State& state) {
  const auto scenario = io::load_scenario(std::filesystem::path(AIC_SOURCE_DIR) /
                                          "configs/paper/test1_unconstrained.yaml");
  const auto out =
      std::filesystem::temp_directory_path() / ("aic-bench-" + std::to_string(getpid()) + ".h5");
  for (auto _ : state) {
    auto r = runner::run_scenario(scenario, out, nullptr, nullptr);
    benchmark::DoNotOptimize(r.result.steps);
  }
  std::filesystem::remove(out);
}
BENCHMARK(BM_Test1WholeRunWithTrace)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
