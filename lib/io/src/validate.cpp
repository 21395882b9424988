// The rules that relate several values of a scenario (validate_rules.hpp), and validate(), which
// composes them. The loader (scenario.cpp) calls the same functions and adds where each key is.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "aic/io/mujoco_plant.hpp"
#include "aic/io/scenario.hpp"
#include "aic/model/planar2r.hpp"
#include "aic/model/planar2r_horizontal.hpp"
#include "number_text.hpp"
#include "serial_description.hpp"
#include "validate_rules.hpp"

namespace aic::io {

namespace {

std::string index(std::size_t i) {
  std::string out(1, '[');  // appended, not "[" + ...: GCC 12 warns falsely about that
  out += std::to_string(i);
  out += ']';
  return out;
}

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::size_t dynamic_count(ArmModel model) {
  return dimensions(model).dynamic;
}

// Why M(q; θd) is not positive definite for every q, or nothing when it is: the arm model's exact
// check (inertia_definiteness, e.g. aic/model/planar2r.hpp), whose rule and quantities it names.
template <class Arm>
std::optional<std::string> not_positive_definite_everywhere(const Arm& arm,
                                                            const std::vector<double>& theta_d,
                                                            std::string_view symbol) {
  const typename Arm::DynamicParameters th = Eigen::Map<const typename Arm::DynamicParameters>(
      theta_d.data(), static_cast<Eigen::Index>(theta_d.size()));
  const model::InertiaDefiniteness d = arm.inertia_definiteness(th);
  if (d.everywhere()) return std::nullopt;
  const std::string diagonal = Arm::kInertiaDiagonal;
  const std::string smallest = Arm::kInertiaSmallestDeterminant;
  return "is not positive definite for every q: " + std::string(arm.name()) + " needs " + diagonal +
         " > 0 and " + smallest + " > 0 (the smallest det M over q), got " + diagonal + " = " +
         text::number(d.diagonal) + " and " + smallest + " = " +
         text::number(d.smallest_determinant) + " for " + std::string(symbol);
}

std::optional<std::string> not_positive_definite_everywhere(const Arm& a,
                                                            const std::vector<double>& theta_d,
                                                            std::string_view symbol) {
  const ArmModel arm = a.model;
  if (arm == ArmModel::serial) {
    if (!a.description || !a.description->chain) return std::nullopt;
    return detail::serial_not_positive_definite(*a.description, theta_d, symbol);
  }
  if (theta_d.size() != dynamic_count(arm)) return std::nullopt;
  switch (arm) {
    case ArmModel::serial:
    case ArmModel::planar2r_horizontal:
      return not_positive_definite_everywhere(model::Planar2RHorizontal{}, theta_d, symbol);
    case ArmModel::planar2r:
      break;
  }
  return not_positive_definite_everywhere(model::Planar2R{}, theta_d, symbol);
}

// |1 − x + x²/2 − x³/6 + x⁴/24| = 1 at x = 2.785293563405282...: RK4 on y' = −λ y decays for
// 0 < λh below it.
constexpr double kRk4StabilityLimit = 2.785293563405282;

void bounds(const std::string& which, const std::optional<std::vector<double>>& lower,
            const std::optional<std::vector<double>>& upper, const std::vector<double>& initial,
            std::vector<Problem>& out) {
  const std::string section = "controller.robust_adaptation";
  const std::string lower_path = section + "." + which + "_lower_bound";
  const std::string upper_path = section + "." + which + "_upper_bound";
  if (!lower || !upper || lower->size() != upper->size()) return;
  std::string violations;
  for (std::size_t i = 0; i < lower->size(); ++i) {
    if ((*lower)[i] > (*upper)[i]) {
      violations += (violations.empty() ? "" : "; ") + std::string("lower") + index(i) + " = " +
                    text::number((*lower)[i]) + " > upper" + index(i) + " = " +
                    text::number((*upper)[i]);
    }
  }
  if (!violations.empty()) {
    out.push_back({lower_path,
                   "must not exceed " + upper_path + ": " + violations,
                   {lower_path, upper_path}});
    return;
  }
  const std::string initial_path = "controller.initial_estimates." + which;
  if (initial.size() != lower->size()) return;
  std::string outside;
  for (std::size_t i = 0; i < initial.size(); ++i) {
    if (!(initial[i] >= (*lower)[i] && initial[i] <= (*upper)[i])) {
      outside += (outside.empty() ? "" : "; ") + which + index(i) + " = " +
                 text::number(initial[i]) + " outside [" + text::number((*lower)[i]) + ", " +
                 text::number((*upper)[i]) + "]";
    }
  }
  if (!outside.empty()) {
    out.push_back({initial_path,
                   "must lie within the projection bounds of " + section + " (" + which +
                       "_lower_bound, " + which + "_upper_bound): " + outside,
                   {lower_path, upper_path, initial_path}});
  }
}

void leakage_rate(const std::string& which, const std::optional<double>& sigma,
                  const std::vector<double>& gain, const Controller& c, const Simulation& s,
                  std::vector<Problem>& out) {
  const std::string path = "controller.robust_adaptation." + which + "_leakage";
  const std::string gain_path = "controller.adaptation." + which + "_gain";
  if (!sigma || !(*sigma > 0.0) || gain.empty()) return;
  const bool sampled = c.sample_period.has_value();
  const double step = sampled ? *c.sample_period : s.time_step;
  const double limit = sampled ? 2.0 : kRk4StabilityLimit;
  std::size_t worst = 0;
  for (std::size_t i = 1; i < gain.size(); ++i)
    if (gain[i] > gain[worst]) worst = i;
  if (!(*sigma * gain[worst] * step >= limit)) return;
  const std::string idx = index(worst);
  const std::string symbol = sampled ? "T_s" : "h";
  const std::string sub = which == "dynamic" ? "d" : "k";
  const std::string estimate = "θ̂" + sub;
  out.push_back(
      {path,
       "σ_" + sub + " Γ_" + sub + idx + " " + symbol + " = " +
           text::number(*sigma * gain[worst] * step) + " must be < " + text::number(limit) +
           (sampled ? " (forward Euler of the sampled controller, T_s = controller.sample_period)"
                    : " (RK4 at h = simulation.time_step)") +
           ": the leakage alone would make the estimate " + estimate + idx +
           " oscillate with a growing amplitude (" + gain_path + idx + " = " +
           text::number(gain[worst]) + "); take " + which + "_leakage < " +
           text::number(limit / (gain[worst] * step)),
       {path, gain_path, "simulation.time_step", "controller.sample_period"}});
}

}  // namespace

namespace rules {

// M(q; θd) and M̂0 = M(q; θ̂d(0)) positive definite for every q, by the arm model's exact check:
// the plant inverts M at every instant (every physical arm has a positive definite one), the law
// inverts M̂0 at every step in eqs. (17), (18). The adapted θ̂d(t) is not checked: it is known
// only along the run, and the law never inverts M̂ = M(q; θ̂d(t)) itself; with the exact
// acceleration it inverts M − M̂ + M̂0, which the run loop checks at every step (Test 2's
// adaptation takes θ̂d where M̂ is indefinite, and nothing there is inverted).
std::vector<Problem> plant_inertia(const Arm& arm) {
  std::vector<Problem> out;
  const bool derived = arm.physical || arm.description;
  if (auto why = not_positive_definite_everywhere(arm, arm.dynamic_parameters,
                                                  derived ? "the derived θd" : "θd")) {
    const std::string key = arm.physical      ? "arm.physical"
                            : arm.description ? "arm.description"
                                              : "arm.dynamic_parameters";
    out.push_back({key,
                   "M(q; θd) " + *why +
                       ": the plant inverts M at every instant, and no arm has such an inertia "
                       "matrix (see the physical form, docs/model.md)",
                   {"arm.model", key}});
  }
  return out;
}

std::vector<Problem> initial_inertia(const Controller& c, const Arm& arm) {
  std::vector<Problem> out;
  const std::string key = "controller.initial_estimates.dynamic";
  if (auto why = not_positive_definite_everywhere(arm, c.initial_estimates.dynamic, "θ̂d(0)")) {
    out.push_back({key,
                   "M̂0 = M(q; θ̂d(0)) " + *why +
                       ": the law inverts M̂0 at every step (eqs. 17, 18), so it must be an arm's "
                       "inertia matrix at every q the run may reach",
                   {"arm.model", key}});
  }
  return out;
}

std::vector<Problem> condition_12(const Controller& c) {
  std::vector<Problem> out;
  const Impedance& imp = c.impedance;
  if (!imp.damping || !imp.stiffness || imp.damping->size() != imp.inertia.size() ||
      imp.stiffness->size() != imp.inertia.size()) {
    return out;
  }
  // Condition (12): b_di ≥ sqrt(4 k_di m_di), a non-oscillating impedance filter.
  std::string violations;
  for (std::size_t i = 0; i < imp.inertia.size(); ++i) {
    const double b = (*imp.damping)[i];
    const double k = (*imp.stiffness)[i];
    const double m = imp.inertia[i];
    const double bound = std::sqrt(4.0 * k * m);
    if (!(b >= bound)) {
      const std::string idx = index(i);
      violations += (violations.empty() ? "" : "; ") + std::string("b_d") + idx + " = " +
                    text::number(b) + " < sqrt(4 k_d" + idx + " m_d" + idx + ") = sqrt(4 · " +
                    text::number(k) + " · " + text::number(m) + ") = " + text::number(bound);
    }
  }
  if (!violations.empty()) {
    out.push_back({"controller.impedance.damping",
                   "condition (12) b_d,i ≥ sqrt(4 k_d,i m_d,i) does not hold: " + violations,
                   {"controller.impedance.damping", "controller.impedance.stiffness",
                    "controller.impedance.inertia"}});
  }
  return out;
}

std::vector<Problem> condition_20(const Controller& c) {
  std::vector<Problem> out;
  // Condition (20): min_i K_D,i > max_i M_d,i.
  if (c.derivative_gain.empty() || c.impedance.inertia.empty()) return out;
  const auto kd = std::min_element(c.derivative_gain.begin(), c.derivative_gain.end());
  const auto md = std::max_element(c.impedance.inertia.begin(), c.impedance.inertia.end());
  if (!(*kd > *md)) {
    out.push_back({"controller.derivative_gain",
                   "condition (20) min K_D > max M_d does not hold: min K_D = derivative_gain[" +
                       std::to_string(kd - c.derivative_gain.begin()) + "] = " + text::number(*kd) +
                       " ≤ max M_d = impedance.inertia[" +
                       std::to_string(md - c.impedance.inertia.begin()) +
                       "] = " + text::number(*md),
                   {"controller.derivative_gain", "controller.impedance.inertia"}});
  }
  return out;
}

std::vector<Problem> steps(const Simulation& s) {
  std::vector<Problem> out;
  const std::vector<std::string> inputs = {"simulation.duration", "simulation.time_step"};
  if (!(s.time_step <= s.duration)) {
    out.push_back({"simulation.time_step",
                   "must be ≤ simulation.duration = " + text::number(s.duration) + ", got " +
                       text::number(s.time_step),
                   inputs});
  } else if (!(s.duration / s.time_step <= kMaxSteps)) {
    out.push_back(
        {"simulation.time_step",
         "simulation.duration / simulation.time_step = " + short_number(s.duration / s.time_step) +
             " steps must be ≤ 2^53 = 9007199254740992 (the step index counts in a "
             "64-bit integer and times t = k h must be exact), got time_step " +
             text::number(s.time_step) + " for duration " + text::number(s.duration),
         inputs});
  }
  return out;
}

// The digital controller: the filtered acceleration (a sampled controller cannot know q̈), T_s
// no longer than the run and a whole multiple N of h, and a delay shorter than the run's samples
// and than kMaxSampleDelay.
std::vector<Problem> sampling(const Controller& c, const Simulation& s) {
  std::vector<Problem> out;
  if (!c.sample_period) return out;
  const std::string period = "controller.sample_period";
  const std::string delay = "controller.sample_delay";
  const double tp = *c.sample_period;
  if (c.acceleration_source != control::AccelerationSource::kFiltered) {
    out.push_back({period,
                   "needs controller.acceleration_source filtered: a sampled controller cannot "
                   "measure the plant's joint acceleration",
                   {period, "controller.acceleration_source"}});
  }
  if (!(tp <= s.duration)) {
    out.push_back({period,
                   "must be ≤ simulation.duration = " + text::number(s.duration) +
                       " (a longer sample period never samples the run after t = 0; a rate "
                       "written as a period?), got " +
                       text::number(tp),
                   {period, "simulation.duration", "simulation.time_step"}});
  }
  const double ratio = tp / s.time_step;
  const double whole = std::round(ratio);
  if (!(whole >= 1.0) || std::abs(ratio - whole) > 1e-9 * whole) {
    out.push_back(
        {period,
         "must be a whole multiple of simulation.time_step = " + text::number(s.time_step) +
             ", got " + text::number(tp) + " (" + short_number(ratio) + " time steps)",
         {period, "simulation.time_step"}});
    return out;
  }
  const double step_count = std::ceil(s.duration / s.time_step - 1e-9);
  // Past the duration, or too many steps (the steps' rule reports it): no count of samples.
  if (!c.sample_delay || !(tp <= s.duration) || !(step_count <= kMaxSteps)) return out;
  // The samples at steps 0, N, 2N, ... before the last step: ceil(steps / N).
  const double samples = std::ceil(step_count / whole);
  const int d = *c.sample_delay;
  const std::vector<std::string> inputs = {delay, period, "simulation.duration",
                                           "simulation.time_step"};
  if (d > kMaxSampleDelay) {
    out.push_back({delay,
                   "must be ≤ " + std::to_string(kMaxSampleDelay) +
                       " samples (a computation delay longer than that has no physical meaning; "
                       "the delay pipeline holds d + 1 torques), got " +
                       std::to_string(d),
                   inputs});
  } else if (!(static_cast<double>(d) < samples)) {
    out.push_back(
        {delay,
         "must be fewer than the run's " + short_number(samples) +
             " samples (simulation.duration " + text::number(s.duration) +
             " s at controller.sample_period " + text::number(tp) +
             " s): with a delay of d samples the torque computed at t_k acts from t_{k+d}, so no "
             "torque computed after t = 0 would ever act; got " +
             std::to_string(d),
         inputs});
  }
  return out;
}

std::vector<Problem> sensors(const Sensors& s) {
  std::vector<Problem> out;
  if (s.velocity_noise && s.joint_velocity && *s.joint_velocity == VelocitySensor::difference) {
    out.push_back({"sensors.velocity_noise",
                   "only allowed with sensors.joint_velocity measured",
                   {"sensors.velocity_noise", "sensors.joint_velocity"}});
  }
  return out;
}

std::vector<Problem> verdict(const Scenario& s) {
  std::vector<Problem> out;
  if (s.verdict.min_contact_fraction &&
      std::holds_alternative<environment::FreeSpace>(s.environment)) {
    out.push_back({"verdict.min_contact_fraction",
                   "not allowed with environment.type free (there is no surface to touch)",
                   {"verdict.min_contact_fraction", "environment.type"}});
  }
  return out;
}

// Bounds of the projection: lower ≤ upper element by element, and the initial estimate within
// them (the projected law keeps θ̂ in the box it starts in). That both or neither of a pair is
// given is the loader's rule.
std::vector<Problem> projection(const Controller& c) {
  std::vector<Problem> out;
  const RobustAdaptation& ra = c.robust_adaptation;
  bounds("dynamic", ra.dynamic_lower_bound, ra.dynamic_upper_bound, c.initial_estimates.dynamic,
         out);
  bounds("kinematic", ra.kinematic_lower_bound, ra.kinematic_upper_bound,
         c.initial_estimates.kinematic, out);
  return out;
}

// The σ-modification is a decay of rate σ Γ_i that the update of the estimates must resolve
// (docs/robust-adaptation.md): forward Euler once a sample needs σ Γ_i T_s < 2, the continuous
// loop's RK4 σ Γ_i h < 2.7853 (RK4's stability limit on the negative real axis). On or beyond
// the limit the leakage alone makes the estimate oscillate with a growing amplitude, whatever
// else the law does.
std::vector<Problem> leakage(const Controller& c, const Simulation& s) {
  std::vector<Problem> out;
  const RobustAdaptation& ra = c.robust_adaptation;
  leakage_rate("dynamic", ra.dynamic_leakage, c.adaptation.dynamic_gain, c, s, out);
  leakage_rate("kinematic", ra.kinematic_leakage, c.adaptation.kinematic_gain, c, s, out);
  return out;
}

std::vector<Problem> mujoco_plant(const Scenario& s) {
  std::vector<Problem> out;
  const PlantSettings& p = s.plant;
  if (p.type != PlantType::mujoco) return out;
  if (!std::holds_alternative<environment::FreeSpace>(s.environment) &&
      !s.controller.sample_period) {
    out.push_back(
        {"plant.type",
         "a continuous controller reads f_e before it computes τ, and MuJoCo's contact force "
         "depends on the τ that acts (docs/mujoco.md): with a surface, the mujoco plant takes a "
         "sampled controller (controller.sample_period; simulation.time_step samples at every "
         "step)",
         {"plant.type", "environment.type", "controller.sample_period"}});
  }
  if (s.controller.acceleration_source == control::AccelerationSource::kExact) {
    out.push_back({"controller.acceleration_source",
                   "exact solves eq. (7) with M and the passive torque apart, which MuJoCo does "
                   "not give: the mujoco plant takes the filtered source",
                   {"plant.type", "controller.acceleration_source"}});
  }
  if (p.contact.ring_segments < 8) {
    out.push_back({"plant.contact.ring_segments",
                   "must be at least 8 (a polygon of fewer sides is no ring), got " +
                       std::to_string(p.contact.ring_segments),
                   {"plant.contact.ring_segments"}});
    return out;
  }
  if (p.model.empty()) {
    out.push_back(
        {"plant.model", "missing required key (required with plant.type mujoco)", {"plant.type"}});
    return out;
  }
  try {
    (void)load_mujoco_model(s);
  } catch (const mujoco::ModelError& e) {
    out.push_back(
        {"plant.model",
         e.what(),
         {"plant.model", "plant.tip", "environment.type", "arm.model", "arm.description"}});
  }
  return out;
}

}  // namespace rules

namespace {

void append(std::vector<Problem>& to, std::vector<Problem> more) {
  for (auto& p : more) to.push_back(std::move(p));
}

}  // namespace

std::vector<Problem> validate(const Arm& arm) {
  return rules::plant_inertia(arm);
}

std::vector<Problem> validate(const Simulation& simulation) {
  return rules::steps(simulation);
}

std::vector<Problem> validate(const Controller& controller, ArmModel model,
                              const Simulation& simulation) {
  Arm arm;  // without a description, a serial arm's M̂0 is not judged here
  arm.model = model;
  std::vector<Problem> out = rules::initial_inertia(controller, arm);
  append(out, rules::condition_12(controller));
  append(out, rules::condition_20(controller));
  append(out, rules::sampling(controller, simulation));
  append(out, rules::projection(controller));
  append(out, rules::leakage(controller, simulation));
  return out;
}

std::vector<Problem> validate(const Sensors& sensors) {
  return rules::sensors(sensors);
}

std::vector<Problem> validate(const Scenario& scenario) {
  // A rule computed from a value that fails its own check would only repeat it, less clearly.
  std::vector<Problem> out = rules::values(scenario);
  std::set<std::string> failed;  // the keys whose values failed their checks
  for (const Problem& p : out) failed.insert(p.inputs.begin(), p.inputs.end());
  const auto keep = [&](std::vector<Problem> found) {
    for (Problem& p : found) {
      if (std::none_of(p.inputs.begin(), p.inputs.end(),
                       [&](const std::string& key) { return failed.count(key) > 0; }))
        out.push_back(std::move(p));
    }
  };
  keep(rules::plant_inertia(scenario.arm));
  keep(rules::initial_inertia(scenario.controller, scenario.arm));
  keep(rules::condition_12(scenario.controller));
  keep(rules::condition_20(scenario.controller));
  keep(rules::steps(scenario.simulation));
  keep(rules::sampling(scenario.controller, scenario.simulation));
  keep(rules::sensors(scenario.sensors));
  keep(rules::projection(scenario.controller));
  keep(rules::leakage(scenario.controller, scenario.simulation));
  keep(rules::mujoco_plant(scenario));
  keep(rules::verdict(scenario));
  return out;
}

}  // namespace aic::io
