#pragma once
// A scenario's MuJoCo plant (plant.type mujoco, docs/mujoco.md) as lib/mujoco loads it.

#include <Eigen/Core>

#include "aic/io/scenario.hpp"
#include "aic/mujoco/model.hpp"

namespace aic::io {

// The gravity of the scenario's arm in its base frame: [0, −g, 0] for planar2r (g of
// arm.physical, or 9.81 m/s², Table 1's), none for planar2r_horizontal, the description's for a
// serial arm.
Eigen::Vector3d plant_gravity(const Scenario& scenario);

// The arm's number of joints n: 2 for the closed-form models, the chain's for a serial arm (0
// when its description is not loaded).
int joint_count(const Scenario& scenario);

// plant.model, plant.tip and plant.contact with the arm's gravity, as mujoco::Model::load takes
// them.
mujoco::ModelOptions mujoco_options(const Scenario& scenario);

// The compiled MuJoCo model of the scenario: its file with the environment's geometry. Throws
// mujoco::ModelError.
mujoco::Model load_mujoco_model(const Scenario& scenario);

}  // namespace aic::io
