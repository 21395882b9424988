// The paper's parameters exist in three places on purpose: the shipped scenarios
// (configs/paper/test1_unconstrained.yaml, test2_ring_contact.yaml) that users run, the closed
// loops built in code (simulation/paper_tests.hpp) that the tests and benchmarks use, and the
// benchmark's hand-written yardstick (bench/core/yardstick_test1.hpp), an independent
// implementation that shares no code with the project. These tests hold them to the same values,
// field by field and exactly, so that a change to one without the others fails.

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <variant>

#include "aic/io/scenario.hpp"
#include "aic/runner/runner.hpp"
#include "aic/simulation/paper_tests.hpp"
#include "yardstick_test1.hpp"

namespace {

using namespace aic;
namespace paper = simulation::paper;
using Arm = paper::Arm;
using Loop = simulation::ClosedLoop<Arm>;

std::filesystem::path config(const std::string& name) {
  return std::filesystem::path(AIC_SOURCE_DIR) / "configs/paper" / name;
}

template <class A, class B>
void expect_same(const Eigen::MatrixBase<A>& expected, const Eigen::MatrixBase<B>& actual,
                 const std::string& what) {
  ASSERT_EQ(expected.size(), actual.size()) << what;
  for (Eigen::Index i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(expected.derived().data()[i], actual.derived().data()[i]) << what << "[" << i << "]";
  }
}

void expect_same_plant(const model::Plant<Arm>& expected, const model::Plant<Arm>& actual) {
  expect_same(expected.kinematic_parameters, actual.kinematic_parameters,
              "arm.kinematic_parameters");
  expect_same(expected.dynamic_parameters, actual.dynamic_parameters, "arm.dynamic_parameters");
  EXPECT_EQ(expected.friction.enabled, actual.friction.enabled) << "arm.friction.enabled";
  expect_same(expected.friction.viscous, actual.friction.viscous, "arm.friction.viscous");
  expect_same(expected.friction.coulomb_positive, actual.friction.coulomb_positive,
              "arm.friction.coulomb_positive");
  expect_same(expected.friction.coulomb_negative, actual.friction.coulomb_negative,
              "arm.friction.coulomb_negative");
  expect_same(expected.torque_limits, actual.torque_limits, "arm.torque_limits");
  EXPECT_EQ(expected.saturate_torque, actual.saturate_torque) << "arm.saturate_torque";
}

template <int N>
void expect_same_robust_law(const control::RobustLaw<N>& expected,
                            const control::RobustLaw<N>& actual, const std::string& what) {
  EXPECT_EQ(expected.project, actual.project) << what << ".project";
  expect_same(expected.lower, actual.lower, what + ".lower");
  expect_same(expected.upper, actual.upper, what + ".upper");
  EXPECT_EQ(expected.leakage, actual.leakage) << what << ".leakage";
}

void expect_same_controller(const control::ControllerParameters<Arm>& expected,
                            const control::ControllerParameters<Arm>& actual) {
  EXPECT_EQ(expected.potential, actual.potential) << "controller.potential";
  EXPECT_EQ(expected.tanh_scale, actual.tanh_scale) << "controller.tanh_scale";
  expect_same(expected.proportional_gain, actual.proportional_gain, "controller.proportional_gain");
  expect_same(expected.derivative_gain, actual.derivative_gain, "controller.derivative_gain");
  expect_same(expected.impedance_inertia, actual.impedance_inertia, "controller.impedance.inertia");
  expect_same(expected.impedance_damping, actual.impedance_damping, "controller.impedance.damping");
  expect_same(expected.impedance_stiffness, actual.impedance_stiffness,
              "controller.impedance.stiffness");
  expect_same(expected.dynamic_adaptation_gain, actual.dynamic_adaptation_gain,
              "controller.adaptation.dynamic_gain");
  expect_same(expected.kinematic_adaptation_gain, actual.kinematic_adaptation_gain,
              "controller.adaptation.kinematic_gain");
  expect_same(expected.kinematic_filter_weight, actual.kinematic_filter_weight,
              "controller.adaptation.kinematic_filter_weight");
  EXPECT_EQ(expected.kinematic_filter_cutoff, actual.kinematic_filter_cutoff)
      << "controller.kinematic_filter_cutoff";
  EXPECT_EQ(expected.acceleration_source, actual.acceleration_source)
      << "controller.acceleration_source";
  EXPECT_EQ(expected.acceleration_filter_time_constant, actual.acceleration_filter_time_constant)
      << "controller.acceleration_filter_time_constant";
  EXPECT_EQ(expected.jacobian_rate, actual.jacobian_rate) << "controller.jacobian_rate";
  expect_same(expected.initial_kinematic_estimate, actual.initial_kinematic_estimate,
              "controller.initial_estimates.kinematic");
  expect_same(expected.initial_dynamic_estimate, actual.initial_dynamic_estimate,
              "controller.initial_estimates.dynamic");
  expect_same_robust_law(expected.robust.kinematic, actual.robust.kinematic,
                         "controller.robust_adaptation.kinematic");
  expect_same_robust_law(expected.robust.dynamic, actual.robust.dynamic,
                         "controller.robust_adaptation.dynamic");
  EXPECT_EQ(expected.robust.dead_zone, actual.robust.dead_zone)
      << "controller.robust_adaptation.dead_zone";
}

void expect_same_path(const path::DesiredPath& expected, const path::DesiredPath& actual) {
  ASSERT_EQ(expected.index(), actual.index()) << "path.type";
  if (const auto* e = std::get_if<path::Lissajous>(&expected)) {
    const auto& a = std::get<path::Lissajous>(actual);
    expect_same(e->center, a.center, "path.center");
    EXPECT_EQ(e->amplitude, a.amplitude) << "path.amplitude";
    expect_same(e->frequencies, a.frequencies, "path.frequencies");
  } else if (const auto* c = std::get_if<path::Circle>(&expected)) {
    const auto& a = std::get<path::Circle>(actual);
    expect_same(c->center, a.center, "path.center");
    EXPECT_EQ(c->radius, a.radius) << "path.radius";
    EXPECT_EQ(c->angular_velocity, a.angular_velocity) << "path.angular_velocity";
    EXPECT_EQ(c->start_angle, a.start_angle) << "path.start_angle";
  } else {
    ADD_FAILURE() << "the paper's tests have a Lissajous curve or a circle";
  }
}

void expect_same_environment(const environment::Environment& expected,
                             const environment::Environment& actual) {
  ASSERT_EQ(expected.index(), actual.index()) << "environment.type";
  if (const auto* e = std::get_if<environment::Ring>(&expected)) {
    const auto& a = std::get<environment::Ring>(actual);
    expect_same(e->center, a.center, "environment.center");
    EXPECT_EQ(e->radius, a.radius) << "environment.radius";
    EXPECT_EQ(e->stiffness, a.stiffness) << "environment.stiffness";
    EXPECT_EQ(e->damping, a.damping) << "environment.damping";
    EXPECT_EQ(e->law, a.law) << "environment.law";
  } else {
    EXPECT_TRUE(std::holds_alternative<environment::FreeSpace>(expected))
        << "the paper's tests are in free space or against a ring";
  }
}

// Every value of a shipped scenario that the loop built in code holds too.
void expect_same_test(const std::string& file, const Loop& expected,
                      const Arm::JointVector& expected_q0, double duration, double time_step) {
  SCOPED_TRACE(file);
  const io::Scenario scenario = io::load_scenario(config(file));
  const Loop actual = runner::build_closed_loop(Arm{}, scenario);
  expect_same_plant(expected.plant(), actual.plant());
  expect_same_controller(expected.controller().parameters(), actual.controller().parameters());
  expect_same_path(expected.desired_path(), actual.desired_path());
  expect_same_environment(expected.environment(), actual.environment());
  expect_same(expected_q0, runner::initial_joint_position(Arm{}, scenario), "arm.initial (q0)");
  EXPECT_EQ(scenario.simulation.duration, duration) << "simulation.duration";
  EXPECT_EQ(scenario.simulation.time_step, time_step) << "simulation.time_step";
}

TEST(PaperParameters, Test1ScenarioHoldsTheValuesOfPaperTests) {
  expect_same_test("test1_unconstrained.yaml", paper::test1(), paper::test1_initial_joints(),
                   paper::kTest1Duration, paper::kTest1TimeStep);
}

TEST(PaperParameters, Test2ScenarioHoldsTheValuesOfPaperTests) {
  expect_same_test("test2_ring_contact.yaml", paper::test2(), paper::test2_initial_joints(),
                   paper::kTest2Duration, paper::kTest2TimeStep);
}

// The comparison is not vacuous: a loop with one value changed is told apart.
TEST(PaperParameters, AChangedValueIsFound) {
  auto controller = paper::test1_controller();
  controller.kinematic_adaptation_gain[1] = 1.3;
  const Loop changed(paper::plant(), controller, environment::FreeSpace{}, paper::test1_path());
  EXPECT_NONFATAL_FAILURE(expect_same_controller(paper::test1().controller().parameters(),
                                                 changed.controller().parameters()),
                          "controller.adaptation.kinematic_gain[1]");
  const Loop ring(paper::plant(), paper::test1_controller(),
                  paper::test2_ring(environment::ContactLaw::kBilateral), paper::test1_path());
  EXPECT_NONFATAL_FAILURE(expect_same_environment(paper::test2().environment(), ring.environment()),
                          "environment.law");
}

// The yardstick's Test 1 is paper_tests.hpp's Test 1, value by value.
TEST(PaperParameters, YardstickHoldsTheValuesOfPaperTests) {
  const bench::yardstick::Test1 ys;
  const auto plant = paper::plant();
  const auto c = paper::test1_controller();
  const auto path = paper::test1_path();
  using V2 = Eigen::Vector2d;
  using V5 = Eigen::Matrix<double, 5, 1>;
  expect_same(plant.kinematic_parameters, V2(ys.l1, ys.l2), "l1, l2");
  expect_same(plant.dynamic_parameters, Eigen::Map<const V5>(ys.th), "th");
  EXPECT_TRUE(plant.friction.enabled);
  expect_same(plant.friction.viscous, Eigen::Map<const V2>(ys.fv), "fv");
  expect_same(plant.friction.coulomb_positive, Eigen::Map<const V2>(ys.fcp), "fcp");
  expect_same(plant.friction.coulomb_negative, Eigen::Map<const V2>(ys.fcn), "fcn");
  EXPECT_TRUE(plant.saturate_torque);
  expect_same(plant.torque_limits, Eigen::Map<const V2>(ys.tmax), "tmax");
  expect_same(path.center, Eigen::Map<const V2>(ys.xo), "xo");
  EXPECT_EQ(path.amplitude, ys.rho) << "rho";
  expect_same(path.frequencies, V2(ys.wa, ys.wb), "wa, wb");
  EXPECT_EQ(c.potential, control::Potential::kPd);
  expect_same(c.proportional_gain, Eigen::Map<const V2>(ys.kp), "kp");
  expect_same(c.derivative_gain, Eigen::Map<const V2>(ys.kd), "kd");
  expect_same(c.impedance_inertia, Eigen::Map<const V2>(ys.md), "md");
  expect_same(c.impedance_damping, Eigen::Map<const V2>(ys.bd), "bd");
  expect_same(c.impedance_stiffness, Eigen::Map<const V2>(ys.ke), "ke");
  expect_same(c.dynamic_adaptation_gain, Eigen::Map<const V5>(ys.gd), "gd");
  expect_same(c.kinematic_adaptation_gain, Eigen::Map<const V2>(ys.gk), "gk");
  expect_same(c.kinematic_filter_weight, Eigen::Map<const V2>(ys.lk), "lk");
  EXPECT_EQ(c.kinematic_filter_cutoff, ys.lambda) << "lambda";
  EXPECT_EQ(c.acceleration_source, control::AccelerationSource::kFiltered);
  EXPECT_EQ(c.acceleration_filter_time_constant, ys.lambda_a) << "lambda_a";
  EXPECT_EQ(c.jacobian_rate, control::JacobianRate::kHeld);
  expect_same(c.initial_kinematic_estimate, Eigen::Map<const V2>(ys.thk0), "thk0");
  expect_same(c.initial_dynamic_estimate, Eigen::Map<const V5>(ys.thd0), "thd0");
  EXPECT_FALSE(c.robust.any());
}

}  // namespace
