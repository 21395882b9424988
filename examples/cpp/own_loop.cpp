// The sampled controller of the digital Test 1 (1 kHz) in a loop written here: the plant is
// integrated with RK4 at the scenario's time step with the torque held between samples, and at
// each sample the controller gets the measurement and returns the torque. The loop gives the
// joint positions of runner::run's trace bit for bit. Then parameters built in C++ that fail
// control::validate, and the controller refusing them.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>

#include "aic/control/stepped_controller.hpp"
#include "aic/io/scenario.hpp"
#include "aic/model/planar2r.hpp"
#include "aic/runner/runner.hpp"
#include "aic/simulation/rk4.hpp"

using Arm = aic::model::Planar2R;

int main() {
  try {
    aic::io::Scenario scenario = aic::io::load_scenario(
        AIC_SHARE_DIR "/configs/digital/test1_1khz.yaml", {"simulation.duration=0.5"});
    scenario.sensors = {};  // ideal sensors: the controller reads the plant's own q, q̇, f_e
    const aic::runner::RunOutput reference = aic::runner::run(scenario, {});

    // The scenario's plant and controller parameters, as runner::run builds them.
    const Arm arm;
    const auto loop = aic::runner::build_closed_loop(arm, scenario);
    const auto& plant = loop.physical_plant();
    const double h = scenario.simulation.time_step, period = *scenario.controller.sample_period;
    const auto per_sample = static_cast<std::int64_t>(std::llround(period / h));
    const Arm::JointVector q0 = aic::runner::initial_joint_position(arm, scenario);
    const Arm::JointVector qd0 = Arm::JointVector::Zero();
    const Arm::TaskVector x0 =
        arm.forward_kinematics(arm.configure(q0), loop.plant().kinematic_parameters);
    aic::control::SteppedController<Arm> controller(loop.controller(), period, x0, q0, qd0);

    using State = Eigen::Matrix<double, 4, 1>;  // (q, q̇)
    State y;
    y << q0, qd0;
    Arm::JointVector torque = Arm::JointVector::Zero();
    struct Observed {
      Arm::Configuration k;
      Arm::Jacobian jac;
      Arm::TaskVector x, xd;
      aic::environment::BasicContactForce<Arm::kTask> contact;
    };
    auto observe = [&](const State& s) {
      Observed o;
      plant.observe(s.head<2>(), s.tail<2>(), o.k, o.jac, o.x, o.xd, o.contact);
      return o;
    };
    auto dynamics = [&](double, const State& s, State& ds) {
      const Observed o = observe(s);
      ds.head<2>() = s.tail<2>();
      ds.tail<2>() = plant.acceleration(plant.inertia(o.k), torque,
                                        plant.passive_torque(o.k, s.tail<2>(), o.jac, o.contact));
    };
    aic::simulation::Rk4<State> rk4;
    const auto& logged = reference.traces["/joint/position"];
    std::size_t row = 0, differing = 0;
    const std::int64_t steps = aic::simulation::step_count(scenario.simulation.duration, h);
    for (std::int64_t k = 0; k < steps; ++k) {
      const double t = static_cast<double>(k) * h;
      if (k % per_sample == 0) {
        if (std::memcmp(y.data(), logged.data() + 2 * row, 2 * sizeof(double)) != 0) ++differing;
        ++row;
        const Observed o = observe(y);
        aic::control::SteppedController<Arm>::Measurement m;
        m.q = y.head<2>();
        m.qd = y.tail<2>();
        m.x = o.x;
        m.contact_force = o.contact.force;
        const auto reference_now = loop.reference(aic::path::sample(loop.desired_path(), t));
        plant.saturate(controller.update(m, reference_now), torque);
      }
      rk4.step(dynamics, t, y, h);
    }
    std::printf("samples: %lld, theta_k: [%.6f, %.6f] m\n", controller.samples(),
                controller.kinematic_estimate()[0], controller.kinematic_estimate()[1]);
    std::printf("joint positions equal to runner::run's bit for bit: %s (%zu of %zu differ)\n",
                differing == 0 ? "yes" : "no", differing, row);

    // Parameters built in C++: validate names every problem, the controller refuses them.
    aic::control::ControllerParameters<Arm> p = loop.controller().parameters();
    p.impedance_inertia[0] = 0.0;
    p.kinematic_filter_cutoff = std::nan("");
    for (const auto& problem : aic::control::validate(p))
      std::printf("problem: %s: %s\n", problem.field.c_str(), problem.message.c_str());
    try {
      const aic::control::AdaptiveImpedanceController<Arm> refused(p);
      std::printf("constructed\n");
      return 1;
    } catch (const aic::control::InvalidParameters& e) {
      std::printf("refused: %zu problems\n", e.problems().size());
    }
    return differing == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "own_loop: %s\n", e.what());
    return 1;
  }
}
