// The digital controller through aic-sim: the sensors' channels, seeds, quantization.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "e2e_support.hpp"

namespace {

using namespace e2e;

const char* kDigital1 = "configs/digital/test1_1khz.yaml";
const char* kDigital2 = "configs/digital/test2_1khz.yaml";

// Runs `scenario` for 0.3 s with the output logged at every sample (decimation = T_s/h = 10).
aic::io::TraceFile run_digital(const char* scenario, const std::string& name,
                               const std::vector<std::string>& overrides = {}) {
  const auto dir = temp_dir(name);
  const auto out = (dir / "d.h5").string();
  std::vector<std::string> args = {
      config(scenario),       "-o", out, "--set", "simulation.duration=0.3", "--set",
      "output.decimation=10", "-q"};
  for (const auto& o : overrides) {
    args.push_back("--set");
    args.push_back(o);
  }
  const auto r = run(args, dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return aic::io::TraceFile(out);
}

TEST(DigitalRun, TraceHoldsTheMeasuredSignalsAndAContinuousRunDoesNot) {
  const auto f = run_digital(kDigital1, "sensor_channels");
  EXPECT_EQ(f.integer_attributes().at("format_version"), 5);
  for (const char* path :
       {"/sensor/joint_position", "/sensor/joint_velocity", "/sensor/contact_force"}) {
    ASSERT_TRUE(f.has_dataset(path)) << path;
    EXPECT_EQ(f.read(path).shape, (std::vector<std::size_t>{301, 2})) << path;
  }
  const auto c = run_digital("configs/paper/test1_unconstrained.yaml", "continuous_channels");
  EXPECT_FALSE(c.has_dataset("/sensor/joint_position"));
}

TEST(DigitalRun, TheSameSeedGivesTheSameFileAndAnotherSeedChangesOnlyTheNoisyChannels) {
  const std::vector<std::string> noisy = {"sensors.joint_velocity=measured",
                                          "sensors.velocity_noise=0.01"};
  auto with = [&](std::vector<std::string> o, const std::string& seed) {
    o.push_back("sensors.seed=" + seed);
    return o;
  };
  const auto a = run_digital(kDigital2, "seed_a", with(noisy, "7"));
  const auto b = run_digital(kDigital2, "seed_b", with(noisy, "7"));
  const auto c = run_digital(kDigital2, "seed_c", with(noisy, "8"));
  // Every trace dataset, bit for bit (the summary holds the wall time).
  int compared = 0;
  for (const auto& path : a.datasets()) {
    if (path.rfind("/summary/", 0) == 0) continue;
    EXPECT_EQ(a.read(path).values, b.read(path).values) << path;
    ++compared;
  }
  EXPECT_EQ(compared, 20);
  EXPECT_NE(a.read("/sensor/joint_velocity").values, c.read("/sensor/joint_velocity").values);
  EXPECT_NE(a.read("/sensor/contact_force").values, c.read("/sensor/contact_force").values);
  EXPECT_EQ(a.read("/time").values, c.read("/time").values);
  // The first sample's true state is the same whatever the seed.
  EXPECT_EQ(a.read("/joint/position").values.at(0), c.read("/joint/position").values.at(0));
}

TEST(DigitalRun, MeasuredPositionsAreWholeCountsWithinHalfACountOfTheTrueOnes) {
  const int counts = 4096;  // coarse, so that the rounding is visible
  const auto f =
      run_digital(kDigital1, "quantization", {"sensors.encoder_counts=" + std::to_string(counts)});
  const double quantum = 2.0 * std::numbers::pi / counts;
  const auto measured = f.read("/sensor/joint_position").values;
  const auto truth = f.read("/joint/position").values;
  ASSERT_EQ(measured.size(), truth.size());
  int rounded = 0;
  // Every logged row is a sample instant (decimation = T_s/h); the last row is the final state,
  // held from the sample before it, so it is left out.
  for (std::size_t i = 0; i + 1 < measured.size(); ++i) {
    const double whole = measured[i] / quantum;
    EXPECT_NEAR(whole, std::round(whole), 1e-6) << i;
    EXPECT_LE(std::abs(measured[i] - truth[i]), 0.5 * quantum * (1 + 1e-9)) << i;
    if (measured[i] != truth[i]) ++rounded;
  }
  EXPECT_GT(rounded, 0);
}

TEST(DigitalRun, ANonWholeSamplePeriodIsAnErrorNamingBothValues) {
  const auto dir = temp_dir("bad_period");
  const auto r = run({config(kDigital1), "-o", (dir / "x.h5").string(), "--set",
                      "controller.sample_period=0.00105"},
                     dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("controller.sample_period: must be a whole multiple of "
                       "simulation.time_step = 1e-04, got 0.00105"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(produced_files(dir).empty());
}

TEST(DigitalRun, SensorsWithoutASamplePeriodAndANegativeNoiseAreErrors) {
  const auto dir = temp_dir("bad_sensors");
  const auto r =
      run({config("configs/paper/test1_unconstrained.yaml"), "-o", (dir / "x.h5").string(), "--set",
           "sensors.encoder_counts=0", "--set", "sensors.force_noise=[-1, 0]"},
          dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sensors.encoder_counts: must be ≥ 1, got 0"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sensors.force_noise"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("only allowed with controller.sample_period"), std::string::npos) << r.err;
}

}  // namespace

namespace {

using namespace e2e;

TEST(DigitalRun, TheExactAccelerationSourceWithASamplePeriodIsAnError) {
  const auto dir = temp_dir("exact_source");
  const auto r = run({config("configs/digital/test1_1khz.yaml"), "-o", (dir / "x.h5").string(),
                      "--set", "controller.acceleration_source=exact"},
                     dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("controller.sample_period: needs controller.acceleration_source filtered"),
            std::string::npos)
      << r.err;
}

// Test 2 with ideal sensors at 500 Hz diverges after about a second (README, "Digital
// controller"): exit 1, a readable trace saying when.
TEST(DigitalRun, ATooLongSamplePeriodReportsDivergedWithTheTime) {
  const auto dir = temp_dir("digital_diverged");
  const auto out = (dir / "d.h5").string();
  const auto r = run({config("configs/paper/test2_ring_contact.yaml"), "-o", out, "--set",
                      "simulation.duration=2", "--set", "controller.sample_period=0.002", "-q"},
                     dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const aic::io::TraceFile f(out);
  EXPECT_EQ(f.attribute("status"), "diverged");
  EXPECT_NE(f.attribute("status_message").find("t = "), std::string::npos)
      << f.attribute("status_message");
  const auto t = f.read("/time").values;
  EXPECT_LT(t.back(), 2.0);
  EXPECT_GT(t.back(), 0.5);
}

}  // namespace

namespace {

using namespace e2e;

// Test 1 at 1 kHz with ideal sensors, 20 s, through aic-sim with each discretization of eq. (5)
// (docs/digital-controller.md): the default is the consistent scheme, whose kinematic estimate
// ends within 2e-6 m of θk, against 2.7e-3 m with zoh and 5e-4 m with euler (measured; the bounds
// leave a factor 2 to 4). The scheme is written back into the trace's scenario only when given.
TEST(DigitalRun, EachKinematicDiscretizationEndsTest1WithTheEstimateItAllows) {
  auto run_scheme = [](const std::string& scheme) {
    const auto dir = temp_dir("discretization_" + (scheme.empty() ? "default" : scheme));
    const auto out = (dir / "d.h5").string();
    std::vector<std::string> args = {config("configs/paper/test1_unconstrained.yaml"),
                                     "-o",
                                     out,
                                     "-q",
                                     "--set",
                                     "controller.sample_period=0.001",
                                     "--set",
                                     "output.content=summary"};
    if (!scheme.empty()) {
      args.push_back("--set");
      args.push_back("controller.kinematic_discretization=" + scheme);
    }
    const auto r = run(args, dir);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const aic::io::TraceFile f(out);
    const bool named =
        f.string_attributes().at("scenario").find("kinematic_discretization") != std::string::npos;
    EXPECT_EQ(named, !scheme.empty()) << scheme;
    return std::max(summary(f, "kinematic_estimate_error", 0),
                    summary(f, "kinematic_estimate_error", 1));
  };
  const double by_default = run_scheme("");
  EXPECT_EQ(by_default, run_scheme("consistent"));
  EXPECT_LT(by_default, 2e-6);
  const double zoh = run_scheme("zoh");
  EXPECT_GT(zoh, 1.3e-3);
  EXPECT_LT(zoh, 5e-3);
  const double euler = run_scheme("euler");
  EXPECT_GT(euler, 2.5e-4);
  EXPECT_LT(euler, 1e-3);
}

TEST(DigitalRun, AKinematicDiscretizationWithoutASamplePeriodOrAnUnstableEulerIsAnError) {
  const auto dir = temp_dir("bad_discretization");
  const auto r = run({config("configs/paper/test1_unconstrained.yaml"), "-o",
                      (dir / "x.h5").string(), "--set", "controller.kinematic_discretization=zoh"},
                     dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("controller.kinematic_discretization: only allowed with "
                       "controller.sample_period"),
            std::string::npos)
      << r.err;
  const auto e = run({config(kDigital1), "-o", (dir / "y.h5").string(), "--set",
                      "controller.kinematic_discretization=euler", "--set",
                      "controller.kinematic_filter_cutoff=2500"},
                     dir);
  EXPECT_EQ(e.exit_code, 2);
  EXPECT_NE(e.err.find("euler needs λ T_s < 2"), std::string::npos) << e.err;
  EXPECT_TRUE(produced_files(dir).empty());
}

}  // namespace
