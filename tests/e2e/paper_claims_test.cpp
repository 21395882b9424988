// The paper's two tests run from the shipped configs through aic-sim, against the claims listed
// in the reading notes of the paper (numbered 1-5 there).
#include <gtest/gtest.h>

#include <cmath>

#include "e2e_support.hpp"

namespace {

using namespace e2e;

// Runs a shipped config once per test binary and keeps its trace.
const aic::io::TraceFile& trace(const std::string& config_path, const std::string& name) {
  static std::map<std::string, aic::io::TraceFile> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    const auto dir = temp_dir("paper-" + name);
    const auto out = dir / (name + ".h5");
    const auto r = run({config(config_path), "-o", out.string()}, dir);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    it = cache.emplace(name, aic::io::TraceFile(out)).first;
  }
  return it->second;
}

const aic::io::TraceFile& test1() {
  return trace("configs/paper/test1_unconstrained.yaml", "test1");
}
const aic::io::TraceFile& test2() {
  return trace("configs/paper/test2_ring_contact.yaml", "test2");
}
// Test 2 read with the probable misprint corrected: the circle starts at its bottom, next to x(0).
const aic::io::TraceFile& test2_bottom_start() {
  return trace("configs/paper/test2_misprint_bottom_start.yaml", "test2-bottom-start");
}

// Column c of an N×k dataset.
std::vector<double> column(const aic::io::DatasetData& d, std::size_t c) {
  std::vector<double> out;
  const std::size_t k = d.shape.at(1);
  for (std::size_t i = c; i < d.values.size(); i += k) out.push_back(d.values[i]);
  return out;
}

TEST(PaperTest1EndToEnd, Claim1ImpedanceErrorEqualsTrackingErrorAndSettlesNearZero) {
  const auto& f = test1();
  EXPECT_EQ(f.attribute("status"), "completed");
  EXPECT_EQ(f.read("/error/impedance").values, f.read("/error/tracking").values);  // f_e ≡ 0
  EXPECT_LT(summary(f, "rms_impedance_error_last_quarter"), 3e-3);  // measured 1.69e-3 m
  EXPECT_LT(summary(f, "max_impedance_error_last_quarter"), 6e-3);  // measured 3.7e-3 m
  // A short transient: from 0.11 m at t = 0 to below 1 cm within 1 s.
  const auto t = f.read("/time").values;
  const auto xi = f.read("/error/impedance");
  const auto x1 = column(xi, 0), x2 = column(xi, 1);
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= 1.0) {
      ASSERT_LT(std::hypot(x1[i], x2[i]), 1e-2) << "t = " << t[i];
    }
  }
}

TEST(PaperTest1EndToEnd, Claim2KinematicEstimatesConvergeAndDynamicOnesStayBounded) {
  const auto& f = test1();
  EXPECT_LT(summary(f, "kinematic_estimate_error_norm"), 1e-4);  // from [0.5, 0.6] to [0.45, 0.45]
  const auto d = f.read("/estimate/dynamic").values;
  double largest = 0.0;
  for (double v : d) largest = std::max(largest, std::fabs(v));
  // Measured 118.606 (θ̂d1 at t = 0.024 s), a peak that scales with Γ_d (halved: 60.3, doubled:
  // 235.3). ±2 %: builds move the estimates by about 1e-9 relative (tests/golden/tolerances.yaml).
  EXPECT_NEAR(largest, 118.606, 0.02 * 118.606);
  // Settled, not converged to θd: the last second moves θ̂d4 by less than 1 % while it stays
  // more than 5 N m away from the true 38.465 N m.
  const auto th4 = column(f.read("/estimate/dynamic"), 3);
  const std::size_t n = th4.size(), last_second = 1000;
  EXPECT_LT(std::fabs(th4[n - 1] - th4[n - 1 - last_second]), 0.01 * std::fabs(th4[n - 1]));
  EXPECT_GT(std::fabs(th4.back() - 38.465), 5.0);
}

TEST(PaperTest2EndToEnd, Claim3TrackingErrorStaysWhileImpedanceErrorGoesToZero) {
  const auto& f = test2();
  EXPECT_EQ(f.attribute("status"), "completed");
  // The ring at 0.24 m holds the arm 1 cm short of the 0.25 m desired circle.
  EXPECT_NEAR(summary(f, "rms_tracking_error_last_quarter"), 0.01, 1e-3);  // measured 9.89e-3 m
  EXPECT_LT(summary(f, "rms_impedance_error_last_quarter"), 2e-3);         // measured 1.04e-3 m
}

TEST(PaperTest2EndToEnd, Claim4EndEffectorFollowsTheRingAndTheForceIsContinuous) {
  const auto& f = test2();
  const auto t = f.read("/time").values;
  const auto x = f.read("/task/position"), fe = f.read("/contact/force");
  const auto x1 = column(x, 0), x2 = column(x, 1), f1 = column(fe, 0), f2 = column(fe, 1);
  double max_jump = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < 2.0)
      continue;  // the approach: the arm starts 0.35 m from x_d(0) and leaves the ring
    const double radius = std::hypot(x1[i] - 0.5, x2[i] + 0.4);
    ASSERT_GT(radius, 0.24) << "lost contact at t = " << t[i];
    ASSERT_LT(radius, 0.2405) << "t = " << t[i];
    if (i > 0) max_jump = std::max(max_jump, std::hypot(f1[i] - f1[i - 1], f2[i] - f2[i - 1]));
  }
  EXPECT_LT(max_jump, 0.5);  // N per 1 ms sample
  // In contact most of the run, but not the whole of it: the first second is a free approach.
  EXPECT_GT(summary(f, "contact_fraction"), 0.9);  // measured 0.953
  EXPECT_LT(summary(f, "contact_fraction"), 1.0);
}

TEST(PaperTest2EndToEnd, Claim5EstimatesStayBounded) {
  const auto& f = test2();
  // The largest |θ̂| seen, measured: θ̂d1 = 1451.25 at t = 0.174 s (Γ_d1 = 30000; with Γ_d1
  // doubled the run completes with 2061.6, with all of Γ_d doubled it diverges) and θ̂k1 = 0.7469 m
  // at t = 0.414 s.
  // ±2 %: builds move the estimates by about 1e-9 relative (tests/golden/tolerances.yaml).
  for (const auto& [d, measured] :
       {std::pair{"/estimate/kinematic", 0.74689}, std::pair{"/estimate/dynamic", 1451.25}}) {
    double largest = 0.0;
    for (double v : f.read(d).values) largest = std::max(largest, std::fabs(v));
    EXPECT_NEAR(largest, measured, 0.02 * measured) << d;
  }
  EXPECT_LT(summary(f, "kinematic_estimate_error_norm"), 0.02);  // measured 0.0118 m
}

// The same claims for the reading of Test 2 whose circle starts below x_o, 1 cm from x(0).
TEST(PaperTest2BottomStartEndToEnd, Claim3TrackingErrorStaysWhileImpedanceErrorGoesToZero) {
  const auto& f = test2_bottom_start();
  EXPECT_EQ(f.attribute("status"), "completed");
  EXPECT_NEAR(summary(f, "rms_tracking_error_last_quarter"), 0.01, 1e-3);  // measured 9.94e-3 m
  EXPECT_LT(summary(f, "rms_impedance_error_last_quarter"), 1.5e-3);       // measured 0.82e-3 m
}

TEST(PaperTest2BottomStartEndToEnd, Claim4InContactDuringTheWholeMovementWithAContinuousForce) {
  const auto& f = test2_bottom_start();
  const auto t = f.read("/time").values;
  const auto x = f.read("/task/position"), fe = f.read("/contact/force");
  const auto x1 = column(x, 0), x2 = column(x, 1), f1 = column(fe, 0), f2 = column(fe, 1);
  ASSERT_EQ(t.front(), 0.0);
  double max_jump = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) {  // x(0) lies exactly on the surface, f_e(0) = 0
    const double radius = std::hypot(x1[i] - 0.5, x2[i] + 0.4);
    ASSERT_GT(radius, 0.24) << "lost contact at t = " << t[i];
    ASSERT_LT(radius, t[i] < 0.1 ? 0.2415 : 0.2405) << "t = " << t[i];  // measured 0.24127, 0.24046
    max_jump = std::max(max_jump, std::hypot(f1[i] - f1[i - 1], f2[i] - f2[i - 1]));
  }
  EXPECT_LT(max_jump, 0.5);  // N per 1 ms sample, from the start on; measured 0.29 N
  // Every step but the first, which starts on the surface (measured 0.999998 of the time).
  EXPECT_GT(summary(f, "contact_fraction"), 1.0 - 1e-5);
}

TEST(PaperTest2BottomStartEndToEnd, Claim5EstimatesStayBoundedWithoutATransient) {
  const auto& f = test2_bottom_start();
  double largest = 0.0;
  for (double v : f.read("/estimate/dynamic").values) largest = std::max(largest, std::fabs(v));
  EXPECT_LT(largest, 60.0);  // measured 33.1 (θ̂d4); as printed, 1451 (θ̂d1 in the first second)
  EXPECT_LT(summary(f, "kinematic_estimate_error_norm"), 0.02);  // measured 0.0095 m
  EXPECT_LT(summary(f, "saturation_fraction"), 1e-3);            // measured 7.9e-5
}

TEST(PaperTest2BottomStartVariants, BilateralLawAndPositiveElbowComplete) {
  // Never inside the ring, the bilateral law (42) as printed gives the unilateral run: they differ
  // only by the rounding of x(0) on the surface (f_e(0) = 5.6e-13 N instead of 0).
  const auto dir = temp_dir("bottom-variants");
  const auto bilateral = dir / "bilateral.h5", positive = dir / "positive.h5";
  const std::string cfg = config("configs/paper/test2_misprint_bottom_start.yaml");
  auto r = run({cfg, "-o", bilateral.string(), "-q", "--set", "environment.law=bilateral"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const aic::io::TraceFile b(bilateral);
  EXPECT_EQ(b.attribute("status"), "completed");
  const auto xi_b = b.read("/error/impedance").values;
  const auto xi_u = test2_bottom_start().read("/error/impedance").values;
  ASSERT_EQ(xi_b.size(), xi_u.size());
  for (std::size_t i = 0; i < xi_b.size(); ++i) ASSERT_NEAR(xi_b[i], xi_u[i], 1e-12) << i;
  // The positive elbow, which diverges at t = 1.36 s as printed, completes.
  r = run({cfg, "-o", positive.string(), "-q", "--set", "arm.initial.elbow=positive"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const aic::io::TraceFile p(positive);
  EXPECT_EQ(p.attribute("status"), "completed");
  EXPECT_LT(summary(p, "rms_impedance_error_last_quarter"), 1.5e-3);  // measured 0.64e-3 m
  EXPECT_NEAR(summary(p, "rms_tracking_error_last_quarter"), 0.01, 1e-3);
  EXPECT_GT(summary(p, "contact_fraction"), 0.99);  // measured 0.998: off for 45 ms near t = 0.1 s
}

TEST(PaperVariants, BilateralRingLawAsPrintedDivergesInTheFirstTenthOfASecond) {
  // The printed law (42) pulls the arm outwards wherever it is inside the ring; with the paper's
  // start 0.35 m from x_d(0) the transient crosses the ring's interior and the run blows up.
  const auto dir = temp_dir("bilateral");
  const auto out = dir / "b.h5";
  const auto r =
      run({config("configs/paper/test2_bilateral_ring.yaml"), "-o", out.string(), "-q"}, dir);
  EXPECT_EQ(r.exit_code, 1);
  const aic::io::TraceFile f(out);
  EXPECT_EQ(f.attribute("status"), "diverged");
  EXPECT_LT(summary(f, "final_time"), 0.2);
}

TEST(PaperVariants, TanhPdAndIdealCaseComplete) {
  for (const char* c : {"configs/paper/test1_tanh_pd.yaml", "configs/paper/test1_ideal.yaml"}) {
    const auto dir = temp_dir("variant");
    const auto out = dir / "v.h5";
    const auto r = run({config(c), "-o", out.string(), "-q"}, dir);
    EXPECT_EQ(r.exit_code, 0) << c << ": " << r.err;
    const aic::io::TraceFile f(out);
    EXPECT_LT(summary(f, "rms_impedance_error_last_quarter"), 3e-3) << c;
  }
}

}  // namespace

namespace {

TEST(ExampleScenarios, WallSetpointRegulatesAgainstTheWall) {
  const auto dir = e2e::temp_dir("wall");
  const auto out = dir / "w.h5";
  const auto r =
      e2e::run({e2e::config("configs/examples/wall_setpoint.yaml"), "-o", out.string(), "-q"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const aic::io::TraceFile f(out);
  EXPECT_LT(e2e::summary(f, "rms_impedance_error_last_quarter"), 2e-3);  // measured 0.51 mm
  // At rest against the wall at x1 = 0.6 m, 2 cm short of the set point.
  EXPECT_NEAR(e2e::summary(f, "rms_tracking_error_last_quarter"), 0.02, 2e-3);  // measured 19.4 mm
  EXPECT_GT(e2e::summary(f, "contact_fraction"), 0.8);
}

TEST(ExampleScenarios, HorizontalArmRunsTheSameControllerWithThreeDynamicParameters) {
  const auto dir = e2e::temp_dir("horizontal");
  const auto out = dir / "h.h5";
  const auto r = e2e::run(
      {e2e::config("configs/examples/horizontal_arm_ring.yaml"), "-o", out.string(), "-q"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const aic::io::TraceFile f(out);
  EXPECT_EQ(f.read("/estimate/dynamic").shape.at(1), 3u);
  EXPECT_EQ(f.read("/summary/final_dynamic_estimate").shape, std::vector<std::size_t>{3});
  // Units of the arm's own θd (no N m gravity terms for p = 3).
  EXPECT_EQ(f.read("/estimate/dynamic").units, "N m s^2/rad");
  EXPECT_EQ(f.read("/summary/final_dynamic_estimate").units, "N m s^2/rad");
  EXPECT_EQ(f.read("/summary/max_abs_dynamic_estimate").shape, std::vector<std::size_t>{3});
  EXPECT_LT(e2e::summary(f, "rms_impedance_error_last_quarter"), 2e-3);         // measured 0.54 mm
  EXPECT_NEAR(e2e::summary(f, "rms_tracking_error_last_quarter"), 0.01, 1e-3);  // held by the ring
}

}  // namespace
