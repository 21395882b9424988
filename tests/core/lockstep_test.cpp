// Points in lockstep (simulation/lockstep.hpp) against each point run alone (simulation::simulate):
// the same result, bit for bit, for every point of a family, whatever the others do (diverge,
// pass through a singular Ĵ, saturate, touch the surface, leave the dead zone), for lane counts
// 2, 4 and 8 and for groups smaller than the lane count.

#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "aic/model/planar2r_horizontal.hpp"
#include "aic/simulation/lockstep.hpp"
#include "aic/simulation/paper_tests.hpp"

namespace {

using namespace aic;
using simulation::ClosedLoop;

// Every sample's state and the signals the traces and the summary read, as bits.
template <class Arm>
struct Recorder {
  std::vector<std::uint64_t> bits;
  std::vector<double> progress_times;
  template <class State, class Signals>
  void sample(const State& s, const Signals& sig) {
    auto add = [&](const auto& v) {
      for (Eigen::Index i = 0; i < v.size(); ++i)
        bits.push_back(std::bit_cast<std::uint64_t>(v.coeff(i)));
    };
    bits.push_back(std::bit_cast<std::uint64_t>(sig.time));
    add(s);
    add(sig.acceleration);
    add(sig.acceleration_used);
    add(sig.x);
    add(sig.xd);
    add(sig.contact.force);
    add(sig.torque_command);
    add(sig.torque);
    add(sig.law.impedance_error);
    add(sig.law.impedance_error_rate);
    add(sig.law.potential_gradient);
    add(sig.law.estimated_jacobian);
    add(sig.law.acceleration_gain);
    add(sig.law.kinematic_estimate_rate);
    bits.push_back(sig.saturated ? 1 : 0);
    bits.push_back(sig.contact.inside ? 1 : 0);
    bits.push_back(sig.contact.in_contact ? 1 : 0);
    bits.push_back(sig.law.adapting ? 1 : 0);
    const auto& k = sig.law.configuration;
    for (double v : {k.s1, k.c1, k.s2, k.c2, k.s12, k.c12})
      bits.push_back(std::bit_cast<std::uint64_t>(v));
  }
  void progress(double t) { progress_times.push_back(t); }
};

template <class Arm>
void expect_same(const simulation::RunResult& alone, const simulation::RunResult& lane,
                 const Recorder<Arm>& a, const Recorder<Arm>& b, const std::string& what) {
  EXPECT_EQ(simulation::to_string(alone.status), simulation::to_string(lane.status)) << what;
  EXPECT_EQ(alone.message, lane.message) << what;
  EXPECT_EQ(alone.steps, lane.steps) << what;
  EXPECT_EQ(std::bit_cast<std::uint64_t>(alone.final_time),
            std::bit_cast<std::uint64_t>(lane.final_time))
      << what;
  ASSERT_EQ(alone.summary.size(), lane.summary.size()) << what;
  for (std::size_t i = 0; i < alone.summary.size(); ++i) {
    const auto& m = alone.summary[i];
    EXPECT_EQ(m.name, lane.summary[i].name) << what;
    if (m.name == "wall_time" || m.name == "steps_per_second") continue;
    ASSERT_EQ(m.values.size(), lane.summary[i].values.size()) << what << " " << m.name;
    for (std::size_t c = 0; c < m.values.size(); ++c) {
      const double x = m.values[c], y = lane.summary[i].values[c];
      EXPECT_TRUE(std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y) ||
                  (std::isnan(x) && std::isnan(y)))
          << what << " " << m.name << "[" << c << "]: " << x << " alone, " << y << " in a lane";
    }
  }
  EXPECT_EQ(a.bits.size(), b.bits.size()) << what;
  std::size_t first = 0;
  while (first < std::min(a.bits.size(), b.bits.size()) && a.bits[first] == b.bits[first]) ++first;
  EXPECT_TRUE(a.bits == b.bits) << what << ": the samples differ from value " << first << " (of "
                                << a.bits.size() << ")";
  EXPECT_EQ(a.progress_times, b.progress_times) << what;
}

// Runs every loop alone and all of them in lockstep groups of at most W, and compares.
template <int W, class Arm>
void check_family(const std::vector<ClosedLoop<Arm>>& loops,
                  const std::vector<typename Arm::JointVector>& q0,
                  const simulation::RunOptions& options, const std::string& family,
                  const std::atomic<bool>* stop = nullptr) {
  const std::size_t n = loops.size();
  std::vector<Recorder<Arm>> alone(n), lanes(n);
  std::vector<simulation::RunResult> expected;
  for (std::size_t i = 0; i < n; ++i) {
    expected.push_back(simulation::simulate(loops[i],
                                            loops[i].initial_state(q0[i], Arm::JointVector::Zero()),
                                            options, alone[i], stop));
  }
  for (std::size_t first = 0; first < n; first += W) {
    std::vector<simulation::LockstepPoint<Arm, Recorder<Arm>>> points;
    for (std::size_t i = first; i < std::min(n, first + W); ++i) {
      points.push_back(
          {&loops[i], loops[i].initial_state(q0[i], Arm::JointVector::Zero()), &lanes[i]});
    }
    const auto results = simulation::simulate_lockstep<W, Arm, Recorder<Arm>>(
        std::span<const simulation::LockstepPoint<Arm, Recorder<Arm>>>(points), options, stop);
    ASSERT_EQ(results.size(), points.size());
    for (std::size_t i = first; i < std::min(n, first + W); ++i) {
      expect_same(expected[i], results[i - first], alone[i], lanes[i],
                  family + " point " + std::to_string(i) + " (W = " + std::to_string(W) + ")");
    }
  }
}

using Arm = model::Planar2R;

// Test 1 with its numbers varied: gains, the arm's parameters, friction, limits, estimates;
// the lower torque limits saturate more and more of the time.
std::vector<ClosedLoop<Arm>> test1_family(std::vector<Arm::JointVector>& q0) {
  std::vector<ClosedLoop<Arm>> loops;
  for (int i = 0; i < 7; ++i) {
    auto plant = simulation::paper::plant();
    auto c = simulation::paper::test1_controller();
    plant.dynamic_parameters[0] *= 1.0 + 0.03 * i;
    plant.kinematic_parameters[1] += 0.002 * i;
    plant.friction.viscous[0] *= 1.0 + 0.1 * i;
    plant.torque_limits[1] = 15.0 - 2.0 * i;
    c.proportional_gain *= 1.0 + 0.05 * i;
    c.derivative_gain[1] += 100.0 * i;
    c.initial_kinematic_estimate[0] -= 0.01 * i;
    c.kinematic_filter_cutoff += i;
    c.acceleration_filter_time_constant *= 1.0 + 0.1 * i;
    loops.emplace_back(plant, c, environment::FreeSpace{}, simulation::paper::test1_path());
    q0.push_back(simulation::paper::test1_initial_joints());
  }
  return loops;
}

// The ideal Test 1 (exact acceleration, no friction, no saturation) with points that end early:
// a passage of det Ĵ through zero within a step (Γ_d1 = 2·10⁵, Γ_k = 10⁴), a singular
// M − M̂ + M̂0 at a step's start (Γ_d1 = 10⁶) and a divergence (λ = 10⁶).
std::vector<ClosedLoop<Arm>> ideal_family(std::vector<Arm::JointVector>& q0) {
  std::vector<ClosedLoop<Arm>> loops;
  for (int i = 0; i < 7; ++i) {
    auto plant = simulation::paper::plant();
    plant.friction.enabled = false;
    plant.saturate_torque = false;
    auto c = simulation::paper::test1_controller();
    c.acceleration_source = control::AccelerationSource::kExact;
    c.initial_kinematic_estimate = plant.kinematic_parameters;
    c.kinematic_adaptation_gain.setZero();
    c.dynamic_adaptation_gain << 2.0, 0.00007, 0.008, 2.0, 0.015;  // configs/paper/test1_ideal
    c.proportional_gain *= 1.0 + 0.1 * i;
    if (i == 1) c.dynamic_adaptation_gain << 2e5, 0.007, 0.8, 200.0, 1.5;
    if (i == 2) c.dynamic_adaptation_gain << 1e6, 0.007, 0.8, 200.0, 1.5;
    if (i == 3) c.kinematic_filter_cutoff = 1e6;
    if (i == 4) c.kinematic_adaptation_gain.setConstant(1e4);
    loops.emplace_back(plant, c, environment::FreeSpace{}, simulation::paper::test1_path());
    q0.push_back(simulation::paper::test1_initial_joints());
  }
  return loops;
}

TEST(Lockstep, Test1FamilyEveryPointAsAlone) {
  std::vector<Arm::JointVector> q0;
  const auto loops = test1_family(q0);
  simulation::RunOptions options;
  options.duration = 0.6;
  options.time_step = 1e-4;
  options.decimation = 7;
  options.check_interval = 512;
  check_family<8>(loops, q0, options, "test1");
  check_family<4>(loops, q0, options, "test1");
  check_family<2>(loops, q0, options, "test1");
}

TEST(Lockstep, PointsThatEndLeaveTheirLanesAndTheOthersGoOn) {
  std::vector<Arm::JointVector> q0;
  const auto loops = ideal_family(q0);
  simulation::RunOptions options;
  options.duration = 0.6;
  options.time_step = 1e-4;
  options.decimation = 5;
  check_family<8>(loops, q0, options, "ideal");
  check_family<4>(loops, q0, options, "ideal");
}

TEST(Lockstep, TheFamiliesHaveTheStatusesTheyAreMeantToHave) {
  // The checks above are worth what their families cover: points that pass through a singular
  // Ĵ, meet a singular matrix, diverge or saturate, beside completed ones.
  simulation::RunOptions options;
  options.duration = 0.6;
  options.time_step = 1e-4;
  auto statuses = [&](const std::vector<ClosedLoop<Arm>>& loops,
                      const std::vector<Arm::JointVector>& q0, double* saturated) {
    std::string out;
    for (std::size_t i = 0; i < loops.size(); ++i) {
      Recorder<Arm> r;
      const auto res =
          simulate(loops[i], loops[i].initial_state(q0[i], Arm::JointVector::Zero()), options, r);
      out += std::string(out.empty() ? "" : " ") + simulation::to_string(res.status);
      for (const auto& m : res.summary)
        if (m.name == "saturation_fraction" && saturated != nullptr) saturated[i] = m.values[0];
    }
    return out;
  };
  std::vector<Arm::JointVector> q0;
  double saturated[7] = {};
  EXPECT_EQ(statuses(test1_family(q0), q0, saturated),
            "completed completed completed completed completed completed completed");
  EXPECT_GT(saturated[6], saturated[0]);
  EXPECT_GT(saturated[6], 0.01);
  q0.clear();
  EXPECT_EQ(statuses(ideal_family(q0), q0, nullptr),
            "completed singular singular diverged singular completed completed");
}

TEST(Lockstep, InterruptedPointsEndAtTheStepAloneWould) {
  std::vector<Arm::JointVector> q0;
  auto loops = test1_family(q0);
  loops.erase(loops.begin() + 3, loops.end());
  q0.erase(q0.begin() + 3, q0.end());
  simulation::RunOptions options;
  options.duration = 0.5;
  options.time_step = 1e-4;
  options.check_interval = 700;
  const std::atomic<bool> stop{true};
  check_family<4>(loops, q0, options, "interrupted", &stop);
}

// Test 2 on the ring: contact (unilateral and damped), the exact acceleration, the total Ĵ̇ q̇,
// and the robust options with values that differ per point (σ, d_0 zero in some lanes), the
// projection's bounds, and a point whose tip starts clear of the ring.
TEST(Lockstep, Test2RingRobustExactAsAlone) {
  for (const bool exact : {false, true}) {
    std::vector<ClosedLoop<Arm>> loops;
    std::vector<Arm::JointVector> q0;
    for (int i = 0; i < 6; ++i) {
      auto plant = simulation::paper::plant();
      auto c = simulation::paper::test2_controller();
      auto ring = simulation::paper::test2_ring();
      ring.radius += 0.003 * i;
      ring.stiffness *= 1.0 + 0.2 * i;
      ring.damping = i % 2 == 0 ? 0.0 : 5.0 * i;
      c.impedance_stiffness[0] += 10.0 * i;
      c.jacobian_rate = control::JacobianRate::kTotal;
      if (exact) c.acceleration_source = control::AccelerationSource::kExact;
      c.robust.dynamic.project = true;
      c.robust.dynamic.lower = Arm::DynamicParameters::Constant(-1e3);
      c.robust.dynamic.upper = Arm::DynamicParameters::Constant(1e3);
      c.robust.dynamic.upper[0] = 2.6 + 0.1 * i;
      c.robust.dynamic.lower[3] = 34.0 + i;  // θ̂d4(0) = 30: clamped at once
      c.robust.dynamic.leakage = i % 3 == 0 ? 0.0 : 0.01 * i;
      c.robust.dead_zone = i % 2 == 0 ? 0.0 : 0.002 * i;
      loops.emplace_back(plant, c, ring, simulation::paper::test2_path());
      q0.push_back(simulation::paper::test2_initial_joints());
    }
    simulation::RunOptions options;
    options.duration = 0.4;
    options.time_step = 5e-5;
    options.decimation = 10;
    check_family<4>(loops, q0, options, exact ? "test2 exact" : "test2");
    check_family<8>(loops, q0, options, exact ? "test2 exact" : "test2");
  }
}

// The printed, bilateral ring law pulls the tip into the surface: the points diverge, each at
// its own step, while the rest run on.
TEST(Lockstep, BilateralRingDivergesPointByPointAsAlone) {
  std::vector<ClosedLoop<Arm>> loops;
  std::vector<Arm::JointVector> q0;
  for (int i = 0; i < 5; ++i) {
    auto ring = simulation::paper::test2_ring(environment::ContactLaw::kBilateral);
    ring.stiffness -= 600.0 * i;
    auto c = simulation::paper::test2_controller();
    loops.emplace_back(simulation::paper::plant(), c, ring, simulation::paper::test2_path());
    q0.push_back(simulation::paper::test2_initial_joints());
  }
  simulation::RunOptions options;
  options.duration = 0.5;
  options.time_step = 5e-5;
  check_family<4>(loops, q0, options, "bilateral");
  std::vector<double> ends;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    Recorder<Arm> r;
    const auto res =
        simulate(loops[i], loops[i].initial_state(q0[i], Arm::JointVector::Zero()), options, r);
    if (res.status == simulation::RunStatus::kDiverged) ends.push_back(res.final_time);
  }
  ASSERT_GE(ends.size(), 2u);
  EXPECT_NE(ends[0], ends[1]);
}

// The horizontal arm against a wall, the Tanh(P)D potential with a scale per point, and a ball
// pressed from outside.
TEST(Lockstep, HorizontalArmWallAndBallAsAlone) {
  using H = model::Planar2RHorizontal;
  for (const int surface : {0, 1}) {
    std::vector<ClosedLoop<H>> loops;
    std::vector<H::JointVector> q0;
    for (int i = 0; i < 5; ++i) {
      model::Plant<H> plant;
      plant.kinematic_parameters << 0.45, 0.45;
      plant.dynamic_parameters << 2.351 + 0.1 * i, 0.084, 0.102;
      plant.torque_limits << 150.0, 15.0;
      plant.saturate_torque = true;
      control::ControllerParameters<H> c;
      const auto p = simulation::paper::test2_controller();
      c.potential = control::Potential::kTanhPd;
      c.tanh_scale = 0.01 * (i + 1);
      c.proportional_gain = p.proportional_gain;
      c.derivative_gain = p.derivative_gain;
      c.impedance_inertia = p.impedance_inertia;
      c.impedance_damping = p.impedance_damping;
      c.impedance_stiffness = p.impedance_stiffness;
      c.dynamic_adaptation_gain << 30000.0, 0.1, 5.0;
      c.kinematic_adaptation_gain = p.kinematic_adaptation_gain;
      c.kinematic_filter_weight = p.kinematic_filter_weight;
      c.kinematic_filter_cutoff = p.kinematic_filter_cutoff;
      c.initial_kinematic_estimate = p.initial_kinematic_estimate;
      c.initial_dynamic_estimate << 2.0, 0.15, 0.15;
      environment::BasicEnvironment<2> env;
      if (surface == 0) {
        env = environment::Wall{Eigen::Vector2d{0.62 + 0.01 * i, 0.0}, Eigen::Vector2d::UnitX(),
                                4000.0 + 100.0 * i, 2.0 * i, environment::ContactLaw::kUnilateral};
      } else {
        environment::Ring ball;
        ball.center = Eigen::Vector2d{0.5, -0.4};
        ball.radius = 0.2 + 0.005 * i;
        ball.stiffness = 3000.0;
        ball.free_side = environment::FreeSide::kOutside;
        env = ball;
      }
      loops.emplace_back(plant, c, env, simulation::paper::test2_path());
      q0.push_back(simulation::paper::test2_initial_joints());
    }
    simulation::RunOptions options;
    options.duration = 0.3;
    options.time_step = 5e-5;
    check_family<4>(loops, q0, options, surface == 0 ? "wall" : "ball");
  }
}

TEST(Lockstep, RefusesLoopsOfDifferentFamilies) {
  auto a = simulation::paper::test1();
  auto b = simulation::paper::test2();
  const ClosedLoop<Arm>* both[] = {&a, &b};
  EXPECT_FALSE(simulation::same_family(a, b));
  EXPECT_TRUE(simulation::same_family(a, a));
  auto pack = [](std::span<const ClosedLoop<Arm>* const> loops) {
    return simulation::pack_loops<4, Arm>(loops);
  };
  EXPECT_THROW(pack(both), std::invalid_argument);
  const std::vector<const ClosedLoop<Arm>*> five(5, &a);
  EXPECT_THROW(pack(five), std::invalid_argument);
  // Another path, or the same choices with another potential, is another family.
  auto c = simulation::paper::test1_controller();
  c.potential = control::Potential::kTanhPd;
  const ClosedLoop<Arm> tanh(simulation::paper::plant(), c, environment::FreeSpace{},
                             simulation::paper::test1_path());
  EXPECT_FALSE(simulation::same_family(a, tanh));
  auto path = simulation::paper::test1_path();
  path.amplitude += 1e-9;
  const ClosedLoop<Arm> moved(simulation::paper::plant(), simulation::paper::test1_controller(),
                              environment::FreeSpace{}, path);
  EXPECT_FALSE(simulation::same_family(a, moved));
}

}  // namespace
