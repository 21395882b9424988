#pragma once
// The continuous closed loop: it composes the parts (the physical plant with friction, contact
// and saturation, physical_plant.hpp; the reference, the desired path; ideal sensors; the
// adaptive impedance controller) with the controller integrated together with the plant. Its
// state is one fixed-size vector [q; q̇; controller block] that a single integrator advances;
// `evaluate` is a pure function of (time, state). sampled_loop.hpp composes the same parts with
// a sampled controller.

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "aic/control/adaptive_impedance.hpp"
#include "aic/environment/contact.hpp"
#include "aic/model/arm_model.hpp"
#include "aic/model/singularity.hpp"
#include "aic/path/desired_path.hpp"
#include "aic/simulation/loop_hooks.hpp"
#include "aic/simulation/physical_plant.hpp"

// The closed loop's hot path is flattened (every part it composes inlined into it; README,
// "Speed"). Instrumented builds (AIC_SANITIZE, AIC_SANITIZE_THREAD) define AIC_NO_FLATTEN: there
// flattening the many instantiations of a runner translation unit took GCC 12 over ten minutes
// and 3 GB, for no use. Inlining does not change the arithmetic, so the results are the same.
#if defined(AIC_NO_FLATTEN)
#define AIC_FLATTEN
#else
#define AIC_FLATTEN [[gnu::flatten]]
#endif

namespace aic::simulation {

// Everything worth logging at one instant of a closed loop.
template <model::ArmModel Arm>
struct LoopSignals {
  using JointVector = typename Arm::JointVector;
  using TaskVector = typename Arm::TaskVector;
  using Controller = control::AdaptiveImpedanceController<Arm>;
  using Scalar = model::scalar_t<Arm>;
  double time = 0.0;  // the same for every point in lockstep
  JointVector q, qd;
  JointVector acceleration_used;  // α (filtered source) or q̈ (exact source)
  JointVector acceleration;       // the plant's q̈
  TaskVector x, xd;               // true task position and velocity
  path::BasicPathSample<Arm::kTask> desired;
  environment::BasicContactForce<Arm::kTask, Scalar> contact;
  JointVector torque_command;  // τ of eq. (16)
  JointVector torque;          // τ applied to the plant
  model::mask_t<Scalar> saturated = model::mask_t<Scalar>(false);
  typename Controller::Law law;
  // What a sampled controller measured at its last sample (its sensors' output, held between
  // samples); the continuous loop, whose sensors are ideal, leaves it unset.
  typename Controller::Measurement measured;
};

// Physics: the plant part, PhysicalPlant<Arm> (eq. (7) and the spring contact) or a
// mujoco::Plant<Arm> (MuJoCo's dynamics and contacts).
template <model::ArmModel Arm, class Physics = PhysicalPlant<Arm>>
class ClosedLoop {
 public:
  using ArmModel = Arm;
  using PlantPart = Physics;
  static constexpr int n = Arm::kJoints;
  static constexpr int m = Arm::kTask;
  static constexpr int r = Arm::kKinematicParameters;
  static constexpr int p = Arm::kDynamicParameters;

  using Controller = control::AdaptiveImpedanceController<Arm>;
  using ControllerLayout = typename Controller::Layout;
  static constexpr int kJointPosition = 0;
  static constexpr int kJointVelocity = n;
  static constexpr int kController = 2 * n;
  static constexpr int kStateSize = kController + ControllerLayout::kSize;
  using Scalar = model::scalar_t<Arm>;  // double, or the lanes of points in lockstep
  using State = Eigen::Matrix<Scalar, kStateSize, 1>;

  using JointVector = typename Arm::JointVector;
  using TaskVector = typename Arm::TaskVector;
  using JointMatrix = typename Arm::JointMatrix;

  // The run loop's hooks it has (loop_hooks.hpp): the clamp of the estimates after each step.
  static constexpr LoopHooks kHooks{.after_step = true};

  // Everything worth logging at one instant (the same type for every plant part).
  using Signals = LoopSignals<Arm>;

  // The plant and the controller each bring their copy of the arm model (model::Plant::arm,
  // control::ControllerParameters::arm); the loop holds both, by value. Throws
  // std::invalid_argument when their parameter counts differ (a model whose r or p is known only
  // at run time) or a vector's length is not its arm's count.
  ClosedLoop(model::Plant<Arm> plant, control::ControllerParameters<Arm> controller,
             environment::BasicEnvironment<Arm::kTask, Scalar> environment,
             path::BasicDesiredPath<Arm::kTask> desired_path) requires
      std::is_same_v<Physics, PhysicalPlant<Arm>>
      : ClosedLoop(PhysicalPlant<Arm>(checked(std::move(plant), controller),
                                      std::move(environment)),
                   controller, std::move(desired_path)) {}

  // From a plant part built already. Throws std::invalid_argument for the exact acceleration
  // source with a plant part that has not eq. (7)'s terms apart. A plant part whose contact force
  // depends on the torque (mujoco/plant.hpp) reads no contact here, where f_e is read before τ is
  // computed: the continuous controller runs it in free space only (the runner's rule); the
  // sampled loop reads it under the torque it holds.
  ClosedLoop(Physics physics, control::ControllerParameters<Arm> controller,
             path::BasicDesiredPath<Arm::kTask> desired_path)
      : physical_(std::move(physics)),
        controller_(std::move(controller)),
        path_(std::move(desired_path)),
        shared_configuration_(model::same_configuration(physical_.arm(), controller_.arm())) {
    if constexpr (!Physics::kClosedForm) {
      if (controller_.parameters().acceleration_source == control::AccelerationSource::kExact) {
        throw std::invalid_argument(
            "closed loop: the exact acceleration source solves eq. (7) with M and the passive "
            "torque apart, which a MuJoCo plant does not give; use the filtered source");
      }
    }
  }

  const ClosedLoop& continuous() const { return *this; }
  const model::Plant<Arm>& plant() const { return physical_.plant(); }
  // The arm model the controller computes with (the plant's copy: physical_plant().arm()).
  const Arm& arm() const { return controller_.arm(); }
  const Physics& physical_plant() const { return physical_; }
  const Controller& controller() const { return controller_; }
  const environment::BasicEnvironment<Arm::kTask, Scalar>& environment() const {
    return physical_.environment();
  }
  const path::BasicDesiredPath<Arm::kTask>& desired_path() const { return path_; }

  // The reference part: the desired path at time t, as the controller takes it.
  static typename Controller::Reference reference(const path::BasicPathSample<Arm::kTask>& d) {
    // The same path for every point in lockstep: each lane its copy.
    return {d.position.template cast<Scalar>(), d.velocity.template cast<Scalar>(),
            d.acceleration.template cast<Scalar>()};
  }

  State initial_state(const JointVector& q0, const JointVector& qd0) const {
    State s;
    s.template segment<n>(kJointPosition) = q0;
    s.template segment<n>(kJointVelocity) = qd0;
    const Arm& arm = physical_.arm();
    const auto k = arm.configure(q0);
    s.template segment<ControllerLayout::kSize>(kController) =
        controller_.initial_state(arm.forward_kinematics(k, plant().kinematic_parameters), qd0);
    return s;
  }

  // The desired path at time t: the part of an evaluation that depends on t alone.
  path::BasicPathSample<Arm::kTask> desired(double t) const { return path::sample(path_, t); }

  // ds = f(t, s); fills `sig` with the instant's signals.
  void evaluate(double t, const State& s, State& ds, Signals& sig) const {
    evaluate(t, desired(t), s, ds, sig);
  }

  // The same with the desired path at t given (`desired(t)`): the run loop samples it once for
  // the two RK4 stages at t + h/2. The hot path of a run: flattened, so that every part it
  // composes is inlined into it whatever else calls them.
  AIC_FLATTEN void evaluate(double t, const path::BasicPathSample<Arm::kTask>& desired,
                            const State& s, State& ds, Signals& sig) const {
    sig.time = t;
    sig.q = s.template segment<n>(kJointPosition);
    sig.qd = s.template segment<n>(kJointVelocity);
    const typename Controller::StateView cs(s.data() + kController);

    // Plant outputs, the reference, and ideal sensors: the controller measures the true signals.
    // The plant's configuration of q is the law's when the two arms configure alike.
    auto& law = sig.law;
    typename Arm::Configuration plant_configuration;  // used only when they do not
    typename Arm::Configuration& k =
        shared_configuration_ ? law.configuration : plant_configuration;
    typename Arm::Jacobian jac;
    physical_.observe(sig.q, sig.qd, k, jac, sig.x, sig.xd, sig.contact);
    sig.desired = desired;
    const typename Controller::Measurement y{sig.q, sig.qd, sig.x, sig.contact.force};
    if (shared_configuration_) {
      controller_.torque_configured(y, reference(sig.desired), cs, law);
    } else {
      controller_.torque(y, reference(sig.desired), cs, law);
    }

    if (controller_.parameters().acceleration_source == control::AccelerationSource::kFiltered) {
      sig.acceleration_used = law.filtered_acceleration;
      sig.torque_command = Controller::command(law, sig.acceleration_used);
      sig.saturated = physical_.saturate(sig.torque_command, sig.torque);
      sig.acceleration =
          physical_.joint_acceleration(sig.q, sig.qd, k, jac, sig.contact, sig.torque);
    } else if constexpr (Physics::kClosedForm) {
      // The algebraic loop τ = τ_0 + (M̂ − M̂0) q̈,  M q̈ = τ − passive, solved exactly:
      // (M − M̂ + M̂0) q̈ = τ_0 − passive. When saturation clips τ, the plant's q̈ is recomputed
      // from the clipped torque and the controller keeps using it.
      const JointMatrix inertia = physical_.inertia(k);
      const JointVector passive = physical_.passive_torque(k, sig.qd, jac, sig.contact);
      sig.acceleration =
          physical_.acceleration(inertia, law.acceleration_gain, law.torque_base, passive);
      sig.torque_command = Controller::command(law, sig.acceleration);
      sig.saturated = physical_.saturate(sig.torque_command, sig.torque);
      if (model::any(sig.saturated)) {
        const JointVector clipped = physical_.acceleration(inertia, sig.torque, passive);
        for (int i = 0; i < n; ++i) {
          sig.acceleration[i] = model::select(sig.saturated, clipped[i], sig.acceleration[i]);
        }
      }
      sig.acceleration_used = sig.acceleration;
    }

    ds.template segment<n>(kJointPosition) = sig.qd;
    ds.template segment<n>(kJointVelocity) = sig.acceleration;
    controller_.rates(y, cs, law, sig.acceleration_used,
                      typename Controller::RateView(ds.data() + kController));
  }

  void derivative(double t, const State& s, State& ds) const {
    Signals sig;
    evaluate(t, desired(t), s, ds, sig);
  }
  // The same, returning det Ĵ at (t, s): the run loop watches its sign over the RK4 stages.
  AIC_FLATTEN Scalar derivative(double t, const path::BasicPathSample<Arm::kTask>& desired,
                                const State& s, State& ds) const {
    Signals sig;
    evaluate(t, desired, s, ds, sig);
    return sig.law.estimated_jacobian.determinant();
  }

  // A matrix that the law inverts, found singular at an instant: its name and value.
  struct Singularity {
    const char* matrix;  // what it is, with its symbol
    JointMatrix value;
    double relative_determinant;  // model::relative_determinant of value
  };

  // Whether a matrix the instant's law inverts is singular (model/singularity.hpp): Ĵ in eq.
  // (16), M̂0 and the plant's M for a model without an exact check of them over every q, and with
  // the exact acceleration M − M̂ + M̂0 of the algebraic loop. A matrix with a
  // non-finite entry is not judged (its state is the divergence check's). For signals just
  // evaluated (the continuous loop's, or a sampled loop's, whose law is its last sample's).
  std::optional<Singularity> singular_matrix(const Signals& sig) const {
    const JointMatrix jacobian = sig.law.estimated_jacobian;
    if (const auto rj = model::singular_relative_determinant<n>(jacobian)) {
      return Singularity{"the estimated Jacobian \u0134 = J(q; \u03b8\u0302k)", jacobian, *rj};
    }
    if constexpr (!model::ExactInertiaCheck<Arm>) {
      // The law inverts M̂0 (eqs. 17, 18) and the plant M at every instant; a model with an exact
      // check over every q (model/arm_model.hpp) has both checked once, at load.
      if (const auto ri = model::singular_relative_determinant<n>(sig.law.initial_inertia)) {
        return Singularity{"the initial inertia estimate M\u0302\u2080 = M(q; \u03b8\u0302d(0))",
                           sig.law.initial_inertia, *ri};
      }
      // At the plant's q (a sampled loop's law is at its last sample's measured q).
      const JointMatrix plant_inertia = physical_.inertia(physical_.arm().configure(sig.q));
      if (const auto rp = model::singular_relative_determinant<n>(plant_inertia)) {
        return Singularity{"the plant's inertia M(q; \u03b8d)", plant_inertia, *rp};
      }
    }
    if (Physics::kClosedForm &&
        controller_.parameters().acceleration_source == control::AccelerationSource::kExact) {
      const JointMatrix loop = physical_.inertia(sig.law.configuration) - sig.law.acceleration_gain;
      if (const auto rl = model::singular_relative_determinant<n>(loop)) {
        return Singularity{"M \u2212 M\u0302 + M\u0302\u2080 of the exact-acceleration loop", loop,
                           *rl};
      }
    }
    return std::nullopt;
  }

  // After every RK4 step: with parameter projection, the estimates are clamped to their bounds
  // (control/robust_adaptation.hpp); nothing otherwise.
  void after_step(State& s) const {
    controller_.clamp_estimates(s.template segment<ControllerLayout::kSize>(kController));
  }

  // V of eq. (31) for a state whose signals were just evaluated.
  double lyapunov(const State& s, const Signals& sig) const {
    return controller_.lyapunov(sig.law, typename Controller::StateView(s.data() + kController),
                                plant().kinematic_parameters, plant().dynamic_parameters);
  }

  // The right-hand side of eq. (32) for the same state.
  double lyapunov_rate_claimed(const State& s, const Signals& sig) const {
    return controller_.lyapunov_rate_claimed(sig.law,
                                             typename Controller::StateView(s.data() + kController),
                                             plant().kinematic_parameters);
  }

  // A readable name of the state component i, for divergence reports.
  static std::string state_name(int i) {
    auto indexed = [](const char* what, int j) {
      return std::string(what) + "[" + std::to_string(j) + "]";
    };
    if (i < kJointVelocity) return indexed("joint position q", i);
    if (i < kController) return indexed("joint velocity q\u0307", i - n);
    const int c = i - kController;
    using L = ControllerLayout;
    if (c < L::kDynamicEstimate) return indexed("kinematic estimate \u03b8\u0302k", c);
    if (c < L::kImpedanceOffset)
      return indexed("dynamic estimate \u03b8\u0302d", c - L::kDynamicEstimate);
    if (c < L::kImpedanceOffsetRate)
      return indexed("impedance offset x_fe", c - L::kImpedanceOffset);
    if (c < L::kPositionLowPass)
      return indexed("impedance offset rate \u1e8b_fe", c - L::kImpedanceOffsetRate);
    if (c < L::kRegressorFilter) return indexed("position filter of z", c - L::kPositionLowPass);
    if (c < L::kVelocityLowPass) return indexed("regressor filter W_k", c - L::kRegressorFilter);
    return indexed("velocity filter of \u03b1", c - L::kVelocityLowPass);
  }

 private:
  static model::Plant<Arm> checked(model::Plant<Arm> plant,
                                   const control::ControllerParameters<Arm>& controller) {
    if constexpr (r == Eigen::Dynamic || p == Eigen::Dynamic) {
      const int rc = plant.arm.kinematic_parameter_count();
      const int pc = plant.arm.dynamic_parameter_count();
      if (rc != controller.arm.kinematic_parameter_count() ||
          pc != controller.arm.dynamic_parameter_count() ||
          plant.kinematic_parameters.size() != rc || plant.dynamic_parameters.size() != pc) {
        throw std::invalid_argument(
            "closed loop: the plant's and the controller's arms, or the plant's parameter vectors, "
            "have different parameter counts");
      }
    }
    return plant;
  }

  Physics physical_;
  Controller controller_;
  path::BasicDesiredPath<Arm::kTask> path_;
  // The controller's arm configures q as the plant's: evaluate configures once for both.
  bool shared_configuration_;
};

}  // namespace aic::simulation
