#pragma once
// The trace channels of a run (names, shapes, units: docs/hdf5-format.md) and how a row of them
// is filled from the signals of one instant. Knows nothing of any file format: a sink writes
// the rows.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "aic/simulation/closed_loop.hpp"
#include "aic/simulation/trace_format.hpp"

namespace aic::simulation {

// `arm`: the run's arm model, whose r and p give the estimates' column counts. `sampled`: a
// sampled controller's run, which also logs what it measured (/sensor/...).
// `mujoco`: a MuJoCo plant's run, which also logs its contacts (/contact/points, ...).
template <model::ArmModel Arm>
std::vector<Channel> trace_channels(const Arm& arm, bool sampled = false, bool mujoco = false) {
  constexpr int n = Arm::kJoints, m = Arm::kTask;
  const auto r = static_cast<std::size_t>(arm.kinematic_parameter_count());
  const auto p = static_cast<std::size_t>(arm.dynamic_parameter_count());
  const std::string units(model::dynamic_parameter_units(arm));
  std::vector<Channel> channels{
      {"/time", 1, false, "s", "simulated time t"},
      {"/joint/position", n, true, "rad", "joint positions q"},
      {"/joint/velocity", n, true, "rad/s", "joint velocities qdot"},
      {"/joint/acceleration_estimate", n, true, "rad/s^2",
       "joint acceleration used by the controller: alpha = s/(lambda_a s + 1) qdot, or the exact "
       "qddot"},
      {"/task/position", m, true, "m", "end-effector position x = K(q; theta_k)"},
      {"/task/desired", m, true, "m", "desired path x_d"},
      {"/task/impedance_offset", m, true, "m", "impedance filter output x_fe = F(s) f_e, eq. (11)"},
      {"/error/impedance", m, true, "m", "impedance error xi = x_d - x - x_fe, eq. (10)"},
      {"/error/tracking", m, true, "m", "tracking error x_d - x"},
      {"/estimate/kinematic", r, true, "m", "kinematic parameter estimates theta_k_hat, eq. (18)"},
      {"/estimate/dynamic", p, true, units, "dynamic parameter estimates theta_d_hat, eq. (17)"},
      {"/contact/force", m, true, "N", "force f_e the end effector exerts on the environment"},
      {"/contact/inside", 1, false, "1",
       "1 while the end effector is inside the surface (penetration > 0: the contact that the "
       "summary's contact metrics count, for either law), else 0"},
      {"/control/torque_command", n, true, "N m", "commanded torque tau, eq. (16)"},
      {"/control/torque", n, true, "N m", "torque applied to the plant (after saturation)"},
      {"/lyapunov/V", 1, false, "J (mixed)", "Lyapunov function V, eq. (31)"},
      {"/arm/joint_origins", static_cast<std::size_t>(n * m), true, "m",
       "origins of the joints 1..n in task coordinates, K's partial sums with the true theta_k "
       "(joint i's m coordinates in turn; with /task/position they draw the arm)"},
  };
  if (sampled) {
    channels.push_back({"/sensor/joint_position", n, true, "rad",
                        "joint positions the controller measured at its last sample (held)"});
    channels.push_back({"/sensor/joint_velocity", n, true, "rad/s",
                        "joint velocities the controller measured at its last sample (held)"});
    channels.push_back({"/sensor/contact_force", m, true, "N",
                        "contact force the controller measured at its last sample (held)"});
  }
  if (mujoco) {
    channels.push_back(
        {"/contact/points", 1, false, "1", "number of MuJoCo contact points on the tip"});
    channels.push_back({"/contact/normal_force", 1, false, "N",
                        "sum of the contact points' normal force magnitudes"});
    channels.push_back({"/contact/friction_force", 1, false, "N",
                        "sum of the contact points' friction (tangential) force magnitudes"});
  }
  return channels;
}

// The labelled column axes of the channels: joints q1..qn, task axes x1..xm, parameters
// theta_k1..theta_kr and theta_d1..theta_dp (Table 1).
template <model::ArmModel Arm>
std::vector<ColumnAxis> trace_column_axes(const Arm& arm, bool sampled = false) {
  auto names = [](const std::string& stem, int count) {
    std::vector<std::string> labels;
    for (int i = 1; i <= count; ++i) labels.push_back(stem + std::to_string(i));
    return labels;
  };
  const auto joint = names("q", Arm::kJoints), task = names("x", Arm::kTask);
  std::vector<std::string> origins;  // joint1.x1, joint1.x2, ..., jointn.xm
  for (const auto& j : names("joint", Arm::kJoints))
    for (const auto& x : task) origins.push_back(j + "." + x);
  std::vector<ColumnAxis> axes{
      {"/joint/position", "joint", joint},
      {"/joint/velocity", "joint", joint},
      {"/joint/acceleration_estimate", "joint", joint},
      {"/task/position", "task_axis", task},
      {"/task/desired", "task_axis", task},
      {"/task/impedance_offset", "task_axis", task},
      {"/error/impedance", "task_axis", task},
      {"/error/tracking", "task_axis", task},
      {"/estimate/kinematic", "kinematic_parameter",
       names("theta_k", arm.kinematic_parameter_count())},
      {"/estimate/dynamic", "dynamic_parameter", names("theta_d", arm.dynamic_parameter_count())},
      {"/contact/force", "task_axis", task},
      {"/control/torque_command", "joint", joint},
      {"/control/torque", "joint", joint},
      {"/arm/joint_origins", "joint_origin_axis", origins},
  };
  if (sampled) {
    axes.push_back({"/sensor/joint_position", "joint", joint});
    axes.push_back({"/sensor/joint_velocity", "joint", joint});
    axes.push_back({"/sensor/contact_force", "task_axis", task});
  }
  return axes;
}

// Writes one row (the channels' values concatenated in declaration order) into `row`.
template <model::ArmModel Arm, class Physics>
void fill_trace_row(const ClosedLoop<Arm, Physics>& loop,
                    const typename ClosedLoop<Arm, Physics>::State& s,
                    const typename ClosedLoop<Arm, Physics>::Signals& sig, std::span<double> row,
                    bool sampled = false) {
  using Loop = ClosedLoop<Arm, Physics>;
  using L = typename Loop::ControllerLayout;
  std::size_t i = 0;
  auto put = [&](const auto& v) {
    for (Eigen::Index j = 0; j < v.size(); ++j) row[i++] = v[j];
  };
  row[i++] = sig.time;
  put(sig.q);
  put(sig.qd);
  put(sig.acceleration_used);
  put(sig.x);
  put(sig.desired.position);
  put(s.template segment<Loop::m>(Loop::kController + L::kImpedanceOffset));
  put(sig.law.impedance_error);
  put(sig.desired.position - sig.x);
  const auto block = s.template segment<L::kSize>(Loop::kController);
  put(loop.controller().kinematic_estimate(block));
  put(loop.controller().dynamic_estimate(block));
  put(sig.contact.force);
  row[i++] = sig.contact.inside ? 1.0 : 0.0;
  put(sig.torque_command);
  put(sig.torque);
  row[i++] = loop.lyapunov(s, sig);
  const auto& plant = loop.plant();
  const Eigen::Matrix<double, Arm::kTask, Arm::kJoints> origins =
      plant.arm.joint_origins(plant.arm.configure(sig.q), plant.kinematic_parameters);
  for (int joint = 0; joint < Arm::kJoints; ++joint) put(origins.col(joint));
  if (sampled) {
    put(sig.measured.q);
    put(sig.measured.qd);
    put(sig.measured.contact_force);
  }
  if constexpr (!Physics::kClosedForm) {
    row[i++] = sig.contact.points;
    row[i++] = sig.contact.normal;
    row[i++] = sig.contact.friction;
  }
}

}  // namespace aic::simulation
