#pragma once
// A MuJoCo model of the plant (docs/mujoco.md): the arm's MJCF file, compiled together with the
// scenario's environment as MuJoCo geometry, and the settings that make its forward dynamics a
// pure function of (q, q̇, τ). Immutable after loading, shared by every copy of the plant.
//
// What the arm's file must have: n hinge joints (n = the scenario's), a site at the tip point
// (its position is the task position x; the plane of a planar arm is z = 0), no joint damping,
// friction loss, stiffness or armature (the plant's friction is arm.friction, applied as joint
// torque, as in the closed-form plant) and, when the environment has a surface, a sphere geom on
// the tip's body (the only geom that touches it). Gravity is the scenario's, not the file's.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>

#include "aic/environment/contact.hpp"

namespace aic::mujoco {

// A model file MuJoCo refuses (its message, with the line it gives) or one that does not fit
// the scenario (which element, and why).
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// MuJoCo's contact between the tip and the environment's geometry (docs/mujoco.md, "Contact").
struct ContactSettings {
  // solref: [timeconst, dampratio] (s, 1), or [−k, −b] (1/s², 1/s), MuJoCo's reference
  // acceleration a_ref = −b v − k r; solimp: [d0, dwidth, width, midpoint, power], the impedance
  // d. Absent solref: the one that gives the environment's spring, k_e and c_e (spring_solref).
  std::optional<std::array<double, 2>> solref;
  std::array<double, 5> solimp{0.05, 0.05, 0.001, 0.5, 2.0};
  double friction = 0.0;         // sliding friction coefficient μ; 0: frictionless (condim 1)
  int ring_segments = 180;       // capsules of a ring's polygon
  double ring_thickness = 0.01;  // radius of each capsule (m)
};

struct ModelOptions {
  std::filesystem::path file;  // MJCF
  std::string tip = "tip";     // the tip's site, and its sphere geom when there is a surface
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};
  ContactSettings contact;
};

// Every environment a scenario can give, in the plane (m = 2: in z = 0) or in space.
using Environment =
    std::variant<environment::FreeSpace, environment::Sphere<2>, environment::HalfSpace<2>,
                 environment::Sphere<3>, environment::HalfSpace<3>>;

class Model {
 public:
  // Compiles the file with the environment's geometry. `joints`: the n the scenario's arm has.
  // Throws ModelError.
  static Model load(const ModelOptions& options, int joints, const Environment& environment);

  const mjModel* get() const { return model_.get(); }
  int joints() const { return model_->nv; }
  int tip_site() const { return tip_site_; }
  int tip_body() const { return tip_body_; }
  // The tip's sphere geom (−1 in free space) and its radius (m).
  int tip_geom() const { return tip_geom_; }
  double tip_radius() const { return tip_radius_; }
  // Whether contacts are computed at all (free space: off).
  bool has_surface() const { return has_surface_; }
  // The contact's solref as compiled (given, or spring_solref's).
  const std::array<double, 2>& solref() const { return solref_; }
  // Â of the tip's contact: MuJoCo's approximation of the inverse effective mass, the tip body's
  // mean translational inverse inertia at q = 0 (body_invweight0).
  double contact_inverse_weight() const { return inverse_weight_; }
  // The compiled model's whole MJCF (the file with the environment), for the record.
  const std::string& source() const { return source_; }

 private:
  std::shared_ptr<mjModel> model_;
  std::string source_;
  int tip_site_ = -1, tip_body_ = -1, tip_geom_ = -1;
  double tip_radius_ = 0.0;
  bool has_surface_ = false;
  std::array<double, 2> solref_{0.02, 1.0};
  double inverse_weight_ = 0.0;
};

// The solref [−k, −b] whose contact force is the spring and damper f = k_e δ + c_e δ̇ of the
// closed-form plant, for a constant impedance d and the contact's Â (docs/mujoco.md, "Contact").
// MuJoCo's soft contact solves R f = a_ref − a₁ with R = (1 − d) Â / d, a₁ the contact's normal
// acceleration, and a_ref = −(b v + k δ) / d for a negative solref at d = dmax; so
// f = (k δ + b δ̇) / ((1 − d) Â) + a₁ d / ((1 − d) Â): k = k_e (1 − d) Â, b = c_e (1 − d) Â, and
// the a₁ term weighs d / ((1 − d) Â), which a small d makes small.
std::array<double, 2> spring_solref(double stiffness, double damping, double impedance,
                                    double inverse_weight);

// The MJCF of the environment's geometry (world-body geoms) for a tip sphere of radius r: each
// surface is placed so that the tip sphere touches it where the tip point reaches the spring
// model's surface. Throws ModelError for a surface MuJoCo's primitives cannot make (a
// spherical cavity in space) or a bilateral law (MuJoCo's contacts only push).
std::string environment_geometry(const Environment& environment, double tip_radius,
                                 const ContactSettings& contact);

}  // namespace aic::mujoco
