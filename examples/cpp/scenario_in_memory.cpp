// A shipped scenario loaded, edited in C++ and run in memory: its summary and traces as arrays,
// no file written. Then an edit that validation refuses, with the field it names.
#include <cstdio>
#include <exception>

#include "aic/io/scenario.hpp"
#include "aic/runner/runner.hpp"

int main() {
  try {
    aic::io::Scenario scenario =
        aic::io::load_scenario(AIC_SHARE_DIR "/configs/paper/test1_unconstrained.yaml", {});
    scenario.simulation.duration = 0.5;                          // s
    scenario.controller.proportional_gain = {20000.0, 20000.0};  // K_P, N/m

    aic::runner::RunRequest request;  // traces kept in memory, nothing written
    const aic::runner::RunOutput run = aic::runner::run(scenario, request);
    std::printf("status: %s\n", aic::simulation::to_string(run.result.status));
    for (const auto& metric : run.result.summary)
      if (metric.name == "rms_impedance_error")
        std::printf("rms_impedance_error: %.6g %s\n", metric.values[0], metric.units.c_str());
    const auto& error = run.traces["/error/impedance"];  // rows × 2, row-major
    std::printf("rows: %zu, last error: [%.3e, %.3e] m\n", run.traces.rows,
                error[2 * (run.traces.rows - 1)], error[2 * (run.traces.rows - 1) + 1]);

    scenario.controller.impedance.inertia = {0.0, 2.0};  // M_d must be > 0
    try {
      (void)aic::runner::run(scenario, request);
      std::printf("ran with M_d = 0\n");
      return 1;
    } catch (const aic::io::ConfigError& e) {
      std::printf("refused: %s\n", e.problems().front().c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scenario_in_memory: %s\n", e.what());
    return 1;
  }
  return 0;
}
