// The run status `singular`: the matrices the law inverts (Ĵ, and M − M̂ + M̂0 with the exact
// acceleration) checked against the threshold of model/singularity.hpp, on both sides of it,
// and a run that ends with the status, the time and the matrix named.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "aic/model/singularity.hpp"
#include "aic/simulation/paper_tests.hpp"
#include "aic/simulation/run.hpp"

namespace {

using namespace aic;
using Arm = model::Planar2R;
using Loop = simulation::ClosedLoop<Arm>;

struct Recorder {
  std::vector<Loop::State> states;
  std::vector<Loop::Signals> samples;
  void sample(const Loop::State& s, const Loop::Signals& sig) {
    states.push_back(s);
    samples.push_back(sig);
  }
  void progress(double) {}
};

// diag(1, e) with relative determinant exactly 2e/(1 + e²) = rho (to rounding).
Eigen::Matrix2d with_relative_determinant(double rho) {
  const double e =
      rho / (1.0 + std::sqrt(1.0 - rho * rho));  // the small root, without cancellation
  return Eigen::Vector2d(1.0, e).asDiagonal();
}

constexpr double kThreshold = model::kSingularRelativeDeterminant;

TEST(Singular, ThresholdOnTheRelativeDeterminantOfTheEstimatedJacobian) {
  const Loop loop = simulation::paper::test1();
  Loop::Signals sig;
  sig.law.configuration = Arm::configure(simulation::paper::test1_initial_joints());
  for (double rho : {kThreshold * (1.0 + 1e-9), kThreshold * 2.0, 0.5}) {
    sig.law.estimated_jacobian = with_relative_determinant(rho);
    EXPECT_NEAR(model::relative_determinant<2>(sig.law.estimated_jacobian), rho, 1e-14 * rho);
    EXPECT_FALSE(loop.singular_matrix(sig).has_value()) << "just inside: " << rho;
  }
  for (double rho : {kThreshold * (1.0 - 1e-9), kThreshold / 2.0}) {
    sig.law.estimated_jacobian = with_relative_determinant(rho);
    const auto s = loop.singular_matrix(sig);
    ASSERT_TRUE(s.has_value()) << "just outside: " << rho;
    EXPECT_NE(std::string(s->matrix).find("\u0134"), std::string::npos);
    EXPECT_NEAR(s->relative_determinant, rho, 1e-14 * rho);
  }
  // The measure is scale-free: a huge or a tiny Ĵ of the same shape gets the same verdict.
  sig.law.estimated_jacobian = 1e150 * with_relative_determinant(kThreshold * (1.0 - 1e-9));
  EXPECT_TRUE(loop.singular_matrix(sig).has_value());
  sig.law.estimated_jacobian = 1e-150 * with_relative_determinant(kThreshold * (1.0 + 1e-9));
  EXPECT_FALSE(loop.singular_matrix(sig).has_value());
  // A non-finite Ĵ is the divergence check's, not a singularity.
  sig.law.estimated_jacobian << std::nan(""), 1.0, 0.0, 1.0;
  EXPECT_FALSE(loop.singular_matrix(sig).has_value());
}

// The per-step shortcut: it says "regular" only where the relative determinant is above the
// threshold, and does say it just above its own margin of twice the threshold.
TEST(Singular, ClearlyRegularShortcutNeverCallsASingularMatrixRegular) {
  for (double scale : {1.0, 1e-130, 1e130}) {
    EXPECT_TRUE(model::clearly_regular<2>(
        Eigen::Matrix2d(scale * with_relative_determinant(2.0 * kThreshold * (1.0 + 1e-9)))))
        << "just above the margin, scale " << scale;
    // On the margin itself rounding decides, and either answer is right (2k > k).
    for (double rho :
         {2.0 * kThreshold * (1.0 - 1e-9), kThreshold, kThreshold * (1.0 - 1e-9), 0.0}) {
      EXPECT_FALSE(
          model::clearly_regular<2>(Eigen::Matrix2d(scale * with_relative_determinant(rho))))
          << "below the margin: " << rho << ", scale " << scale;
    }
  }
  // Far from the range where its products are exact enough: the full measure decides.
  for (double scale : {1e-150, 1e150})
    EXPECT_FALSE(model::clearly_regular<2>(Eigen::Matrix2d(scale * Eigen::Matrix2d::Identity())));
  Eigen::Matrix2d bad;
  bad << std::nan(""), 1.0, 0.0, 1.0;
  EXPECT_FALSE(model::clearly_regular<2>(bad));
  bad << std::numeric_limits<double>::infinity(), 1.0, 0.0, 1.0;
  EXPECT_FALSE(model::clearly_regular<2>(bad));
  // Random matrices around the threshold, rotated and scaled: never regular by the shortcut
  // and singular by the measure.
  std::uint64_t seed = 12345;
  auto uniform = [&seed] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) * 0x1.0p-53;
  };
  int shortcut = 0;
  for (int i = 0; i < 20000; ++i) {
    const double rho = kThreshold * std::pow(10.0, 2.0 * uniform() - 0.5);
    const double angle = 6.283185307179586 * uniform();
    Eigen::Matrix2d rotation;
    rotation << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    const Eigen::Matrix2d a =
        std::pow(10.0, 200.0 * uniform() - 100.0) * rotation * with_relative_determinant(rho);
    if (model::clearly_regular<2>(a)) {
      ++shortcut;
      EXPECT_GE(model::relative_determinant<2>(a), kThreshold) << a;
    }
  }
  EXPECT_GT(shortcut, 1000);
}

TEST(Singular, ThresholdOnTheExactAccelerationLoopMatrixOnlyInThatMode) {
  auto c = simulation::paper::test1_controller();
  c.acceleration_source = control::AccelerationSource::kExact;
  const Loop exact(simulation::paper::plant(), c, environment::FreeSpace{},
                   simulation::paper::test1_path());
  const Loop filtered = simulation::paper::test1();
  Loop::Signals sig;
  sig.law.configuration = Arm::configure(simulation::paper::test1_initial_joints());
  sig.law.estimated_jacobian = Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d m = exact.physical_plant().inertia(sig.law.configuration);
  // D = M̂ − M̂0 chosen so that M − D has the wanted relative determinant.
  sig.law.acceleration_gain = m - with_relative_determinant(kThreshold * (1.0 + 1e-9));
  EXPECT_FALSE(exact.singular_matrix(sig).has_value());
  sig.law.acceleration_gain = m - with_relative_determinant(kThreshold * (1.0 - 1e-6));
  const auto s = exact.singular_matrix(sig);
  ASSERT_TRUE(s.has_value());
  EXPECT_NE(std::string(s->matrix).find("exact-acceleration"), std::string::npos) << s->matrix;
  // The filtered loop never solves that system: no verdict on it.
  EXPECT_FALSE(filtered.singular_matrix(sig).has_value());
}

// Ĵ singular from the start: the stretched arm (q2 = 0) makes J(q; θ̂k) singular for any θ̂k.
TEST(Singular, RunEndsAtTheSingularInstantWithTheMatrixNamedAndTheStateFinite) {
  const Loop loop = simulation::paper::test1();
  simulation::RunOptions opt;
  opt.duration = 1.0;
  opt.time_step = 1e-3;
  opt.decimation = 100;
  Recorder rec;
  const auto result = simulation::simulate(loop, loop.initial_state({0.3, 0.0}, {0, 0}), opt, rec);
  ASSERT_EQ(result.status, simulation::RunStatus::kSingular) << result.message;
  EXPECT_EQ(std::string(simulation::to_string(result.status)), "singular");
  EXPECT_EQ(result.final_time, 0.0);
  EXPECT_EQ(result.steps, 0);
  EXPECT_EQ(result.message.rfind("the estimated Jacobian \u0134 = J(q; \u03b8\u0302k) is singular "
                                 "at t = 0 s (step 0): [",
                                 0),
            0u)
      << result.message;
  EXPECT_NE(result.message.find("the trace ends at t = 0 s"), std::string::npos);
  ASSERT_EQ(rec.samples.size(), 1u);  // the singular instant is logged, nothing after it
  EXPECT_TRUE(rec.states.back().allFinite());
}

// Through the workspace boundary: a set point out of reach (1 m from the base, the arm reaches
// 0.9 m) stretches the arm until Ĵ is singular; with saturated torques the state stays finite and
// the run ends singular.
TEST(Singular, SetPointOutOfReachEndsTheRunSingularBeforeANonFiniteState) {
  const Loop loop(simulation::paper::plant(), simulation::paper::test1_controller(),
                  environment::FreeSpace{}, path::SetPoint{Eigen::Vector2d(0.0, -1.0)});
  simulation::RunOptions opt;
  opt.duration = 5.0;
  opt.time_step = 1e-4;
  opt.decimation = 1000;
  Recorder rec;
  const auto result = simulation::simulate(
      loop, loop.initial_state(simulation::paper::test1_initial_joints(), {0, 0}), opt, rec);
  ASSERT_EQ(result.status, simulation::RunStatus::kSingular) << result.message;
  EXPECT_GT(result.final_time, 0.5);
  EXPECT_LT(result.final_time, opt.duration);
  EXPECT_TRUE(rec.states.back().allFinite());
  EXPECT_LT(std::fabs(std::sin(rec.states.back()[1])), 1e-4);  // q2 near 0: stretched
}

}  // namespace
