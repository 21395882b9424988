#pragma once
// The paper's two tests of Section 5, built in code: the same values as the shipped scenarios
// configs/paper/test1_unconstrained.yaml and test2_ring_contact.yaml, field by field, which
// tests/core/paper_parameters_test.cpp checks (and the benchmark's yardstick against Test 1).
// Used by the test suite and the benchmarks.

#include <numbers>

#include "aic/model/planar2r.hpp"
#include "aic/simulation/closed_loop.hpp"

namespace aic::simulation::paper {

using Arm = model::Planar2R;

// The run of each test (the paper leaves both open; the scenarios' choices).
inline constexpr double kTest1Duration = 20.0;  // s
inline constexpr double kTest1TimeStep = 1e-4;  // RK4 step h (s)
inline constexpr double kTest2Duration = 24.0;  // s
inline constexpr double kTest2TimeStep = 5e-5;  // RK4 step h (s)

inline model::Plant<Arm> plant() {
  model::Plant<Arm> plant;
  plant.kinematic_parameters << 0.45, 0.45;                        // Table 1
  plant.dynamic_parameters << 2.351, 0.084, 0.102, 38.465, 1.825;  // Table 1
  plant.friction.enabled = true;                                   // Section 5
  plant.friction.viscous << 2.288, 0.175;
  plant.friction.coulomb_positive << 7.17, 1.734;
  plant.friction.coulomb_negative << 8.049, 1.734;
  plant.torque_limits << 150.0, 15.0;
  plant.saturate_torque = true;
  return plant;
}

inline control::ControllerParameters<Arm> test1_controller() {
  control::ControllerParameters<Arm> c;
  c.potential = control::Potential::kPd;
  c.proportional_gain << 15000.0, 15000.0;
  c.derivative_gain << 2000.0, 2000.0;
  c.impedance_inertia << 2.0, 2.0;
  c.impedance_damping << 0.0, 0.0;  // not used in free space
  c.impedance_stiffness << 0.0, 0.0;
  c.dynamic_adaptation_gain << 2000.0, 0.007, 0.8, 200.0, 1.5;
  c.kinematic_adaptation_gain << 1.2, 1.2;
  c.kinematic_filter_weight << 50.0, 50.0;
  c.kinematic_filter_cutoff = 10.0;
  c.acceleration_source = control::AccelerationSource::kFiltered;
  c.acceleration_filter_time_constant = 1.0 / 60.0;
  c.initial_kinematic_estimate << 0.5, 0.6;
  c.initial_dynamic_estimate << 2.0, 0.15, 0.15, 30.0, 1.0;
  return c;
}

inline control::ControllerParameters<Arm> test2_controller() {
  auto c = test1_controller();
  c.impedance_damping << 50.0, 50.0;
  c.impedance_stiffness << 150.0, 150.0;
  c.dynamic_adaptation_gain << 30000.0, 0.1, 5.0, 500.0, 2.5;
  c.kinematic_adaptation_gain << 5.0, 5.0;
  return c;
}

inline path::Lissajous test1_path() {
  return {Eigen::Vector2d{0.35, -0.4}, 0.25, Eigen::Vector2d{3.0, 2.0}};  // eq. (39)
}

inline path::Circle test2_path() {
  return {Eigen::Vector2d{0.5, -0.4}, 0.25, std::numbers::pi / 4.0};  // eq. (41)
}

inline environment::Ring test2_ring(
    environment::ContactLaw law = environment::ContactLaw::kUnilateral) {
  return {Eigen::Vector2d{0.5, -0.4}, 0.24, 5000.0, 0.0, law};  // eqs. (42)-(43)
}

inline ClosedLoop<Arm> test1() {
  return {plant(), test1_controller(), environment::FreeSpace{}, test1_path()};
}

inline ClosedLoop<Arm> test2() {
  return {plant(), test2_controller(), test2_ring(), test2_path()};
}

// Initial postures: x(0) of each test with the negative elbow (q2 < 0; see README).
inline Arm::JointVector test1_initial_joints() {
  return *Arm{}.inverse_kinematics({0.45, -0.45}, plant().kinematic_parameters,
                                   model::Elbow::kNegative);
}
inline Arm::JointVector test2_initial_joints() {
  return *Arm{}.inverse_kinematics({0.5, -0.64}, plant().kinematic_parameters,
                                   model::Elbow::kNegative);
}

}  // namespace aic::simulation::paper
