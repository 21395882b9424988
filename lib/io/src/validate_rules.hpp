// The rules that relate several values of a scenario, one function each: validate() (scenario.hpp)
// composes them, and the loader calls each where it checks that part of the file, keeping its
// messages in the order they always came. Every function judges the values only; which keys were
// given is the loader's business (a Problem's inputs say which keys it was computed from).
#pragma once

#include <vector>

#include "aic/io/scenario.hpp"

namespace aic::io::rules {

// Every value that fails the check its key declares (> 0, ≥ 0, a non-zero vector, an inertia:
// scenario_schema.hpp), at its dotted key, KEY[i] for a list's element: the loader's checks of a
// file, for a scenario in memory (scenario_checker.cpp).
std::vector<Problem> values(const Scenario& scenario);

// M(q; θd) positive definite for every q, by the arm model's exact check.
std::vector<Problem> plant_inertia(const Arm& arm);
// M̂0 = M(q; θ̂d(0)) positive definite for every q.
std::vector<Problem> initial_inertia(const Controller& c, const Arm& arm);
// Condition (12): b_d,i ≥ sqrt(4 k_d,i m_d,i).
std::vector<Problem> condition_12(const Controller& c);
// Condition (20): min K_D > max M_d.
std::vector<Problem> condition_20(const Controller& c);
// h ≤ duration, and at most 2^53 steps.
std::vector<Problem> steps(const Simulation& s);
// T_s: filtered acceleration, ≤ duration, a whole multiple of h; the delay shorter than the run
// and at most kMaxSampleDelay.
std::vector<Problem> sampling(const Controller& c, const Simulation& s);
// The projection bounds: lower ≤ upper, the initial estimate within them.
std::vector<Problem> projection(const Controller& c);
// A velocity noise only on a measured velocity (a differenced one has none of its own).
std::vector<Problem> sensors(const Sensors& s);
// A MuJoCo plant (plant.type mujoco): its model file given, loaded and fitting the arm and the
// environment; a sampled controller when there is a surface; the filtered acceleration source.
std::vector<Problem> mujoco_plant(const Scenario& s);
// A contact fraction is judged only where there is a surface to touch.
std::vector<Problem> verdict(const Scenario& s);
// The σ-modification resolved by the update of the estimates.
std::vector<Problem> leakage(const Controller& c, const Simulation& s);

}  // namespace aic::io::rules
