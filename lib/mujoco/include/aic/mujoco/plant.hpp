#pragma once
// The MuJoCo plant: the physical plant part of the closed loops (simulation/physical_plant.hpp
// is the closed-form one) with MuJoCo's rigid-body dynamics and contacts in place of eq. (7) and
// the spring model. The loops' fixed-step RK4 integrates it: q̈ of a state and a torque is
// MuJoCo's forward dynamics (mj_forward), with the constraint solver's warm start off, so that q̈
// is a pure function of (q, q̇, τ) and every run of a scenario is the same, bit for bit
// (docs/mujoco.md). Friction (arm.friction) and saturation are the closed-form plant's.
//
// A force sensor's reading depends on the torque that acts: MuJoCo's contact force is the
// constraint solver's, which depends on the acceleration the torque gives. The sampled loop
// reads it under the torque it holds (observe_under). The continuous loop reads the force before
// it computes the torque, which would close an algebraic loop through the law's direct
// feedthrough of f_e; a continuous controller runs a MuJoCo plant in free space only
// (kForceBeforeTorque, checked by the loops and by the scenario's rules).
//
// One mjData per plant object: copying a plant makes a data of its own. Not for two threads at
// once (each run builds its own loop).

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "aic/environment/contact.hpp"
#include "aic/model/arm_model.hpp"
#include "aic/mujoco/model.hpp"

namespace aic::mujoco {

template <model::ArmModel Arm>
class Plant {
 public:
  static constexpr int n = Arm::kJoints;
  static constexpr int m = Arm::kTask;
  // The closed loops ask: whether eq. (7)'s M and passive torque exist apart (the exact
  // acceleration source solves with them), and whether the contact force is known before the
  // torque (the continuous loop needs it).
  static constexpr bool kClosedForm = false;
  using JointVector = typename Arm::JointVector;
  using TaskVector = typename Arm::TaskVector;
  using JointMatrix = typename Arm::JointMatrix;
  using Contact = environment::BasicContactForce<m>;

  // `plant`: the arm model with the true parameters (the metrics' and the Lyapunov function's
  // truth, and the inertia the singularity check reads), friction and torque limits;
  // `environment`: the scenario's, which `model` was compiled with.
  Plant(model::Plant<Arm> plant, environment::BasicEnvironment<m> environment, Model model)
      : plant_(std::move(plant)),
        environment_(std::move(environment)),
        model_(std::make_shared<const Model>(std::move(model))),
        data_(mj_makeData(model_->get())) {
    if (model_->joints() != n) throw ModelError("MuJoCo plant: the model's joint count is not n");
  }
  Plant(const Plant& o)
      : plant_(o.plant_),
        environment_(o.environment_),
        model_(o.model_),
        data_(mj_makeData(model_->get())) {}
  Plant& operator=(const Plant&) = delete;
  Plant(Plant&&) noexcept = default;
  ~Plant() = default;

  const model::Plant<Arm>& plant() const { return plant_; }
  const Arm& arm() const { return plant_.arm; }
  const environment::BasicEnvironment<m>& environment() const { return environment_; }
  const Model& mujoco_model() const { return *model_; }
  bool has_surface() const { return model_->has_surface(); }

  // At (q, q̇): the configuration of the arm model, MuJoCo's tip position x and Jacobian J
  // (its first m rows), ẋ = J q̇; no contact force (the continuous loop, free space only).
  void observe(const JointVector& q, const JointVector& qd, typename Arm::Configuration& k,
               typename Arm::Jacobian& jac, TaskVector& x, TaskVector& xd, Contact& contact) const {
    model::configure(plant_.arm, q, k);
    set_state(q, qd);
    // MuJoCo's position and velocity stages, which do not depend on τ: joint_acceleration then
    // runs the rest only.
    mj_fwdPosition(model_->get(), data_.get());
    mj_fwdVelocity(model_->get(), data_.get());
    q_ = q;
    qd_ = qd;
    valid_ = false;
    staged_ = true;
    tip(jac, x, xd, qd);
    contact = {};
  }

  // The same under the torque τ that acts (the sampled loop's reading): MuJoCo's forward
  // dynamics runs, and the contact force is its constraint solver's.
  void observe_under(const JointVector& q, const JointVector& qd, const JointVector& torque,
                     typename Arm::Configuration& k, typename Arm::Jacobian& jac, TaskVector& x,
                     TaskVector& xd, Contact& contact) const {
    model::configure(plant_.arm, q, k);
    forward(q, qd, torque);
    tip(jac, x, xd, qd);
    contact = contact_;
  }

  // q̈ under τ at (q, q̇) (eq. (7) as MuJoCo computes it, with arm.friction as a joint torque):
  // the forward dynamics of observe_under when it was at the same (q, q̇, τ).
  JointVector joint_acceleration(const JointVector& q, const JointVector& qd,
                                 const typename Arm::Configuration& /*k*/,
                                 const typename Arm::Jacobian& /*jac*/, const Contact& /*contact*/,
                                 const JointVector& torque) const {
    const bool here = same(q, q_) && same(qd, qd_);
    if (!(valid_ && here && same(torque, torque_))) forward(q, qd, torque, staged_ && here);
    JointVector qdd;
    for (int i = 0; i < n; ++i) qdd[i] = data_->qacc[i];
    return qdd;
  }

  // M(q; θd) of the arm model: what the singularity check of a model without an exact check
  // reads (the MuJoCo model's own M is tested equal to it, docs/mujoco.md).
  JointMatrix inertia(const typename Arm::Configuration& k) const {
    return plant_.arm.inertia(k, plant_.dynamic_parameters);
  }

  // τ applied = the command clipped to the torque limits (when saturation is on); true if clipped.
  bool saturate(const JointVector& command, JointVector& torque) const {
    return model::saturate(plant_, command, torque);
  }

  // What ended the plant's physics since the last call, once: a MuJoCo warning (too many
  // contacts or constraints, a singular inertia) or a non-finite q̈. The run loop ends the run
  // with it (status plant_error).
  std::optional<std::string> take_failure() const {
    if (failure_.empty()) return std::nullopt;
    std::string out = std::move(failure_);
    failure_.clear();
    return out;
  }

  // MuJoCo's mass matrix and bias forces (C q̇ + g: qfrc_bias) at (q, q̇), for the tests.
  JointMatrix mujoco_inertia(const JointVector& q) const {
    set_state(q, JointVector::Zero());
    mj_forward(model_->get(), data_.get());
    valid_ = false;
    staged_ = false;
    Eigen::Matrix<double, n, n, Eigen::RowMajor> full;
    mj_fullM(model_->get(), full.data(), data_->qM);
    return full;
  }
  JointVector mujoco_bias(const JointVector& q, const JointVector& qd) const {
    set_state(q, qd);
    mj_forward(model_->get(), data_.get());
    valid_ = false;
    staged_ = false;
    JointVector b;
    for (int i = 0; i < n; ++i) b[i] = data_->qfrc_bias[i];
    return b;
  }

 private:
  struct DataDeleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };

  static bool same(const JointVector& a, const JointVector& b) {
    return std::memcmp(a.data(), b.data(), sizeof(double) * n) == 0;
  }

  void set_state(const JointVector& q, const JointVector& qd) const {
    for (int i = 0; i < n; ++i) {
      data_->qpos[i] = q[i];
      data_->qvel[i] = qd[i];
    }
  }

  // mj_forward at (q, q̇) under τ; the contact force on the tip, and the warnings it raised.
  // `staged`: the data's position and velocity stages are those of (q, q̇) already (observe).
  void forward(const JointVector& q, const JointVector& qd, const JointVector& torque,
               bool staged = false) const {
    const mjModel* mm = model_->get();
    mjData* d = data_.get();
    const JointVector applied = torque - plant_.friction.torque(qd);
    for (int i = 0; i < n; ++i) d->qfrc_applied[i] = applied[i];
    if (staged) {
      mj_forwardSkip(mm, d, mjSTAGE_VEL, 0);
    } else {
      set_state(q, qd);
      mj_forward(mm, d);
    }
    q_ = q;
    qd_ = qd;
    torque_ = torque;
    valid_ = true;
    staged_ = false;
    contact_ = {};
    Eigen::Vector3d on_tip = Eigen::Vector3d::Zero();
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      if (con.efc_address < 0) continue;
      const bool first = con.geom1 == model_->tip_geom();
      if (!first && con.geom2 != model_->tip_geom()) continue;
      mjtNum f[6];
      mj_contactForce(mm, d, c, f);
      // f in the contact frame (normal, then the tangents), the force geom 1 exerts on geom 2
      // is along the normal from geom 1 to geom 2 (docs/mujoco.md checks the sign).
      Eigen::Vector3d world = Eigen::Vector3d::Zero();
      for (int r = 0; r < (con.dim >= 3 ? 3 : 1); ++r)
        world +=
            f[r] * Eigen::Vector3d(con.frame[3 * r], con.frame[3 * r + 1], con.frame[3 * r + 2]);
      on_tip += first ? Eigen::Vector3d(-world) : world;
      ++contact_.points;
      contact_.normal += std::fabs(f[0]);
      if (con.dim >= 3) contact_.friction += std::hypot(f[1], f[2]);
    }
    // f_e is the force the tip exerts on the environment.
    for (int i = 0; i < m; ++i) contact_.force[i] = -on_tip[i];
    contact_.in_contact = contact_.points > 0;
    contact_.inside = contact_.in_contact;
    record_warnings(d);
  }

  void record_warnings(const mjData* d) const {
    static constexpr std::pair<int, const char*> kWatched[] = {
        {mjWARN_CONTACTFULL, "too many contacts for the contact list (nconmax)"},
        {mjWARN_CNSTRFULL, "too many constraints (njmax)"},
        {mjWARN_INERTIA, "a (near) singular inertia matrix"},
    };
    for (const auto& [which, what] : kWatched) {
      if (d->warning[which].number != seen_[which]) {
        seen_[which] = d->warning[which].number;
        if (failure_.empty()) {
          failure_ = std::string("MuJoCo warned of ") + what +
                     " (its count: " + std::to_string(d->warning[which].lastinfo) + ")";
        }
      }
    }
    if (failure_.empty()) {
      for (int i = 0; i < n; ++i) {
        if (!std::isfinite(d->qacc[i])) {
          failure_ = "MuJoCo's forward dynamics gave a non-finite joint acceleration q\u0308[" +
                     std::to_string(i) + "] = " + std::to_string(d->qacc[i]);
          break;
        }
      }
    }
  }

  // The tip's x, J (first m rows) and ẋ from the data's kinematics.
  void tip(typename Arm::Jacobian& jac, TaskVector& x, TaskVector& xd,
           const JointVector& qd) const {
    const int site = model_->tip_site();
    mjtNum jacp[3 * n];
    mj_jacSite(model_->get(), data_.get(), jacp, nullptr, site);
    for (int r = 0; r < m; ++r) {
      x[r] = data_->site_xpos[3 * site + r];
      for (int c = 0; c < n; ++c) jac(r, c) = jacp[n * r + c];
    }
    xd = jac * qd;
  }

  model::Plant<Arm> plant_;
  environment::BasicEnvironment<m> environment_;
  std::shared_ptr<const Model> model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  // The state, torque and contact of the data's last forward dynamics.
  mutable JointVector q_ = JointVector::Zero(), qd_ = JointVector::Zero(),
                      torque_ = JointVector::Zero();
  mutable bool valid_ = false;   // the data holds the forward dynamics of (q_, qd_, torque_)
  mutable bool staged_ = false;  // it holds the position and velocity stages of (q_, qd_) only
  mutable Contact contact_{};
  mutable int seen_[mjNWARNING] = {};
  mutable std::string failure_;
};

}  // namespace aic::mujoco
