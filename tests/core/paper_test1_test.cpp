// The paper's Test 1 built in code, against claims 1 and 2 of the reading notes.
#include <gtest/gtest.h>

#include "aic/simulation/paper_tests.hpp"
#include "aic/simulation/run.hpp"

namespace {

using namespace aic;
using Loop = simulation::ClosedLoop<model::Planar2R>;

struct MaxAfter {
  double from;
  double max_error = 0.0, max_dynamic_estimate = 0.0;
  void sample(const Loop::State& s, const Loop::Signals& sig) {
    using L = Loop::ControllerLayout;
    max_dynamic_estimate =
        std::max(max_dynamic_estimate,
                 s.segment<5>(Loop::kController + L::kDynamicEstimate).cwiseAbs().maxCoeff());
    if (sig.time >= from) max_error = std::max(max_error, sig.law.impedance_error.norm());
  }
  void progress(double) {}
};

const simulation::RunResult& test1_result(MaxAfter& obs) {
  static MaxAfter saved{15.0};
  static const simulation::RunResult result = [] {
    const Loop loop = simulation::paper::test1();
    simulation::RunOptions opt;
    opt.duration = 20.0;
    opt.time_step = 1e-4;
    opt.decimation = 10;
    return simulation::simulate(
        loop, loop.initial_state(simulation::paper::test1_initial_joints(), {0, 0}), opt, saved);
  }();
  obs = saved;
  return result;
}

double metric(const simulation::RunResult& r, const std::string& name, std::size_t i = 0) {
  for (const auto& m : r.summary)
    if (m.name == name) return m.values.at(i);
  ADD_FAILURE() << "no metric " << name;
  return 0.0;
}

TEST(PaperTest1, Claim1ImpedanceErrorSettlesToASmallNeighbourhoodOfZero) {
  MaxAfter obs{15.0};
  const auto& r = test1_result(obs);
  ASSERT_EQ(r.status, simulation::RunStatus::kCompleted) << r.message;
  // ξ̃ = x̃ in free space; the initial error is 0.11 m.
  EXPECT_EQ(metric(r, "rms_impedance_error"), metric(r, "rms_tracking_error"));
  EXPECT_LT(metric(r, "rms_impedance_error_last_quarter"), 3e-3);
  EXPECT_LT(obs.max_error, 6e-3);  // over t in [15, 20] s
}

TEST(PaperTest1, Claim2KinematicEstimatesConvergeToTheTrueLinkLengths) {
  MaxAfter obs{15.0};
  const auto& r = test1_result(obs);
  EXPECT_LT(metric(r, "kinematic_estimate_error_norm"), 1e-4);  // from [0.5, 0.6] to [0.45, 0.45]
}

TEST(PaperTest1, Claim2DynamicEstimatesStayBoundedAwayFromTheTrueValues) {
  MaxAfter obs{15.0};
  const auto& r = test1_result(obs);
  // The largest |θ̂d,i| seen: 118.606 (θ̂d1 at t = 0.024 s), a peak that scales with Γ_d (Γ_d
  // halved: 60.3, doubled: 235.3). ±2 %: builds move the estimates by about 1e-9 relative
  // (tests/golden/tolerances.yaml), so only a change of the adaptation moves it this far.
  EXPECT_NEAR(obs.max_dynamic_estimate, 118.606, 0.02 * 118.606);
  // They settle to values that depend on θ̂d(0), not to θd: θ̂d4 ends near 30, not 38.465.
  EXPECT_GT(std::fabs(metric(r, "final_dynamic_estimate", 3) - 38.465), 1.0);
}

}  // namespace
