// Runs a scenario through the installed aic::runner and reports the arm's forward kinematics
// from the header-only aic::model: consumer SCENARIO.yaml OUT.h5
#include <cstdio>
#include <exception>

#include "aic/io/scenario.hpp"
#include "aic/model/planar2r.hpp"
#include "aic/runner/runner.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer SCENARIO.yaml OUT.h5\n");
    return 2;
  }
  try {
    const aic::io::Scenario scenario =
        aic::io::load_scenario(argv[1], {"simulation.duration=0.05"});
    const aic::runner::RunReport report =
        aic::runner::run_scenario(scenario, argv[2], nullptr, nullptr);
    std::printf("%s", aic::runner::format_summary(report).c_str());
    using Arm = aic::model::Planar2R;
    const Arm arm;
    const Arm::KinematicParameters lengths(0.45, 0.45);
    const Arm::TaskVector x =
        arm.forward_kinematics(arm.configure(Arm::JointVector(0.0, 0.0)), lengths);
    std::printf("x(q = 0) = [%.3f, %.3f] m\n", x[0], x[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
  return 0;
}
