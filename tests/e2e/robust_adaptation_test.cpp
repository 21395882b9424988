// The robust adaptation options and the Tanh(P)D scale through aic-sim: the shipped configs run,
// the options off are the paper's law bit for bit, projection bounds hold in the trace, and a
// bad scenario is refused with every problem named.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "e2e_support.hpp"

namespace {

using namespace e2e;

aic::io::DatasetData read(const std::string& file, const std::string& dataset) {
  return aic::io::TraceFile(file).read(dataset);
}

// Runs `scenario` with `overrides` into dir/name.h5 and expects exit 0.
std::string run_ok(const fs::path& dir, const std::string& name, const std::string& scenario,
                   const std::vector<std::string>& overrides) {
  const std::string out = (dir / (name + ".h5")).string();
  std::vector<std::string> args{config(scenario), "-o", out, "-q"};
  for (const auto& o : overrides) args.insert(args.end(), {"--set", o});
  const auto r = run(args, dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return out;
}

TEST(RobustAdaptationEndToEnd, OptionsAtZeroAreThePaperLawBitForBit) {
  const auto dir = temp_dir("robust-off");
  const std::vector<std::string> shorter{"simulation.duration=0.5"};
  const auto plain = run_ok(dir, "plain", "configs/digital/test2_1khz.yaml", shorter);
  const auto zero = run_ok(dir, "zero", "configs/digital/test2_1khz.yaml",
                           {"simulation.duration=0.5", "controller.robust_adaptation.dead_zone=0",
                            "controller.robust_adaptation.dynamic_leakage=0",
                            "controller.robust_adaptation.kinematic_leakage=0"});
  for (const char* d : {"/estimate/dynamic", "/estimate/kinematic", "/joint/position",
                        "/control/torque_command", "/error/impedance"}) {
    EXPECT_EQ(read(plain, d).values, read(zero, d).values) << d;
  }
  // The Tanh(P)D potential with s = 1 m is the form as printed.
  const auto tanh = run_ok(dir, "tanh", "configs/paper/test1_tanh_pd.yaml", shorter);
  const auto unit = run_ok(dir, "unit", "configs/paper/test1_tanh_pd.yaml",
                           {"simulation.duration=0.5", "controller.tanh_scale=1"});
  for (const char* d : {"/estimate/dynamic", "/control/torque_command", "/lyapunov/V"}) {
    EXPECT_EQ(read(tanh, d).values, read(unit, d).values) << d;
  }
  const auto scaled = run_ok(dir, "scaled", "configs/examples/test1_tanh_pd_scaled.yaml", shorter);
  EXPECT_NE(read(tanh, "/control/torque_command").values,
            read(scaled, "/control/torque_command").values);
}

TEST(RobustAdaptationEndToEnd, ShippedProjectionConfigKeepsEveryEstimateInItsBox) {
  const auto dir = temp_dir("robust-projection");
  const auto out = run_ok(dir, "p", "configs/robust/test2_1khz_projection.yaml",
                          {"simulation.duration=3", "output.decimation=20"});
  const aic::io::TraceFile f(out);
  EXPECT_EQ(f.attribute("status"), "completed");
  const std::vector<double> lower{1.0, 0.01, 0.08, 10.0, 0.5}, upper{10.0, 0.2, 0.5, 60.0, 5.0};
  const auto d = f.read("/estimate/dynamic");
  ASSERT_EQ(d.shape.at(1), 5u);
  std::size_t on_bound = 0;
  for (std::size_t i = 0; i < d.values.size(); ++i) {
    const std::size_t j = i % 5;
    EXPECT_GE(d.values[i], lower[j]) << "sample " << i / 5 << ", θ̂d" << j + 1;
    EXPECT_LE(d.values[i], upper[j]) << "sample " << i / 5 << ", θ̂d" << j + 1;
    on_bound += d.values[i] == lower[j] || d.values[i] == upper[j];
  }
  EXPECT_GT(on_bound, 100u);  // the box is active
  for (double v : f.read("/estimate/kinematic").values) {
    EXPECT_GE(v, 0.3);
    EXPECT_LE(v, 0.7);
  }
  // The resolved scenario records the options.
  const std::string scenario = f.attribute("scenario");
  EXPECT_NE(scenario.find("dynamic_lower_bound: [1.0, 0.01, 0.08, 10.0, 0.5]"), std::string::npos)
      << scenario;
}

TEST(RobustAdaptationEndToEnd, BadBoundsAndNegativeLeakageAreRefusedWithEveryProblem) {
  const auto dir = temp_dir("robust-bad");
  const auto r = run({std::string(AIC_BAD_SCENARIOS) + "/projection_bounds_crossed.yaml", "-o",
                      (dir / "out.h5").string()},
                     dir);
  EXPECT_EQ(r.exit_code, 2);
  for (const char* e :
       {"projection_bounds_crossed.yaml:60:22: controller.robust_adaptation.dynamic_leakage: must "
        "be ≥ 0, got -0.05",
        "projection_bounds_crossed.yaml:56:26: controller.robust_adaptation.dynamic_lower_bound: "
        "must not exceed controller.robust_adaptation.dynamic_upper_bound: lower[2] = 0.5 > "
        "upper[2] = 0.4",
        "projection_bounds_crossed.yaml:53:16: controller.initial_estimates.kinematic: must lie "
        "within the projection bounds of controller.robust_adaptation (kinematic_lower_bound, "
        "kinematic_upper_bound): kinematic[1] = 0.6 outside [0.3, 0.55]"}) {
    EXPECT_NE(r.err.find(e), std::string::npos) << "expected: " << e << "\nstderr:\n" << r.err;
  }
  EXPECT_TRUE(produced_files(dir).empty());
}

}  // namespace
