#include "aic/io/mujoco_plant.hpp"

namespace aic::io {

Eigen::Vector3d plant_gravity(const Scenario& s) {
  switch (s.arm.model) {
    case ArmModel::planar2r_horizontal:
      return Eigen::Vector3d::Zero();
    case ArmModel::serial:
      if (s.arm.description) return gravity_of(*s.arm.description);
      return {0.0, 0.0, -kStandardGravity};
    case ArmModel::planar2r:
      break;
  }
  const double g =
      s.arm.physical && s.arm.physical->gravity ? *s.arm.physical->gravity : kStandardGravity;
  return {0.0, -g, 0.0};
}

int joint_count(const Scenario& s) {
  if (s.arm.model != ArmModel::serial) return 2;
  const auto& d = s.arm.description;
  return d && d->chain ? static_cast<int>(d->chain->joints.size()) : 0;
}

mujoco::ModelOptions mujoco_options(const Scenario& s) {
  mujoco::ModelOptions o;
  o.file = s.plant.model;
  o.tip = s.plant.tip;
  o.gravity = plant_gravity(s);
  const MujocoContact& c = s.plant.contact;
  if (c.solref && c.solref->size() == 2) o.contact.solref = {(*c.solref)[0], (*c.solref)[1]};
  for (std::size_t i = 0; i < o.contact.solimp.size() && i < c.solimp.size(); ++i)
    o.contact.solimp[i] = c.solimp[i];
  o.contact.friction = c.friction;
  o.contact.ring_segments = c.ring_segments;
  o.contact.ring_thickness = c.ring_thickness;
  return o;
}

mujoco::Model load_mujoco_model(const Scenario& s) {
  return mujoco::Model::load(mujoco_options(s), joint_count(s), s.environment);
}

}  // namespace aic::io
