#pragma once
// The physical plant part: the arm of eq. (7) with friction, the environment's contact force and
// the actuators' torque saturation. Both the continuous and the sampled closed loop compose it;
// it knows nothing of the controller.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>

#include "aic/environment/contact.hpp"
#include "aic/model/arm_model.hpp"

namespace aic::simulation {

template <model::ArmModel Arm>
class PhysicalPlant {
 public:
  static constexpr int n = Arm::kJoints;
  using Scalar = model::scalar_t<Arm>;  // double, or the lanes of points in lockstep
  using Environment = environment::BasicEnvironment<Arm::kTask, Scalar>;
  using Contact = environment::BasicContactForce<Arm::kTask, Scalar>;
  using JointVector = typename Arm::JointVector;
  using TaskVector = typename Arm::TaskVector;
  using JointMatrix = typename Arm::JointMatrix;

  // The closed loops' questions to their plant part (mujoco/plant.hpp is the other one): here
  // eq. (7)'s M and passive torque exist apart, for the exact acceleration source, and the
  // contact force depends on the state alone.
  static constexpr bool kClosedForm = true;

  PhysicalPlant(model::Plant<Arm> plant, Environment environment)
      : plant_(std::move(plant)), environment_(std::move(environment)) {}

  const model::Plant<Arm>& plant() const { return plant_; }
  // The plant's arm model (the Plant's copy).
  const Arm& arm() const { return plant_.arm; }
  const Environment& environment() const { return environment_; }

  // The plant's outputs at (q, q̇): configuration, J(q; θk), x, ẋ and the contact force f_e.
  void observe(const JointVector& q, const JointVector& qd, typename Arm::Configuration& k,
               typename Arm::Jacobian& jac, TaskVector& x, TaskVector& xd, Contact& contact) const {
    model::configure(plant_.arm, q, k);
    jac = plant_.arm.jacobian(k, plant_.kinematic_parameters);
    x = plant_.arm.forward_kinematics(k, plant_.kinematic_parameters);
    xd = jac * qd;
    contact = environment::contact_force(environment_, x, xd);
  }

  // The same under the torque that acts, as a sampled loop reads it: the spring's force does
  // not depend on the torque.
  void observe_under(const JointVector& q, const JointVector& qd, const JointVector& /*torque*/,
                     typename Arm::Configuration& k, typename Arm::Jacobian& jac, TaskVector& x,
                     TaskVector& xd, Contact& contact) const {
    observe(q, qd, k, jac, x, xd, contact);
  }

  JointMatrix inertia(const typename Arm::Configuration& k) const {
    return plant_.arm.inertia(k, plant_.dynamic_parameters);
  }

  // Eq. (7) with friction, M q̈ = τ − C q̇ − g − f_r − Jᵀ f_e: the torque C q̇ + g + f_r + Jᵀ f_e.
  JointVector passive_torque(const typename Arm::Configuration& k, const JointVector& qd,
                             const typename Arm::Jacobian& jac, const Contact& contact) const {
    const auto& th_d = plant_.dynamic_parameters;
    return plant_.arm.coriolis_times_velocity(k, qd, th_d) + plant_.arm.gravity(k, th_d) +
           plant_.friction.torque(qd) + jac.transpose() * contact.force;
  }

  // Eq. (7) solved for the joint acceleration: q̈ = M⁻¹ (τ − passive), with M = inertia(k) and
  // passive = passive_torque(…) at the same (q, q̇). Every loop's plant goes through it.
  static JointVector acceleration(const JointMatrix& inertia, const JointVector& torque,
                                  const JointVector& passive) {
    return inertia.inverse() * (torque - passive);
  }

  // q̈ under the torque τ at a state observe(…) just read: acceleration(inertia(k), τ,
  // passive_torque(k, q̇, J, f_e)).
  JointVector joint_acceleration(const JointVector& /*q*/, const JointVector& qd,
                                 const typename Arm::Configuration& k,
                                 const typename Arm::Jacobian& jac, const Contact& contact,
                                 const JointVector& torque) const {
    return acceleration(inertia(k), torque, passive_torque(k, qd, jac, contact));
  }

  // Eq. (7) with a torque affine in q̈, τ = τ_0 + D q̈ (the law of eq. (16) with δ_M = D q̈ of
  // eq. (25), when the controller uses the exact q̈): M q̈ = τ_0 + D q̈ − passive, solved as
  // q̈ = (M − D)⁻¹ (τ_0 − passive).
  static JointVector acceleration(const JointMatrix& inertia, const JointMatrix& torque_gain,
                                  const JointVector& torque_base, const JointVector& passive) {
    return (inertia - torque_gain).inverse() * (torque_base - passive);
  }

  // The closed-form plant never fails (its divergence is the run loop's finiteness check).
  static std::optional<std::string> take_failure() { return std::nullopt; }

  // τ applied = the command clipped to the torque limits (when saturation is on); true if clipped.
  model::mask_t<Scalar> saturate(const JointVector& command, JointVector& torque) const {
    return model::saturate(plant_, command, torque);
  }

 private:
  model::Plant<Arm> plant_;
  Environment environment_;
};

}  // namespace aic::simulation
