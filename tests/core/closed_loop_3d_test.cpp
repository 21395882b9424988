// The closed loop in space (m = n = 3) on the first three joints of the PUMA 560
// (configs/arms/puma560_3dof.urdf, chain::SerialArm<3>): where the proof's assumptions hold
// (exact acceleration, exact kinematics, no friction, no saturation, free space) V of eq. (31)
// never increases along a spatial path; with kinematic adaptation on a persistently exciting
// spatial path θ̂k converges to θk; pressing on a plane while tracking stays bounded and in
// contact.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "aic/chain/serial_arm.hpp"
#include "aic/chain/urdf.hpp"
#include "aic/simulation/run.hpp"
#include "aic/simulation/sampled_loop.hpp"
#include "aic/simulation/trace.hpp"
#include "lyapunov_check.hpp"

namespace {

using namespace aic;
using Arm = chain::SerialArm<3>;
using Loop = simulation::ClosedLoop<Arm>;

const chain::Chain& puma_chain() {
  static const chain::Chain c = chain::read_urdf(AIC_SOURCE_DIR "/configs/arms/puma560_3dof.urdf");
  return c;
}

const Arm& puma() {
  static const Arm arm(puma_chain(), Eigen::Vector3d(0.0, 0.0, -9.81));
  return arm;
}

// The upper arm 0.5 rad below level, the forearm bent up (the wrist centre 0.21 m above the
// shoulder): away from the elbow's and the waist axis's singularities.
const Arm::JointVector kQ0{0.4, -0.5, 0.8};

model::Plant<Arm> ideal_plant() {
  model::Plant<Arm> plant{puma()};
  plant.kinematic_parameters = puma().kinematic_parameters(puma_chain());
  plant.dynamic_parameters = puma().dynamic_parameters(puma_chain());
  plant.friction.enabled = false;
  plant.saturate_torque = false;
  return plant;
}

Eigen::Vector3d start_position() {
  const auto plant = ideal_plant();
  return puma().forward_kinematics(puma().configure(kQ0), plant.kinematic_parameters);
}

// The paper's Test 1 gains per axis (K_P, K_D, M_d; conditions (20): min K_D = 2000 > max M_d
// = 2), the exact acceleration, exact kinematics and no kinematic adaptation; θ̂d(0) off θd by
// 20 % (and by 0.05 where θd is zero) with Γ_d = 0.5 I, small enough that M − M̂ + M̂0 stays
// positive definite (its smallest eigenvalue: 0.24 kg m² over the run).
control::ControllerParameters<Arm> ideal_controller(const model::Plant<Arm>& plant) {
  control::ControllerParameters<Arm> c{puma()};
  c.potential = control::Potential::kPd;
  c.proportional_gain.setConstant(15000.0);
  c.derivative_gain.setConstant(2000.0);
  c.impedance_inertia.setConstant(2.0);
  c.acceleration_source = control::AccelerationSource::kExact;
  c.kinematic_filter_weight.setConstant(50.0);
  c.kinematic_filter_cutoff = 10.0;
  c.initial_kinematic_estimate = plant.kinematic_parameters;
  c.kinematic_adaptation_gain.setZero();
  const int p = puma().dynamic_parameter_count();
  c.initial_dynamic_estimate = plant.dynamic_parameters * 0.8;
  for (int i = 0; i < p; ++i)
    if (plant.dynamic_parameters[i] == 0.0) c.initial_dynamic_estimate[i] = 0.05;
  c.dynamic_adaptation_gain = Arm::DynamicParameters::Constant(p, 0.5);
  return c;
}

// A Lissajous curve about x(q(0)) with three incommensurate frequencies.
path::DesiredPath3 spatial_path() {
  return path::Lissajous3{start_position(), Eigen::Vector3d{0.08, 0.08, 0.06},
                          Eigen::Vector3d{3.0, 2.0, 2.5}, Eigen::Vector3d{0.0, 0.0, 0.5}};
}

TEST(PumaClosedLoop, StartsAwayFromASingularity) {
  const auto plant = ideal_plant();
  EXPECT_EQ(puma().kinematic_parameter_count(), plant.kinematic_parameters.size());
  const Arm::Jacobian j = puma().jacobian(puma().configure(kQ0), plant.kinematic_parameters);
  EXPECT_GT(std::fabs(j.determinant()), 0.02);
}

TEST(PumaClosedLoop, VNeverIncreasesAndItsRateMatchesEquation32) {
  const auto plant = ideal_plant();
  const Loop loop(plant, ideal_controller(plant), environment::FreeSpace{}, spatial_path());
  const double h = 1e-4;
  const auto tr = test_support::run_recording_lyapunov(loop, kQ0, 2.0, h);
  ASSERT_GT(tr.min_loop_eigenvalue, 0.0) << "M - M_hat + M_hat0 lost positive definiteness";
  const double v0 = tr.v.front();
  ASSERT_GT(v0, 0.0);
  const auto check = test_support::check_rate(tr, h);
  for (std::size_t k = 1; k + 1 < tr.v.size(); ++k) EXPECT_LE(tr.claimed[k], 0.0);
  EXPECT_LT(check.worst_increase, 1e-9 * v0);
  // Pointwise a central difference of V is second-order accurate only (measured 0.52 % of the
  // largest rate at h = 0.1 ms); over the run, V(T) − V(0) is the integral of eq. (32).
  EXPECT_LT(check.worst_rate_error, 1e-2 * check.rate_scale);
  EXPECT_NEAR(tr.v.back() - v0, check.integral, 1e-4 * v0);
  // The error part of V (V less ½ θ̃dᵀ Γ_d⁻¹ θ̃d) decays; the parameter part settles where
  // Φ_d θ̃d = 0, not at zero.
  const auto& c = loop.controller().parameters();
  auto parameter_part = [&](const Arm::DynamicParameters& estimate) {
    const Eigen::VectorXd e = plant.dynamic_parameters - estimate;
    return 0.5 * e.cwiseProduct(e).cwiseQuotient(Eigen::VectorXd(c.dynamic_adaptation_gain)).sum();
  };
  const double error0 = v0 - parameter_part(c.initial_dynamic_estimate);
  ASSERT_GT(error0, 0.05 * v0);
  EXPECT_LT(tr.v.back() - parameter_part(tr.final_dynamic_estimate), 1e-2 * error0);
  EXPECT_LT(tr.final_impedance_error, 1e-3);
}

TEST(PumaClosedLoop, KinematicEstimatesConvergeOnAPersistentlyExcitingPath) {
  const auto plant = ideal_plant();
  auto c = ideal_controller(plant);
  const int r = puma().kinematic_parameter_count();
  // Exact dynamics, so that only the kinematic law adapts; every length 3 cm off.
  c.initial_dynamic_estimate = plant.dynamic_parameters;
  c.dynamic_adaptation_gain.setZero();
  c.initial_kinematic_estimate =
      plant.kinematic_parameters + Arm::KinematicParameters::Constant(r, 0.03);
  c.kinematic_adaptation_gain = Arm::KinematicParameters::Constant(r, 5.0);
  const Loop loop(plant, c, environment::FreeSpace{}, spatial_path());
  const auto tr = test_support::run_recording_lyapunov(loop, kQ0, 2.0, 1e-4);
  const Eigen::VectorXd error0 = c.initial_kinematic_estimate - plant.kinematic_parameters;
  const Eigen::VectorXd error = tr.final_kinematic_estimate - plant.kinematic_parameters;
  EXPECT_LT(error.norm(), 1e-6 * error0.norm()) << error.transpose();
  EXPECT_LT(tr.final_impedance_error, 1e-3);
}

// A table under the end effector (free space above it, its surface through x(0)), the desired
// path a horizontal circle 3 cm below the surface: the impedance filter (B_d = 50, K_d = 150,
// M_d = 2: condition (12), 50 ≥ √(4·150·2) = 34.6) settles the force at
// k_e K_d δ_d / (k_e + K_d) = 5000·150·0.03/5150 = 4.37 N.
Loop plane_contact_loop() {
  const auto plant = ideal_plant();
  auto c = ideal_controller(plant);
  c.impedance_damping.setConstant(50.0);
  c.impedance_stiffness.setConstant(150.0);
  const Eigen::Vector3d x0 = start_position();
  const environment::Plane table{x0, Eigen::Vector3d{0.0, 0.0, -1.0}, 5000.0, 0.0,
                                 environment::ContactLaw::kUnilateral};
  path::Circle3 circle;
  circle.radius = 0.05;
  circle.center = x0 - Eigen::Vector3d{circle.radius, 0.0, 0.03};
  circle.angular_velocity = 2.0;
  return {plant, c, table, circle};
}

TEST(PumaClosedLoop, PressingOnAPlaneWhileTrackingStaysBoundedAndInContact) {
  const Loop loop = plane_contact_loop();
  const double settle = 0.3;  // s
  int steps = 0, outside = 0;
  double max_force = 0.0, max_tangential_error = 0.0, max_speed = 0.0;
  const auto tr =
      test_support::run_recording_lyapunov(loop, kQ0, 2.0, 1e-4, [&](const Loop::Signals& sig) {
        max_speed = std::max(max_speed, sig.qd.norm());
        if (sig.time < settle) return;
        ++steps;
        outside += !sig.contact.inside;
        max_force = std::max(max_force, sig.contact.force.norm());
        max_tangential_error =
            std::max(max_tangential_error, (sig.desired.position - sig.x).head<2>().norm());
      });
  EXPECT_EQ(outside, 0) << "of " << steps << " steps";
  EXPECT_LT(max_force, 10.0);
  EXPECT_NEAR(tr.last.contact.force[2], -4.37, 0.5);
  EXPECT_NEAR(tr.last.contact.force.head<2>().norm(), 0.0, 1e-12);  // frictionless: normal only
  EXPECT_LT(max_tangential_error, 2e-3);
  EXPECT_LT(max_speed, 2.0);
}

// The run loop with the trace rows of a spatial arm: three task columns (x1, x2, x3) in every
// task channel, among them the contact force, and a sampled controller whose force sensor
// measures three noisy axes.
template <class L>
struct RowRecorder {
  const simulation::ClosedLoop<Arm>& continuous;
  std::size_t width;
  bool sampled;
  std::vector<std::vector<double>> rows;
  void sample(const typename L::State& s, const typename L::Signals& sig) {
    std::vector<double> row(width, std::nan(""));
    simulation::fill_trace_row(continuous, s, sig, row, sampled);
    rows.push_back(std::move(row));
  }
  void progress(double) {}
};

std::size_t row_width(const std::vector<simulation::Channel>& channels) {
  std::size_t w = 0;
  for (const auto& c : channels) w += c.columns;
  return w;
}

// The offset in a row of the channel at `path`.
std::size_t column_of(const std::vector<simulation::Channel>& channels, const std::string& path) {
  std::size_t w = 0;
  for (const auto& c : channels) {
    if (c.path == path) return w;
    w += c.columns;
  }
  ADD_FAILURE() << path << " is not a channel";
  return 0;
}

TEST(PumaClosedLoop, TraceChannelsHaveThreeTaskColumns) {
  for (const bool sampled : {false, true}) {
    const auto channels = simulation::trace_channels(puma(), sampled);
    int three_column = 0;
    for (const auto& c : channels) {
      const bool task = c.path.starts_with("/task/") || c.path.starts_with("/error/") ||
                        c.path.ends_with("contact_force") || c.path == "/contact/force";
      const bool joint = c.path.starts_with("/joint/") || c.path.starts_with("/control/") ||
                         c.path.starts_with("/sensor/joint");
      EXPECT_EQ(c.columns, task || joint ? 3u : c.columns) << c.path;
      if (task || joint) ++three_column;
    }
    EXPECT_EQ(three_column, sampled ? 14 : 11);
    int task_axes = 0;
    for (const auto& a : simulation::trace_column_axes(puma(), sampled)) {
      if (a.dimension != "task_axis") continue;
      ++task_axes;
      EXPECT_EQ(a.labels, (std::vector<std::string>{"x1", "x2", "x3"})) << a.channel;
    }
    EXPECT_EQ(task_axes, sampled ? 7 : 6);
  }
}

TEST(PumaClosedLoop, SampledControllerWithANoisyForceSensorPressesOnThePlaneLikeTheContinuous) {
  const Loop parts = plane_contact_loop();
  simulation::RunOptions opt;
  opt.duration = 1.0;
  opt.time_step = 1e-4;
  opt.decimation = 100;
  const auto channels = simulation::trace_channels(puma(), false);
  RowRecorder<const Loop> continuous{parts, row_width(channels), false, {}};
  const Loop& const_parts = parts;
  ASSERT_EQ(simulation::simulate(const_parts, parts.initial_state(kQ0, Arm::JointVector::Zero()),
                                 opt, continuous)
                .status,
            simulation::RunStatus::kCompleted);

  simulation::SensorParameters<Arm> sensors;
  sensors.force_noise << 0.05, 0.05, 0.1;
  sensors.seed = 7;
  simulation::SampledLoop<Arm> sampled(parts, opt.time_step, 10, 0, sensors);  // T_s = 1 ms
  const auto sampled_channels = simulation::trace_channels(puma(), true);
  RowRecorder<simulation::SampledLoop<Arm>> rec{parts, row_width(sampled_channels), true, {}};
  ASSERT_EQ(
      simulation::simulate(sampled, sampled.initial_state(kQ0, Arm::JointVector::Zero()), opt, rec)
          .status,
      simulation::RunStatus::kCompleted);
  ASSERT_EQ(rec.rows.size(), continuous.rows.size());
  const std::size_t force = column_of(sampled_channels, "/contact/force");
  const std::size_t measured = column_of(sampled_channels, "/sensor/contact_force");
  const std::size_t inside = column_of(sampled_channels, "/contact/inside");
  const std::size_t continuous_force = column_of(channels, "/contact/force");
  int noisy_axes = 0;
  for (std::size_t k = 0; k < rec.rows.size(); ++k) {
    const auto& row = rec.rows[k];
    for (const double v : row) ASSERT_TRUE(std::isfinite(v)) << "row " << k;
    if (row[0] < 0.3) continue;
    EXPECT_EQ(row[inside], 1.0) << "t = " << row[0];
    // The sensor reads the force of its last sample plus noise, on each of the three axes.
    for (int i = 0; i < 3; ++i) noisy_axes += row[measured + i] != row[force + i];
    EXPECT_NEAR(row[force + 2], continuous.rows[k][continuous_force + 2], 0.5) << row[0];
  }
  EXPECT_GT(noisy_axes, 3 * 7);
}

}  // namespace
