// One closed-loop RK4 step (the scenario's h, as the run loop integrates it) of the generic serial
// arm against the closed-form planar2r, on the same scenario: the paper's arm written as a URDF
// (configs/serial/test{1,2}_paper_arm_urdf.yaml) against the same arm as planar2r
// (configs/paper/test{1,2}_physical_arm.yaml): continuous Test 1 (free space) and Test 2 (the
// ring, in contact; h = 5e-5 s), both with friction and saturation; and one step of the PUMA
// 560's free-space run (configs/puma/test1_free_space.yaml).
//   cmake --build build --target bench_chain_loop &&
//   build/bench/chain/bench_chain_loop --benchmark_repetitions=5
//     --benchmark_report_aggregates_only=true
// BM_*SerialVersusPlanar2R alternate blocks of steps of the two loops and report the ratio of
// their times (serial / planar2r), so that a machine whose speed drifts moves both alike (as
// bench/core's BM_Test1StepVersusYardstick pairs the project's step with the yardstick's); the
// times are the thread's CPU time. Both loops start from their scenario's initial state and
// start again at the end of the scenario's duration.
#include <benchmark/benchmark.h>

#include <cmath>
#include <ctime>
#include <filesystem>
#include <string>

#include "aic/io/scenario.hpp"
#include "aic/runner/runner.hpp"
#include "aic/simulation/rk4.hpp"
#include "aic/simulation/run.hpp"

namespace {

using namespace aic;

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

io::Scenario scenario(const char* relative) {
  return io::load_scenario(std::filesystem::path(AIC_SOURCE_DIR) / relative);
}

// A scenario's continuous closed loop, its initial state, an integrator and the stage
// derivative of the run loop.
template <class Arm>
struct Stepper {
  using Loop = simulation::ClosedLoop<Arm>;
  Loop loop;
  typename Loop::State start, s;
  simulation::Rk4<typename Loop::State> rk4;
  simulation::StageDerivative<const Loop> f{loop};
  double h;
  std::int64_t restart;  // the steps of the scenario's duration, then start again
  std::int64_t k = 0;

  Stepper(const Arm& arm, const io::Scenario& sc)
      : loop(runner::build_closed_loop(arm, sc)),
        start(loop.initial_state(runner::initial_joint_position(arm, sc),
                                 runner::fixed_vector<Arm::kJoints>(sc.arm.initial.joint_velocity,
                                                                    "arm.initial.joint_velocity"))),
        s(start),
        h(sc.simulation.time_step),
        restart(simulation::step_count(sc.simulation.duration, h)) {}
  Stepper(const Stepper&) = delete;  // f refers to this loop
  Stepper& operator=(const Stepper&) = delete;
  void step() {
    rk4.step(f, static_cast<double>(k) * h, s, h);
    if (++k == restart) {
      k = 0;
      s = start;
    }
    benchmark::DoNotOptimize(s.data());
  }
};

struct Pair {
  io::Scenario planar_scenario, serial_scenario;
  chain::SerialArm<2> arm;
  Stepper<model::Planar2R> planar;
  Stepper<chain::SerialArm<2>> serial;
  Pair(const char* planar_config, const char* serial_config)
      : planar_scenario(scenario(planar_config)),
        serial_scenario(scenario(serial_config)),
        arm(runner::serial_arm<2>(serial_scenario)),
        planar(model::Planar2R{}, planar_scenario),
        serial(arm, serial_scenario) {}
  // The two compute the same run: the joint angles and velocities agree after 2000 steps (the
  // golden pair tests hold them to each other over the whole run).
  bool agree() const {
    Stepper<model::Planar2R> a(model::Planar2R{}, planar_scenario);
    Stepper<chain::SerialArm<2>> b(arm, serial_scenario);
    for (int i = 0; i < 2000; ++i) a.step(), b.step();
    bool ok = true;
    for (int i = 0; i < 4; ++i) ok = ok && std::fabs(a.s[i] - b.s[i]) <= 1e-9;
    return ok;
  }
};

constexpr const char* kTest1Planar = "configs/paper/test1_physical_arm.yaml";
constexpr const char* kTest1Serial = "configs/serial/test1_paper_arm_urdf.yaml";
constexpr const char* kTest2Planar = "configs/paper/test2_physical_arm.yaml";
constexpr const char* kTest2Serial = "configs/serial/test2_paper_arm_urdf.yaml";

void count_steps(benchmark::State& state) {
  state.counters["steps_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

template <bool kSerial>
void one_loop(benchmark::State& state, const char* planar_config, const char* serial_config) {
  Pair p(planar_config, serial_config);
  for (auto _ : state) {
    if constexpr (kSerial)
      p.serial.step();
    else
      p.planar.step();
  }
  count_steps(state);
}

void paired(benchmark::State& state, const char* planar_config, const char* serial_config) {
  Pair p(planar_config, serial_config);
  if (!p.agree()) {
    state.SkipWithError("the serial arm's loop does not compute planar2r's");
    return;
  }
  constexpr std::int64_t kBlock = 2000;
  double planar = 0.0, serial = 0.0;
  for (auto _ : state) {
    const double t0 = thread_cpu_seconds();
    for (std::int64_t i = 0; i < kBlock; ++i) p.planar.step();
    const double t1 = thread_cpu_seconds();
    for (std::int64_t i = 0; i < kBlock; ++i) p.serial.step();
    const double t2 = thread_cpu_seconds();
    planar += t1 - t0;
    serial += t2 - t1;
  }
  const double steps = static_cast<double>(state.iterations() * kBlock);
  state.counters["planar2r_ns_per_step"] = 1e9 * planar / steps;
  state.counters["serial_ns_per_step"] = 1e9 * serial / steps;
  state.counters["ratio"] = serial / planar;
}

// The PUMA 560's first three joints in free space (configs/puma/test1_free_space.yaml: a
// SerialArm<3> with r = 4, p = 17, h = 1e-4 s), one closed-loop RK4 step.
void BM_PumaTest1Rk4Step(benchmark::State& state) {
  const io::Scenario sc = scenario("configs/puma/test1_free_space.yaml");
  Stepper<chain::SerialArm<3>> puma(runner::serial_arm<3>(sc), sc);
  for (auto _ : state) puma.step();
  count_steps(state);
}

void BM_Test1Rk4StepPlanar2R(benchmark::State& state) {
  one_loop<false>(state, kTest1Planar, kTest1Serial);
}
void BM_Test1Rk4StepSerial(benchmark::State& state) {
  one_loop<true>(state, kTest1Planar, kTest1Serial);
}
void BM_Test2Rk4StepPlanar2R(benchmark::State& state) {
  one_loop<false>(state, kTest2Planar, kTest2Serial);
}
void BM_Test2Rk4StepSerial(benchmark::State& state) {
  one_loop<true>(state, kTest2Planar, kTest2Serial);
}
void BM_Test1StepSerialVersusPlanar2R(benchmark::State& state) {
  paired(state, kTest1Planar, kTest1Serial);
}
void BM_Test2StepSerialVersusPlanar2R(benchmark::State& state) {
  paired(state, kTest2Planar, kTest2Serial);
}
BENCHMARK(BM_Test1Rk4StepPlanar2R);
BENCHMARK(BM_Test1Rk4StepSerial);
BENCHMARK(BM_Test2Rk4StepPlanar2R);
BENCHMARK(BM_Test2Rk4StepSerial);
BENCHMARK(BM_PumaTest1Rk4Step);
BENCHMARK(BM_Test1StepSerialVersusPlanar2R)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Test2StepSerialVersusPlanar2R)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
