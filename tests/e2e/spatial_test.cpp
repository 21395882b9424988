// The PUMA 560's first three joints through aic-sim (configs/puma/): the analogues of Test 1
// (free-space tracking of a Lissajous curve in space, θ̂k identified) and of Test 2 (pressing on a
// table while following a horizontal circle 3 cm below its surface, the force settling where the
// impedance filter puts it), with the figures the README's table reports.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "e2e_support.hpp"

namespace {

using namespace e2e;

std::string run_puma(const fs::path& dir, const std::string& scenario) {
  const std::string out = (dir / "run.h5").string();
  const auto r = run({config(scenario), "-o", out, "-q"}, dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return out;
}

TEST(PumaEndToEnd, FreeSpaceTracksALissajousCurveInSpaceAndIdentifiesTheLengths) {
  const auto dir = temp_dir("puma-free");
  const aic::io::TraceFile f(run_puma(dir, "configs/puma/test1_free_space.yaml"));
  EXPECT_EQ(f.attribute("status"), "completed");
  EXPECT_EQ(f.read("/task/position").shape, (std::vector<std::size_t>{20001, 3}));
  EXPECT_EQ(f.read("/estimate/kinematic").shape[1], 4u);
  EXPECT_EQ(f.read("/estimate/dynamic").shape[1], 17u);
  // θ̂k(0) is 3 cm off in every length; measured: at most 6e-7 m off at t = 20 s.
  for (std::size_t i = 0; i < 4; ++i) EXPECT_LT(summary(f, "kinematic_estimate_error", i), 1e-5);
  // Measured 1.55 mm RMS over the last quarter: the unmodelled joint friction's (0.24 mm
  // without it).
  EXPECT_LT(summary(f, "rms_tracking_error_last_quarter"), 2.5e-3);
  EXPECT_GT(summary(f, "rms_tracking_error_last_quarter"), 1e-4);
  EXPECT_TRUE(std::isnan(summary(f, "max_contact_force")));
}

TEST(PumaEndToEnd, PressingOnATableSettlesTheNormalForceTheImpedanceGives) {
  const auto dir = temp_dir("puma-table");
  const aic::io::TraceFile f(run_puma(dir, "configs/puma/test2_table_contact.yaml"));
  EXPECT_EQ(f.attribute("status"), "completed");
  const auto time = f.read("/time").values;
  const auto force = f.read("/contact/force").values;
  const auto position = f.read("/task/position").values;
  const auto desired = f.read("/task/desired").values;
  ASSERT_EQ(force.size(), 3 * time.size());
  // From 1 s on: always in contact, the force normal to the table (frictionless), its mean the
  // impedance's k_e K_d δ_d / (k_e + K_d) = 4.37 N, and the tangential error below 3 mm.
  double sum = 0.0, low = 1e300, high = 0.0, tangential = 0.0, worst_x = 0.0;
  std::size_t count = 0;
  for (std::size_t k = 0; k < time.size(); ++k) {
    if (time[k] < 1.0) continue;
    const double fz = -force[3 * k + 2];
    worst_x = std::max({worst_x, std::abs(force[3 * k]), std::abs(force[3 * k + 1])});
    sum += fz;
    low = std::min(low, fz);
    high = std::max(high, fz);
    tangential = std::max(tangential, std::hypot(desired[3 * k] - position[3 * k],
                                                 desired[3 * k + 1] - position[3 * k + 1]));
    ++count;
  }
  ASSERT_GT(count, 0u);
  const double mean = sum / static_cast<double>(count);
  EXPECT_NEAR(mean, 5000.0 * 150.0 * 0.03 / 5150.0, 0.1);  // measured 4.38 N
  EXPECT_GT(low, 4.0);                                     // measured 4.20 N
  EXPECT_LT(high, 6.0);                                    // measured 5.39 N
  EXPECT_EQ(worst_x, 0.0);
  EXPECT_LT(tangential, 3e-3);  // measured 2.5 mm
  EXPECT_GT(summary(f, "contact_fraction"), 0.99);
}

// A planar environment on the spatial arm is refused before any file exists.
TEST(PumaEndToEnd, APlanarRingOnTheSpatialArmIsAConfigError) {
  const auto dir = temp_dir("puma-ring");
  const auto r = run({config("configs/puma/test2_table_contact.yaml"), "-o",
                      (dir / "run.h5").string(), "--set", "environment.type=ring"},
                     dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("environment.type: ring is planar (m = 2), but the arm's task has 3 "
                       "coordinates"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(produced_files(dir).empty());
}

}  // namespace
