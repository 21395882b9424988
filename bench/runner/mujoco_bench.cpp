// One RK4 step of the closed loop on the MuJoCo plant against the closed-form plant, the same
// Test 1 (configs/mujoco/test1_paper_arm.yaml, configs/paper/test1_physical_arm.yaml: the same arm
// and controller), and the sampled loop on MuJoCo's ring contact against the spring's
// (configs/mujoco/test2_ring.yaml from the bottom, a sample at every step). docs/mujoco.md.
//   cmake --build build --target bench_mujoco && build/bench/runner/bench_mujoco
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "aic/io/scenario.hpp"
#include "aic/runner/runner.hpp"
#include "aic/simulation/rk4.hpp"
#include "aic/simulation/run.hpp"

namespace {

using namespace aic;
using Arm = model::Planar2R;

io::Scenario scenario(const std::string& file, const std::vector<std::string>& overrides = {}) {
  return io::load_scenario(std::filesystem::path(AIC_SOURCE_DIR) / file, overrides);
}

// RK4 steps of a continuous loop from the scenario's initial state, restarted every 20 s.
template <class Loop>
void continuous_steps(benchmark::State& state, const Loop& loop, const io::Scenario& s) {
  const auto start = loop.initial_state(runner::initial_joint_position(Arm{}, s), {0, 0});
  typename Loop::State x = start;
  simulation::Rk4<typename Loop::State> rk4;
  simulation::StageDerivative<const Loop> f(loop);
  const double h = s.simulation.time_step;
  std::int64_t k = 0;
  for (auto _ : state) {
    rk4.step(f, static_cast<double>(k) * h, x, h);
    if (++k == 200000) {
      k = 0;
      x = start;
    }
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["steps_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_Test1Rk4StepClosedForm(benchmark::State& state) {
  const auto s = scenario("configs/paper/test1_physical_arm.yaml");
  continuous_steps(state, runner::build_closed_loop(Arm{}, s), s);
}
void BM_Test1Rk4StepMujoco(benchmark::State& state) {
  const auto s = scenario("configs/mujoco/test1_paper_arm.yaml");
  continuous_steps(state, runner::build_mujoco_loop(Arm{}, s), s);
}

// Steps of the sampled loop (a sample at every step) on Test 2 from the bottom.
template <class Loop>
void sampled_steps(benchmark::State& state, const Loop& loop, const io::Scenario& s) {
  const double h = s.simulation.time_step;
  simulation::SampledLoop<Arm, typename Loop::PlantPart> digital(loop, h, 1, 0);
  const auto start = digital.initial_state(runner::initial_joint_position(Arm{}, s), {0, 0});
  typename Loop::State x = start;
  simulation::Rk4<typename Loop::State> rk4;
  simulation::StageDerivative<decltype(digital)> f(digital);
  digital.start();
  std::int64_t k = 0;
  for (auto _ : state) {
    digital.before_step(k, static_cast<double>(k) * h, x);
    rk4.step(f, static_cast<double>(k) * h, x, h);
    if (++k == 160000) {  // 8 s, one revolution
      k = 0;
      x = start;
      digital.start();
    }
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["steps_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

const std::string kBottom = "path.start_angle=-1.5707963267948966";

void BM_Test2SampledStepSpring(benchmark::State& state) {
  const auto s =
      scenario("configs/paper/test2_physical_arm.yaml", {kBottom, "controller.sample_period=5e-5"});
  sampled_steps(state, runner::build_closed_loop(Arm{}, s), s);
}
void BM_Test2SampledStepMujoco(benchmark::State& state) {
  const auto s = scenario("configs/mujoco/test2_ring.yaml", {kBottom});
  sampled_steps(state, runner::build_mujoco_loop(Arm{}, s), s);
}

BENCHMARK(BM_Test1Rk4StepClosedForm);
BENCHMARK(BM_Test1Rk4StepMujoco);
BENCHMARK(BM_Test2SampledStepSpring);
BENCHMARK(BM_Test2SampledStepMujoco);

}  // namespace
