// control::SteppedController driven from a loop written here with the library's plant (RK4 at h
// with the torque held between samples, ideal sensors) reproduces, bit for bit, the sampled
// Test 1 at 1 kHz that runner::run gives; and it refuses what is not finite, naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "aic/control/stepped_controller.hpp"
#include "aic/io/scenario.hpp"
#include "aic/model/planar2r.hpp"
#include "aic/runner/runner.hpp"
#include "aic/simulation/rk4.hpp"
#include "aic/simulation/sensors.hpp"

namespace {

namespace fs = std::filesystem;
using Arm = aic::model::Planar2R;
using Stepped = aic::control::SteppedController<Arm>;

aic::io::Scenario digital_test1(double duration) {
  auto scenario =
      aic::io::load_scenario(fs::path(AIC_SOURCE_DIR) / "configs/digital/test1_1khz.yaml",
                             {"simulation.duration=" + std::to_string(duration)});
  scenario.sensors = {};  // ideal sensors: the samples are the plant's own q, q̇, f_e
  return scenario;
}

template <class V>
bool same_bits(const V& v, const std::vector<double>& values, std::size_t row) {
  return std::memcmp(v.data(), values.data() + row * static_cast<std::size_t>(v.size()),
                     static_cast<std::size_t>(v.size()) * sizeof(double)) == 0;
}

TEST(SteppedController, DrivenWithTheLibrarysPlantReproducesTheSampledTest1At1kHzBitForBit) {
  const auto scenario = digital_test1(0.5);
  const aic::runner::RunOutput reference = aic::runner::run(scenario, {});
  ASSERT_EQ(reference.result.status, aic::simulation::RunStatus::kCompleted);

  const Arm arm;
  const auto loop = aic::runner::build_closed_loop(arm, scenario);
  const auto& plant = loop.physical_plant();
  const Arm::JointVector q0 = aic::runner::initial_joint_position(arm, scenario);
  const Arm::JointVector qd0 = Arm::JointVector::Zero();
  const double h = scenario.simulation.time_step, period = *scenario.controller.sample_period;
  const std::int64_t per_sample = std::llround(period / h);
  ASSERT_EQ(per_sample, 10);
  ASSERT_EQ(scenario.output.decimation, per_sample);  // every logged row is a sample instant
  Stepped controller(
      loop.controller(), period,
      plant.arm().forward_kinematics(plant.arm().configure(q0), loop.plant().kinematic_parameters),
      q0, qd0, aic::runner::kinematic_discretization(scenario));
  aic::simulation::Sensors<Arm> sensors(aic::simulation::SensorParameters<Arm>{}, period,
                                        loop.plant());

  // The plant's state (q, q̇) and its derivative under the held torque.
  using PlantState = Eigen::Matrix<double, 2 * Arm::kJoints, 1>;
  PlantState y;
  y << q0, qd0;
  Arm::JointVector torque = Arm::JointVector::Zero();
  auto observe = [&](const PlantState& s) {
    struct {
      Arm::Configuration k;
      Arm::Jacobian jac;
      Arm::TaskVector x, xd;
      aic::environment::BasicContactForce<Arm::kTask> contact;
    } o;
    plant.observe(s.head<2>(), s.tail<2>(), o.k, o.jac, o.x, o.xd, o.contact);
    return o;
  };
  auto f = [&](double, const PlantState& s, PlantState& ds) {
    const auto o = observe(s);
    ds.head<2>() = s.tail<2>();
    ds.tail<2>() = plant.acceleration(plant.inertia(o.k), torque,
                                      plant.passive_torque(o.k, s.tail<2>(), o.jac, o.contact));
  };
  aic::simulation::Rk4<PlantState> rk4;

  const auto& traces = reference.traces;
  const std::int64_t steps = aic::simulation::step_count(scenario.simulation.duration, h);
  std::size_t row = 0;
  for (std::int64_t k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * h;
    if (k % per_sample == 0) {
      // What the trace logs at t_k: the plant's state, s_k, and the torque from this sample.
      const Arm::JointVector q = y.head<2>(), qd = y.tail<2>();
      ASSERT_TRUE(same_bits(q, traces["/joint/position"], row)) << "t = " << t;
      ASSERT_TRUE(same_bits(qd, traces["/joint/velocity"], row)) << "t = " << t;
      const Arm::KinematicParameters theta_k = controller.kinematic_estimate();
      const Arm::DynamicParameters theta_d = controller.dynamic_estimate();
      ASSERT_TRUE(same_bits(theta_k, traces["/estimate/kinematic"], row)) << "t = " << t;
      ASSERT_TRUE(same_bits(theta_d, traces["/estimate/dynamic"], row)) << "t = " << t;
      ASSERT_TRUE(same_bits(controller.impedance_offset(), traces["/task/impedance_offset"], row))
          << "t = " << t;
      const auto o = observe(y);
      const auto sample = sensors.sample(plant.arm(), q, qd, o.contact.force);
      const auto desired = aic::path::sample(loop.desired_path(), t);
      const Arm::JointVector command = controller.update(sample, loop.reference(desired));
      plant.saturate(command, torque);
      ASSERT_TRUE(same_bits(command, traces["/control/torque_command"], row)) << "t = " << t;
      ASSERT_TRUE(same_bits(torque, traces["/control/torque"], row)) << "t = " << t;
      ASSERT_TRUE(same_bits(controller.law().impedance_error, traces["/error/impedance"], row))
          << "t = " << t;
      ++row;
    }
    rk4.step(f, t, y, h);
  }
  EXPECT_EQ(row, traces.rows - 1);  // all but the final state, logged after the last step
  EXPECT_TRUE(same_bits(Arm::JointVector(y.head<2>()), traces["/joint/position"], row));
  EXPECT_EQ(controller.samples(), 500);

  // reset: the first sample again.
  const auto theta_after = controller.kinematic_estimate().eval();
  controller.reset(
      plant.arm().forward_kinematics(plant.arm().configure(q0), loop.plant().kinematic_parameters),
      q0, qd0);
  EXPECT_EQ(controller.samples(), 0);
  EXPECT_THROW(static_cast<void>(controller.law()), std::logic_error);
  EXPECT_EQ(controller.torque_command(), Arm::JointVector::Zero());
  const Arm::KinematicParameters theta_0 = controller.kinematic_estimate();
  EXPECT_TRUE(same_bits(theta_0, traces["/estimate/kinematic"], 0));
  EXPECT_NE(theta_0, theta_after);
}

TEST(SteppedController, RefusesWhatIsNotFiniteNamingTheFieldAndKeepsItsState) {
  const auto scenario = digital_test1(0.01);
  const Arm arm;
  const auto loop = aic::runner::build_closed_loop(arm, scenario);
  const Arm::JointVector q0 = aic::runner::initial_joint_position(arm, scenario);
  const Arm::JointVector qd0 = Arm::JointVector::Zero();
  const Arm::TaskVector x0 = loop.physical_plant().arm().forward_kinematics(
      loop.physical_plant().arm().configure(q0), loop.plant().kinematic_parameters);
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([&] { Stepped(loop.controller(), 0.0, x0, q0, qd0); }),
            "sample period: must be a finite number > 0, got 0.000000");
  EXPECT_EQ(message([&] { Stepped(loop.controller(), -1e-3, x0, q0, qd0); }),
            "sample period: must be a finite number > 0, got -0.001000");
  EXPECT_EQ(message([&] { Stepped(loop.controller(), 1e-3, x0, q0, qd0); }), "no error");
  Arm::JointVector bad_q0 = q0;
  bad_q0[1] = std::nan("");
  EXPECT_EQ(message([&] { Stepped(loop.controller(), 1e-3, x0, bad_q0, qd0); }),
            "q0[1]: must be finite, got nan");

  Stepped controller(loop.controller(), 1e-3, x0, q0, qd0);
  const Stepped::StateBlock before = controller.state();
  Stepped::Measurement y{q0, qd0, x0, Arm::TaskVector::Zero()};
  const auto ref = loop.reference(aic::path::sample(loop.desired_path(), 0.0));
  y.contact_force[0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(message([&] { controller.update(y, ref); }),
            "measurement.contact_force[0]: must be finite, got inf");
  y.contact_force[0] = 0.0;
  auto bad_ref = ref;
  bad_ref.velocity[1] = std::nan("");
  EXPECT_EQ(message([&] { controller.update(y, bad_ref); }),
            "reference.velocity[1]: must be finite, got nan");
  EXPECT_EQ(controller.state(), before);
  EXPECT_EQ(controller.samples(), 0);
  EXPECT_EQ(message([&] { controller.update(y, ref); }), "no error");
  EXPECT_EQ(controller.samples(), 1);
  EXPECT_NE(controller.state(), before);
}

}  // namespace
