// The run status `singular`: the matrices the law inverts (Ĵ, and M − M̂ + M̂0 with the exact
// acceleration) checked against the threshold of model/singularity.hpp, on both sides of it,
// and a run that ends with the status, the time and the matrix named.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "aic/model/singularity.hpp"
#include "aic/simulation/paper_tests.hpp"
#include "aic/simulation/run.hpp"
#include "aic/simulation/sampled_loop.hpp"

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
  sig.law.configuration = Arm{}.configure(simulation::paper::test1_initial_joints());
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
  sig.law.configuration = Arm{}.configure(simulation::paper::test1_initial_joints());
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
// the run ends singular. The arm swings through the stretched posture inside the step from
// t = 0.4881 s (|sin q2| = 3.3e-4 at its start, far above the threshold): the run ends at that
// passage. Before the sign of det Ĵ was watched it stepped over it and ended later, at the
// threshold, after the law had applied the torques of the far side.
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
  EXPECT_NEAR(result.final_time, 0.4881, 1e-12);
  EXPECT_NE(result.message.find("passed through a singular matrix between t = 0.4881 s and t = "
                                "0.48815 s (step 4881)"),
            std::string::npos)
      << result.message;
  EXPECT_TRUE(rec.states.back().allFinite());
  EXPECT_LT(std::fabs(std::sin(rec.states.back()[1])), 1e-3);  // q2 near 0: stretched
}

// The sign test of a passage through a singular matrix: det just positive, zero, just negative
// after a positive one (and the mirror), and NaN never judged.
TEST(SingularPassage, OppositeSignsAtTheEdges) {
  const double tiny = std::numeric_limits<double>::denorm_min();
  EXPECT_FALSE(model::opposite_signs(1.0, tiny));
  EXPECT_TRUE(model::opposite_signs(1.0, 0.0));
  EXPECT_TRUE(model::opposite_signs(1.0, -0.0));
  EXPECT_TRUE(model::opposite_signs(1.0, -tiny));
  EXPECT_FALSE(model::opposite_signs(-1.0, -tiny));
  EXPECT_TRUE(model::opposite_signs(-1.0, 0.0));
  EXPECT_TRUE(model::opposite_signs(-1.0, tiny));
  EXPECT_FALSE(model::opposite_signs(0.0, 1.0));  // a zero start is the singular check's
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(model::opposite_signs(nan, -1.0));
  EXPECT_FALSE(model::opposite_signs(1.0, nan));
}

// The run loop's watch over det Ĵ from one step's start to the next: every sign change is a
// passage, the first one kept with both determinants and times, within a step that moved no
// joint by a radian (just inside: 0.999 rad counts; on it and beyond: an unresolved jump of a
// diverging run, which the divergence check reports).
TEST(SingularPassage, WatchCountsSignChangesOfResolvedStepsAndKeepsTheFirst) {
  const Loop loop = simulation::paper::test1();
  simulation::StageDerivative<const Loop> f(loop);
  std::vector<Loop::State> states(8, Loop::State::Zero());
  const std::vector<double> dets = {0.3, 0.2, -0.1, -0.2, 0.0, 0.1, -0.1, 0.1};
  for (std::size_t i = 0; i < states.size(); ++i) states[i][1] = 0.01 * static_cast<double>(i);
  states[6][1] = states[5][1] + 0.999;  // a passage, just inside the resolved move
  states[7][1] = states[6][1] + 1.0;    // a sign change on the limit: not counted
  for (std::size_t i = 0; i < states.size(); ++i) {
    f.start(dets[i], 0.1 * static_cast<double>(i), states[i], states[i == 0 ? 0 : i - 1]);
  }
  EXPECT_EQ(f.passages(), 3);  // + to −, − to 0, + to − (0 to + is not one)
  EXPECT_EQ(f.first_passage().before, 0.2);
  EXPECT_EQ(f.first_passage().before_time, 0.1);
  EXPECT_EQ(f.first_passage().after, -0.1);
  EXPECT_EQ(f.first_passage().after_time, 0.2);
}

// Test 1's arm with q2(0) = 0.01 rad, moving at q̇2 = −100 rad/s: at h = 1 ms the RK4 stage at
// t + h/2 has q2 = −0.04, past the stretched arm, although Ĵ at the step's start is regular
// (relative determinant 4e-3). The run ends `singular` at t = 0 with the two determinants named,
// instead of stepping over an infinite torque. At q̇2 = −5 rad/s no stage reaches q2 = 0.
TEST(SingularPassage, ContinuousRunEndsSingularAtASignChangeInsideOneStep) {
  const Loop loop = simulation::paper::test1();
  simulation::RunOptions opt;
  opt.duration = 1e-3;
  opt.time_step = 1e-3;
  opt.decimation = 1;
  Recorder rec;
  const auto crossing =
      simulation::simulate(loop, loop.initial_state({0.3, 0.01}, {0.0, -100.0}), opt, rec);
  ASSERT_EQ(crossing.status, simulation::RunStatus::kSingular) << crossing.message;
  EXPECT_EQ(crossing.steps, 0);
  EXPECT_EQ(crossing.final_time, 0.0);
  EXPECT_EQ(crossing.message.rfind("the estimated Jacobian \u0134 = J(q; \u03b8\u0302k) passed "
                                   "through a singular matrix between t = 0 s and t = 0.0005 s "
                                   "(step 0): det \u0134 = 0.00299",
                                   0),
            0u)
      << crossing.message;
  EXPECT_NE(crossing.message.find("the trace ends at t = 0 s"), std::string::npos);
  ASSERT_EQ(rec.states.size(), 1u);
  EXPECT_EQ(rec.states.back()[1], 0.01);  // the step's start, not a state past the crossing

  Recorder slow;
  const auto regular =
      simulation::simulate(loop, loop.initial_state({0.3, 0.01}, {0.0, -5.0}), opt, slow);
  EXPECT_EQ(regular.status, simulation::RunStatus::kCompleted) << regular.message;
  EXPECT_EQ(regular.steps, 1);
  EXPECT_GT(slow.states.back()[1], 0.0);
}

double metric(const simulation::RunResult& r, const std::string& name) {
  for (const auto& m : r.summary)
    if (m.name == name) return m.values.at(0);
  ADD_FAILURE() << "no metric " << name;
  return std::numeric_limits<double>::quiet_NaN();
}

// The sampled controller (T_s = 1 ms) samples q2 = 0.05 rad at t = 0 and about −0.05 rad at
// t = 1 ms: it never evaluates the singular Ĵ between them and the run goes on; the summary counts
// the passage. The continuous loop from the same state ends `singular`.
TEST(SingularPassage, SampledRunCountsThePassagesBetweenSamples) {
  const Loop loop = simulation::paper::test1();
  simulation::RunOptions opt;
  opt.duration = 1.5e-3;
  opt.time_step = 1e-4;
  opt.decimation = 1;
  simulation::SampledLoop<Arm> digital(loop, opt.time_step, 10, 0);
  Recorder rec;
  const auto once =
      simulation::simulate(digital, digital.initial_state({0.3, 0.05}, {0.0, -100.0}), opt, rec);
  ASSERT_EQ(once.status, simulation::RunStatus::kCompleted) << once.message;
  EXPECT_EQ(metric(once, "singular_jacobian_passages"), 1.0);
  EXPECT_LT(rec.states.back()[1], -0.04);

  // Within the first sample period only: no sample on the other side, no passage.
  opt.duration = 0.9e-3;
  simulation::SampledLoop<Arm> short_run(loop, opt.time_step, 10, 0);
  Recorder none;
  const auto before = simulation::simulate(
      short_run, short_run.initial_state({0.3, 0.05}, {0.0, -100.0}), opt, none);
  ASSERT_EQ(before.status, simulation::RunStatus::kCompleted) << before.message;
  EXPECT_EQ(metric(before, "singular_jacobian_passages"), 0.0);

  opt.duration = 1.5e-3;
  Recorder continuous;
  const auto ended =
      simulation::simulate(loop, loop.initial_state({0.3, 0.05}, {0.0, -100.0}), opt, continuous);
  EXPECT_EQ(ended.status, simulation::RunStatus::kSingular) << ended.message;
  for (const auto& m : ended.summary) EXPECT_NE(m.name, "singular_jacobian_passages");
}

// An arm model without an exact check of M(q; θd) over every q: the run loop checks M̂0 and the
// plant's M at every instant instead. Planar2R without its inertia_definiteness.
struct WithoutExactInertiaCheck : model::Planar2R {
  static void inertia_definiteness() = delete;
};
static_assert(model::ArmModel<WithoutExactInertiaCheck>);
static_assert(!model::ExactInertiaCheck<WithoutExactInertiaCheck>);
static_assert(model::ExactInertiaCheck<model::Planar2R>);

TEST(SingularPassage, WithoutAnExactCheckTheInitialAndPlantInertiaAreCheckedAtRunTime) {
  using Other = WithoutExactInertiaCheck;
  using OtherLoop = simulation::ClosedLoop<Other>;
  auto c = simulation::paper::test1_controller();
  // The θ̂d(0): det M̂0 = 0.01 − 0.0225 cos² q2, zero at |cos q2| = 2/3.
  c.initial_dynamic_estimate << 0.2, 0.15, 0.1, 30.0, 1.0;
  // Only what singular_matrix reads: the estimates and the (filtered) acceleration source.
  control::ControllerParameters<Other> oc;
  oc.initial_kinematic_estimate = c.initial_kinematic_estimate;
  oc.initial_dynamic_estimate = c.initial_dynamic_estimate;
  model::Plant<Other> plant;
  const auto paper_plant = simulation::paper::plant();
  plant.kinematic_parameters = paper_plant.kinematic_parameters;
  plant.dynamic_parameters = paper_plant.dynamic_parameters;
  plant.torque_limits = paper_plant.torque_limits;
  const OtherLoop other(plant, oc, environment::FreeSpace{}, simulation::paper::test1_path());
  const Loop planar(simulation::paper::plant(), c, environment::FreeSpace{},
                    simulation::paper::test1_path());
  auto signals_for = [&]<class L>(std::type_identity<L>, double q2) {
    typename L::Signals sig;
    sig.q = Eigen::Vector2d(0.3, q2);
    sig.law.configuration = Arm{}.configure(sig.q);
    sig.law.estimated_jacobian = Eigen::Matrix2d::Identity();
    sig.law.initial_inertia = Arm{}.inertia(sig.law.configuration, c.initial_dynamic_estimate);
    return sig;
  };
  auto signals_at = [&](double q2) { return signals_for(std::type_identity<OtherLoop>{}, q2); };
  const double edge = std::acos(2.0 / 3.0);
  EXPECT_FALSE(other.singular_matrix(signals_at(1.5707963267948966)).has_value());
  const auto s = other.singular_matrix(signals_at(edge));
  ASSERT_TRUE(s.has_value());
  EXPECT_NE(std::string(s->matrix).find("M\u0302\u2080"), std::string::npos) << s->matrix;
  // Planar2R has the exact check (the loader refuses this θ̂d(0)): no run-time verdict on M̂0.
  EXPECT_FALSE(planar.singular_matrix(signals_for(std::type_identity<Loop>{}, edge)).has_value());
  // The plant's M: a θd singular at q2 = 0 (θd1 θd3 − θd3² − θd2² = 0).
  model::Plant<Other> singular_plant = plant;
  singular_plant.dynamic_parameters << 2.0, 1.0, 1.0, 38.465, 1.825;
  auto regular = oc;
  regular.initial_dynamic_estimate << 2.0, 0.15, 0.15, 30.0, 1.0;
  const OtherLoop flawed(singular_plant, regular, environment::FreeSpace{},
                         simulation::paper::test1_path());
  auto sig = signals_at(0.0);
  sig.law.initial_inertia = Arm{}.inertia(sig.law.configuration, regular.initial_dynamic_estimate);
  const auto p = flawed.singular_matrix(sig);
  ASSERT_TRUE(p.has_value());
  EXPECT_NE(std::string(p->matrix).find("plant's inertia"), std::string::npos) << p->matrix;
  EXPECT_FALSE(flawed.singular_matrix(signals_at(1.0)).has_value());
}

}  // namespace
