#include <cmath>
#include <sstream>

#include "aic/io/mujoco_plant.hpp"
#include "aic/runner/runner.hpp"
#include "aic/source_revision.hpp"

namespace aic::runner {
namespace {

// The alternative of a variant of one dimension as the same type in a variant of another: the
// loader accepts only an environment and a path of the arm's task dimension.
template <class To, class From>
To of_dimension(const From& from, int m, const char* key, const std::string& name) {
  return std::visit(
      [&](const auto& alternative) -> To {
        if constexpr (std::is_constructible_v<To, decltype(alternative)>) {
          return To(alternative);
        } else {
          throw io::ConfigError({std::string(key) + ": " + name + " is not written for a task of " +
                                 std::to_string(m) + " coordinates (the arm's)"});
        }
      },
      from);
}

}  // namespace

std::string software_version() {
  return AIC_VERSION;
}
std::string source_revision() {
  return AIC_SOURCE_REVISION;
}

template <model::ArmModel Arm>
typename Arm::JointVector initial_joint_position(const Arm& arm, const io::Scenario& s) {
  const auto& init = s.arm.initial;
  if (init.joint_position)
    return fixed_vector<Arm::kJoints>(*init.joint_position, "arm.initial.joint_position");
  const int r = arm.kinematic_parameter_count();
  const auto lengths = sized_vector<typename Arm::KinematicParameters>(
      s.arm.kinematic_parameters, r, "arm.kinematic_parameters");
  const typename Arm::TaskVector x =
      fixed_vector<Arm::kTask>(init.task_position.value(), "arm.initial.task_position");
  const model::Elbow elbow = init.elbow.value_or(model::Elbow::kPositive);
  const auto q = arm.inverse_kinematics(x, lengths, elbow);
  if (!q) {
    std::ostringstream msg;
    msg << "arm.initial.task_position: [";
    for (int i = 0; i < x.size(); ++i) msg << (i ? ", " : "") << x[i];
    msg << "] is out of reach of the arm ("
        << "distance " << x.norm() << " m from the base";
    if constexpr (requires { arm.reach(lengths); }) {
      const auto reach = arm.reach(lengths);
      msg << "; reachable: " << reach.inner << " to " << reach.outer << " m";
    }
    msg << ")";
    throw io::ConfigError({msg.str()});
  }
  return *q;
}

template <model::ArmModel Arm>
model::Plant<Arm> plant_of(const Arm& arm, const io::Scenario& s) {
  using KinematicParameters = typename Arm::KinematicParameters;
  using DynamicParameters = typename Arm::DynamicParameters;
  const int r = arm.kinematic_parameter_count();
  const int pc = arm.dynamic_parameter_count();
  model::Plant<Arm> plant{arm};
  plant.kinematic_parameters =
      sized_vector<KinematicParameters>(s.arm.kinematic_parameters, r, "arm.kinematic_parameters");
  plant.dynamic_parameters =
      sized_vector<DynamicParameters>(s.arm.dynamic_parameters, pc, "arm.dynamic_parameters");
  plant.friction.enabled = s.arm.friction.enabled;
  if (s.arm.friction.enabled) {
    plant.friction.viscous =
        fixed_vector<Arm::kJoints>(s.arm.friction.viscous, "arm.friction.viscous");
    plant.friction.coulomb_positive = fixed_vector<Arm::kJoints>(s.arm.friction.coulomb_positive,
                                                                 "arm.friction.coulomb_positive");
    plant.friction.coulomb_negative = fixed_vector<Arm::kJoints>(s.arm.friction.coulomb_negative,
                                                                 "arm.friction.coulomb_negative");
  }
  plant.torque_limits = fixed_vector<Arm::kJoints>(s.arm.torque_limits, "arm.torque_limits");
  plant.saturate_torque = s.arm.saturate_torque;
  return plant;
}

template <model::ArmModel Arm>
control::ControllerParameters<Arm> controller_parameters(const Arm& arm, const io::Scenario& s) {
  using KinematicParameters = typename Arm::KinematicParameters;
  using DynamicParameters = typename Arm::DynamicParameters;
  const int r = arm.kinematic_parameter_count();
  const int pc = arm.dynamic_parameter_count();
  const auto& c = s.controller;
  control::ControllerParameters<Arm> p{arm};
  p.potential = c.potential;
  p.proportional_gain =
      fixed_vector<Arm::kTask>(c.proportional_gain, "controller.proportional_gain");
  p.derivative_gain = fixed_vector<Arm::kTask>(c.derivative_gain, "controller.derivative_gain");
  p.impedance_inertia =
      fixed_vector<Arm::kTask>(c.impedance.inertia, "controller.impedance.inertia");
  // In free space B_d and K_d may be left out: f_e ≡ 0 keeps the filter at rest whatever they are.
  p.impedance_damping =
      c.impedance.damping
          ? fixed_vector<Arm::kTask>(*c.impedance.damping, "controller.impedance.damping")
          : Arm::TaskVector::Zero().eval();
  p.impedance_stiffness =
      c.impedance.stiffness
          ? fixed_vector<Arm::kTask>(*c.impedance.stiffness, "controller.impedance.stiffness")
          : Arm::TaskVector::Zero().eval();
  p.dynamic_adaptation_gain = sized_vector<DynamicParameters>(c.adaptation.dynamic_gain, pc,
                                                              "controller.adaptation.dynamic_gain");
  p.kinematic_adaptation_gain = sized_vector<KinematicParameters>(
      c.adaptation.kinematic_gain, r, "controller.adaptation.kinematic_gain");
  p.kinematic_filter_weight = fixed_vector<Arm::kTask>(
      c.adaptation.kinematic_filter_weight, "controller.adaptation.kinematic_filter_weight");
  p.kinematic_filter_cutoff = c.kinematic_filter_cutoff;
  p.acceleration_source = c.acceleration_source;
  // With the exact source the velocity filter is still integrated (its rate must be finite).
  p.acceleration_filter_time_constant = c.acceleration_filter_time_constant.value_or(1.0);
  p.jacobian_rate = c.jacobian_rate;
  p.initial_kinematic_estimate = sized_vector<KinematicParameters>(
      c.initial_estimates.kinematic, r, "controller.initial_estimates.kinematic");
  p.initial_dynamic_estimate = sized_vector<DynamicParameters>(
      c.initial_estimates.dynamic, pc, "controller.initial_estimates.dynamic");
  p.tanh_scale = c.tanh_scale.value_or(1.0);
  // Robust adaptation options, each off when its keys are absent.
  const auto& ra = c.robust_adaptation;
  if (ra.dynamic_lower_bound && ra.dynamic_upper_bound) {
    p.robust.dynamic.project = true;
    p.robust.dynamic.lower = sized_vector<DynamicParameters>(
        *ra.dynamic_lower_bound, pc, "controller.robust_adaptation.dynamic_lower_bound");
    p.robust.dynamic.upper = sized_vector<DynamicParameters>(
        *ra.dynamic_upper_bound, pc, "controller.robust_adaptation.dynamic_upper_bound");
  }
  if (ra.kinematic_lower_bound && ra.kinematic_upper_bound) {
    p.robust.kinematic.project = true;
    p.robust.kinematic.lower = sized_vector<KinematicParameters>(
        *ra.kinematic_lower_bound, r, "controller.robust_adaptation.kinematic_lower_bound");
    p.robust.kinematic.upper = sized_vector<KinematicParameters>(
        *ra.kinematic_upper_bound, r, "controller.robust_adaptation.kinematic_upper_bound");
  }
  p.robust.dynamic.leakage = ra.dynamic_leakage.value_or(0.0);
  p.robust.kinematic.leakage = ra.kinematic_leakage.value_or(0.0);
  p.robust.dead_zone = ra.dead_zone.value_or(0.0);
  // The law's own checks (control::validate), with the scenario's keys: a Scenario built in code
  // may hold what the loader would refuse (a NaN where no rule looks).
  std::vector<control::ParameterProblem> problems = control::validate(p);
  if (!problems.empty()) {
    std::vector<std::string> lines;
    for (const auto& problem : problems) lines.push_back(problem.field + ": " + problem.message);
    throw io::ConfigError(std::move(lines));
  }
  return p;
}

template <model::ArmModel Arm>
simulation::ClosedLoop<Arm> build_closed_loop(const Arm& arm, const io::Scenario& s) {
  return simulation::ClosedLoop<Arm>(plant_of(arm, s), controller_parameters(arm, s),
                                     task_environment<Arm::kTask>(s), task_path<Arm::kTask>(s));
}

template <model::ArmModel Arm>
simulation::ClosedLoop<Arm, mujoco::Plant<Arm>> build_mujoco_loop(const Arm& arm,
                                                                  const io::Scenario& s) {
  if (s.plant.type != io::PlantType::mujoco) {
    throw io::ConfigError({"plant.type: the scenario's plant is not mujoco"});
  }
  const auto environment = task_environment<Arm::kTask>(s);
  try {
    mujoco::Plant<Arm> plant(plant_of(arm, s), environment, io::load_mujoco_model(s));
    return simulation::ClosedLoop<Arm, mujoco::Plant<Arm>>(
        std::move(plant), controller_parameters(arm, s), task_path<Arm::kTask>(s));
  } catch (const mujoco::ModelError& e) {
    throw io::ConfigError({"plant.model: " + std::string(e.what())});
  } catch (const std::invalid_argument& e) {
    throw io::ConfigError({"plant.type: " + std::string(e.what())});
  }
}

control::KinematicDiscretization kinematic_discretization(const io::Scenario& s) {
  return s.controller.kinematic_discretization.value_or(
      control::KinematicDiscretization::kConsistent);
}

template <int M>
environment::BasicEnvironment<M> task_environment(const io::Scenario& s) {
  auto env = of_dimension<environment::BasicEnvironment<M>>(
      s.environment, M, "environment.type", std::string(io::to_string(s.environment)));
  // The plant's normal: the loader's unit normal, normalised once more as the plant has always
  // been given it (Eigen's normalized(); it may differ from the loader's in the last bit).
  if (auto* half = std::get_if<environment::HalfSpace<M>>(&env))
    half->normal = half->normal.normalized();
  return env;
}

template <int M>
path::BasicDesiredPath<M> task_path(const io::Scenario& s) {
  return of_dimension<path::BasicDesiredPath<M>>(s.path, M, "path.type",
                                                 std::string(io::to_string(s.path)));
}

std::size_t serial_joints(const io::Scenario& s) {
  const auto& d = s.arm.description;
  return d && d->chain ? d->chain->joints.size() : 0;
}

template <int N>
chain::SerialArm<N> serial_arm(const io::Scenario& s) {
  const auto& d = s.arm.description;
  if (!d || !d->chain) {
    throw io::ConfigError(
        {"arm.description: a serial arm needs its description loaded (load the "
         "scenario with io::load_scenario or io::parse_scenario)"});
  }
  try {
    return chain::SerialArm<N>(*d->chain, io::gravity_of(*d));
  } catch (const std::invalid_argument& e) {
    throw io::ConfigError({"arm.description: " + std::string(e.what())});
  }
}

void validate_scenario(const io::Scenario& s) {
  const std::vector<io::Problem> problems = io::validate(s);
  if (problems.empty()) return;
  std::vector<std::string> lines;
  for (const io::Problem& p : problems) lines.push_back(p.key + ": " + p.message);
  throw io::ConfigError(std::move(lines));
}

void check_scenario(const io::Scenario& s) {
  validate_scenario(s);
  with_arm_model(s, [&s](const auto& arm) {
    if (s.plant.type == io::PlantType::mujoco) {
      (void)build_mujoco_loop(arm, s);
    } else {
      (void)build_closed_loop(arm, s);
    }
    (void)initial_joint_position(arm, s);
  });
}

template simulation::ClosedLoop<model::Planar2R> build_closed_loop<model::Planar2R>(
    const model::Planar2R&, const io::Scenario&);
template simulation::ClosedLoop<model::Planar2RHorizontal>
build_closed_loop<model::Planar2RHorizontal>(const model::Planar2RHorizontal&, const io::Scenario&);
template model::Planar2R::JointVector initial_joint_position<model::Planar2R>(
    const model::Planar2R&, const io::Scenario&);
template model::Planar2RHorizontal::JointVector initial_joint_position<model::Planar2RHorizontal>(
    const model::Planar2RHorizontal&, const io::Scenario&);
template simulation::ClosedLoop<chain::SerialArm<2>> build_closed_loop<chain::SerialArm<2>>(
    const chain::SerialArm<2>&, const io::Scenario&);
template chain::SerialArm<2>::JointVector initial_joint_position<chain::SerialArm<2>>(
    const chain::SerialArm<2>&, const io::Scenario&);
template simulation::ClosedLoop<chain::SerialArm<3>> build_closed_loop<chain::SerialArm<3>>(
    const chain::SerialArm<3>&, const io::Scenario&);
template chain::SerialArm<3>::JointVector initial_joint_position<chain::SerialArm<3>>(
    const chain::SerialArm<3>&, const io::Scenario&);
template simulation::ClosedLoop<model::Planar2R, mujoco::Plant<model::Planar2R>>
build_mujoco_loop<model::Planar2R>(const model::Planar2R&, const io::Scenario&);
template simulation::ClosedLoop<model::Planar2RHorizontal, mujoco::Plant<model::Planar2RHorizontal>>
build_mujoco_loop<model::Planar2RHorizontal>(const model::Planar2RHorizontal&, const io::Scenario&);
template simulation::ClosedLoop<chain::SerialArm<2>, mujoco::Plant<chain::SerialArm<2>>>
build_mujoco_loop<chain::SerialArm<2>>(const chain::SerialArm<2>&, const io::Scenario&);
template simulation::ClosedLoop<chain::SerialArm<3>, mujoco::Plant<chain::SerialArm<3>>>
build_mujoco_loop<chain::SerialArm<3>>(const chain::SerialArm<3>&, const io::Scenario&);
template chain::SerialArm<2> serial_arm<2>(const io::Scenario&);
template chain::SerialArm<3> serial_arm<3>(const io::Scenario&);
template environment::BasicEnvironment<2> task_environment<2>(const io::Scenario&);
template environment::BasicEnvironment<3> task_environment<3>(const io::Scenario&);
template path::BasicDesiredPath<2> task_path<2>(const io::Scenario&);
template path::BasicDesiredPath<3> task_path<3>(const io::Scenario&);

}  // namespace aic::runner
