// Nothing allocates inside an integration step: the global allocation functions of this test
// binary count calls, and a thousand closed-loop RK4 steps must not add to the count.
#include <gtest/gtest.h>

#include "aic/chain/serial_arm.hpp"
#include "aic/chain/urdf.hpp"
#include "aic/simulation/paper_tests.hpp"
#include "aic/simulation/rk4.hpp"
#include "aic/simulation/run.hpp"
#include "aic/simulation/sampled_loop.hpp"
#include "allocation_counter.hpp"
#include "dynamic_sized.hpp"

namespace {

using namespace aic;
using Loop = simulation::ClosedLoop<model::Planar2R>;

// A thousand steps as the run loop takes them (the sample before the step, the Lyapunov function
// where the loop has one, the clamp of the estimates after it) add nothing to the count.
template <class LoopRef>  // ClosedLoop (const) or SampledLoop, whose samples change it
void expect_steps_do_not_allocate(LoopRef& loop, const typename LoopRef::State& start) {
  using L = std::remove_const_t<LoopRef>;
  using State = typename L::State;
  if constexpr (L::kHooks.start) loop.start();
  State s = start;
  simulation::Rk4<State> rk4;
  State k1;
  typename L::Signals sig;
  auto f = [&loop](double t, const State& y, State& dy) { loop.derivative(t, y, dy); };
  const long before = aic_test::allocations();
  for (int k = 0; k < 1000; ++k) {
    if constexpr (L::kHooks.before_step) loop.before_step(k, k * 1e-4, s);
    loop.evaluate(k * 1e-4, s, k1, sig);
    if constexpr (requires { loop.lyapunov(s, sig); }) (void)loop.lyapunov(s, sig);
    rk4.step_from(f, k * 1e-4, s, 1e-4, k1);
    if constexpr (L::kHooks.after_step) loop.after_step(s);
  }
  EXPECT_EQ(aic_test::allocations() - before, 0);
  EXPECT_TRUE(s.allFinite());
}

TEST(NoAllocation, Test1ClosedLoopStepsDoNotAllocate) {
  const Loop loop = simulation::paper::test1();
  expect_steps_do_not_allocate(
      loop, loop.initial_state(simulation::paper::test1_initial_joints(), {0, 0}));
}

TEST(NoAllocation, Test2ClosedLoopStepsWithContactDoNotAllocate) {
  const Loop loop = simulation::paper::test2();
  expect_steps_do_not_allocate(
      loop, loop.initial_state(simulation::paper::test2_initial_joints(), {0, 0}));
}

TEST(NoAllocation, Test2WithTheTotalJacobianRateDoesNotAllocate) {
  auto c = simulation::paper::test2_controller();
  c.jacobian_rate = control::JacobianRate::kTotal;
  const Loop loop(simulation::paper::plant(), c, simulation::paper::test2_ring(),
                  simulation::paper::test2_path());
  expect_steps_do_not_allocate(
      loop, loop.initial_state(simulation::paper::test2_initial_joints(), {0, 0}));
}

// The sampled loop with noisy, quantized sensors and a delay: its samples and steps allocate
// nothing either (its delay line is sized when it is built).
TEST(NoAllocation, SampledLoopWithSensorsAndDelayStepsDoNotAllocate) {
  using Sampled = simulation::SampledLoop<model::Planar2R>;
  const Loop parts = simulation::paper::test2();
  simulation::SensorParameters<model::Planar2R> sensors;
  sensors.encoder_counts = 1 << 20;
  sensors.velocity_noise = 0.01;
  sensors.force_noise << 0.06, 0.06;
  sensors.force_resolution = 0.0625;
  Sampled loop(parts, 1e-4, 10, 1, sensors);
  static_assert(Sampled::kHooks.before_step);  // it samples
  expect_steps_do_not_allocate(
      loop, loop.initial_state(simulation::paper::test2_initial_joints(), {0, 0}));
}

// The robust adaptation options (projection, σ-modification, dead zone) allocate nothing, in the
// continuous loop (with the clamp after each step) and in the sampled controller.
control::ControllerParameters<model::Planar2R> robust_test2_controller() {
  auto c = simulation::paper::test2_controller();
  c.robust.dynamic.project = c.robust.kinematic.project = true;
  c.robust.dynamic.lower << 1.0, 0.05, 0.05, 20.0, 0.5;
  c.robust.dynamic.upper << 4.0, 0.25, 0.3, 40.0, 2.0;
  c.robust.kinematic.lower << 0.4, 0.4;
  c.robust.kinematic.upper << 0.55, 0.62;
  c.robust.dynamic.leakage = 0.01;
  c.robust.kinematic.leakage = 0.1;
  c.robust.dead_zone = 1e-3;
  return c;
}

TEST(NoAllocation, RobustAdaptationStepsDoNotAllocate) {
  const Loop loop(simulation::paper::plant(), robust_test2_controller(),
                  simulation::paper::test2_ring(), simulation::paper::test2_path());
  static_assert(Loop::kHooks.after_step);  // it clamps
  expect_steps_do_not_allocate(
      loop, loop.initial_state(simulation::paper::test2_initial_joints(), {0, 0}));

  using Sampled = simulation::SampledLoop<model::Planar2R>;
  Sampled sampled(loop, 1e-4, 10, 0);
  expect_steps_do_not_allocate(
      sampled, sampled.initial_state(simulation::paper::test2_initial_joints(), {0, 0}));
}

// A model whose numbers of parameters are known only at run time (r, p = Eigen::Dynamic with a
// maximum, tests/core/dynamic_sized.hpp): its parameter vectors and regressors have inline
// storage, so its steps allocate nothing either, continuous and sampled with sensors.
TEST(NoAllocation, DynamicSizedModelStepsDoNotAllocate) {
  const Loop fixed(simulation::paper::plant(), robust_test2_controller(),
                   simulation::paper::test2_ring(), simulation::paper::test2_path());
  const auto loop = test_models::dynamic_sized(fixed);
  const auto q0 = simulation::paper::test2_initial_joints();
  expect_steps_do_not_allocate(loop, loop.initial_state(q0, {0, 0}));
  const auto plain = test_models::dynamic_sized(simulation::paper::test2());
  expect_steps_do_not_allocate(plain, plain.initial_state(q0, {0, 0}));

  simulation::SensorParameters<model::Planar2R> sensors;
  sensors.encoder_counts = 1 << 20;
  sensors.velocity_noise = 0.01;
  sensors.force_noise << 0.06, 0.06;
  sensors.force_resolution = 0.0625;
  simulation::SampledLoop<test_models::DynamicSized2R> sampled(plain, 1e-4, 10, 1,
                                                               test_models::dynamic_sized(sensors));
  expect_steps_do_not_allocate(sampled, sampled.initial_state(q0, {0, 0}));
}

// The closed loop in space: the PUMA 560's first three joints (SerialArm<3>) pressing on a plane
// while following a minimum-jerk line, continuous and sampled with a noisy three-axis force
// sensor.
TEST(NoAllocation, SpatialArmOnAPlaneStepsDoNotAllocate) {
  using Arm = chain::SerialArm<3>;
  const auto c = chain::read_urdf(AIC_SOURCE_DIR "/configs/arms/puma560_3dof.urdf");
  const Arm arm(c, Eigen::Vector3d(0.0, 0.0, -9.81));
  model::Plant<Arm> plant{arm};
  plant.kinematic_parameters = arm.kinematic_parameters(c);
  plant.dynamic_parameters = arm.dynamic_parameters(c);
  plant.friction.enabled = true;
  plant.friction.viscous << 5.8, 9.5, 4.0;
  plant.friction.coulomb_positive << 26.0, 10.6, 6.4;
  plant.friction.coulomb_negative = plant.friction.coulomb_positive;
  plant.torque_limits.setConstant(300.0);
  control::ControllerParameters<Arm> p{arm};
  p.proportional_gain.setConstant(15000.0);
  p.derivative_gain.setConstant(2000.0);
  p.impedance_inertia.setConstant(2.0);
  p.impedance_damping.setConstant(50.0);
  p.impedance_stiffness.setConstant(150.0);
  p.kinematic_filter_weight.setConstant(50.0);
  p.kinematic_filter_cutoff = 10.0;
  p.initial_kinematic_estimate = plant.kinematic_parameters * 1.1;
  p.initial_dynamic_estimate = plant.dynamic_parameters * 0.8;
  p.kinematic_adaptation_gain.setConstant(1.0);
  p.dynamic_adaptation_gain.setConstant(0.5);
  const Arm::JointVector q0{0.4, -0.5, 0.8};
  const Eigen::Vector3d x0 = arm.forward_kinematics(arm.configure(q0), plant.kinematic_parameters);
  const environment::Plane table{x0, Eigen::Vector3d{0.0, 0.0, -1.0}, 5000.0, 20.0,
                                 environment::ContactLaw::kUnilateral};
  const path::Line3 line{x0 - Eigen::Vector3d{0.0, 0.0, 0.02},
                         x0 + Eigen::Vector3d{0.1, 0.05, -0.02}, 0.05};
  const simulation::ClosedLoop<Arm> loop(plant, p, table, line);
  expect_steps_do_not_allocate(loop, loop.initial_state(q0, Arm::JointVector::Zero()));
  simulation::SensorParameters<Arm> sensors;
  sensors.encoder_counts = 1 << 20;
  sensors.force_noise << 0.05, 0.05, 0.1;
  sensors.force_resolution = 0.0625;
  simulation::SampledLoop<Arm> sampled(loop, 1e-4, 10, 1, sensors);
  expect_steps_do_not_allocate(sampled, sampled.initial_state(q0, Arm::JointVector::Zero()));
}

TEST(NoAllocation, CounterSeesAnAllocation) {
  // The check above can fail: an allocation is counted.
  const long before = aic_test::allocations();
  auto* v = new std::vector<double>(100);
  EXPECT_GE(aic_test::allocations() - before, 2);
  delete v;
}

}  // namespace
