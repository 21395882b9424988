// The semantic step of the loader: the rules that relate several fields (which keys go together,
// the arm's two forms, the derivation of θk, θd from a physical arm), reported at their keys.
// The rules that judge values only are validate.cpp's (validate_rules.hpp); this file says where.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "aic/model/physical.hpp"
#include "aic/model/planar2r.hpp"
#include "aic/model/planar2r_horizontal.hpp"
#include "number_text.hpp"
#include "scenario_rules.hpp"
#include "validate_rules.hpp"

namespace aic::io::detail {

namespace {

// ---- the physics the loader needs: the derivation of θk, θd and the initial inertia -----------

model::PhysicalParameters physical_parameters(const PhysicalArm& ph) {
  model::PhysicalParameters a;
  for (int i = 0; i < 2; ++i) {
    const auto at = static_cast<std::size_t>(i);
    a.link_lengths[i] = ph.link_lengths.at(at);
    a.link_masses[i] = ph.link_masses.at(at);
    a.centers_of_mass[i] = ph.centers_of_mass.at(at);
    a.link_inertias[i] = ph.link_inertias.at(at);
  }
  if (ph.payload) {
    a.payload_mass = ph.payload->mass;
    a.payload_inertia = ph.payload->inertia;
  }
  a.gravity = ph.gravity.value_or(0.0);  // the horizontal arm has none
  return a;
}

template <class V>
std::vector<double> to_vector(const V& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

// θk and θd of the arm model from its physical description (the formulas: model/physical.hpp).
std::pair<std::vector<double>, std::vector<double>> derive_base_parameters(ArmModel arm,
                                                                           const PhysicalArm& ph) {
  const model::PhysicalParameters a = physical_parameters(ph);
  const std::vector<double> theta_k = to_vector(model::kinematic_parameters_of(a));
  switch (arm) {
    case ArmModel::planar2r_horizontal:
      return {theta_k, to_vector(model::Planar2RHorizontal::dynamic_parameters(a))};
    case ArmModel::serial:  // refused with arm.physical before (serial_form)
    case ArmModel::planar2r:
      break;
  }
  return {theta_k, to_vector(model::Planar2R::dynamic_parameters(a))};
}

// ---- the semantic step: rules that relate several fields --------------------------------------

class SemanticChecks {
 public:
  SemanticChecks(const ScenarioReader& reader, std::vector<std::string>& problems)
      : reader_(reader), problems_(problems) {}

  void run(Scenario& s) {
    friction(s.arm.friction);
    initial_state();
    arm_form(s.arm);
    inertia_matrices(s);
    impedance(s);
    derivative_gain(s.controller);
    acceleration(s.controller);
    simulation(s.simulation);
    sampling(s.controller, s.simulation);
    kinematic_discretization(s.controller);
    sensors(s.sensors);
    potential_scale(s.controller);
    robust_adaptation(s.controller);
    leakage(s.controller, s.simulation);
    world_dimension(s);
    plant(s);
    circle_axes(s.path);
    report(rules::verdict(s));
    if (auto* wall = std::get_if<environment::Wall>(&s.environment)) normalise(wall->normal);
    if (auto* plane = std::get_if<environment::Plane>(&s.environment)) normalise(plane->normal);
  }

 private:
  bool ok(std::initializer_list<const char*> paths) const {
    return std::none_of(paths.begin(), paths.end(),
                        [&](const char* p) { return reader_.failed(p); });
  }
  void add(const std::string& where_path, const std::string& path, const std::string& message) {
    problems_.push_back(reader_.location(where_path) + ": " + path + ": " + message);
  }
  void parent_missing(const std::string& parent, const std::string& path, const std::string& why) {
    add(parent, path, "missing required key (" + why + ")");
  }

  void friction(const Friction& f) {
    if (!f.enabled || !ok({"arm.friction.enabled"})) return;
    for (const char* key : {"viscous", "coulomb_positive", "coulomb_negative"}) {
      const std::string path = std::string("arm.friction.") + key;
      if (!reader_.present(path)) {
        parent_missing("arm.friction", path, "required when arm.friction.enabled is true");
      }
    }
  }

  void initial_state() {
    const bool task = reader_.present("arm.initial.task_position");
    const bool joint = reader_.present("arm.initial.joint_position");
    const bool elbow = reader_.present("arm.initial.elbow");
    if (!reader_.present("arm.initial")) return;  // reported missing already
    if (!task && !joint) {
      add("arm.initial", "arm.initial",
          "exactly one of task_position and joint_position is required, got neither");
    } else if (task && joint) {
      add("arm.initial.joint_position", "arm.initial.joint_position",
          "not allowed together with arm.initial.task_position (give exactly one of them)");
    } else if (task && !elbow) {
      parent_missing("arm.initial", "arm.initial.elbow", "required with arm.initial.task_position");
    } else if (joint && elbow) {
      add("arm.initial.elbow", "arm.initial.elbow",
          "must be absent when arm.initial.joint_position is given");
    }
  }

  // ---- the arm's two forms and its physical consistency ----

  // Exactly one of the base form and the physical description; the physical one's rules
  // (centres of mass on their links, gravity only for the vertical arm) and its derivation of
  // θk, θd (aic/model/physical.hpp).
  void arm_form(Arm& arm) {
    if (!reader_.present("arm")) return;
    const bool kinematic = reader_.present("arm.kinematic_parameters");
    const bool dynamic = reader_.present("arm.dynamic_parameters");
    const bool physical = reader_.present("arm.physical");
    const bool serial = arm.model == ArmModel::serial && ok({"arm.model"});
    if (serial) {
      serial_form(arm, kinematic, dynamic, physical);
      return;
    }
    if (reader_.present("arm.description")) {
      add("arm.description", "arm.description",
          "only allowed with arm.model serial (the closed-form models' parameters are "
          "arm.kinematic_parameters and arm.dynamic_parameters, or arm.physical)");
    }
    arm.description.reset();
    if (!reader_.present("arm.torque_limits")) {
      parent_missing("arm", "arm.torque_limits", "required unless arm.model is serial");
    }
    if (!physical) {
      arm.physical.reset();
      for (auto [given, key] : {std::pair{kinematic, "arm.kinematic_parameters"},
                                std::pair{dynamic, "arm.dynamic_parameters"}}) {
        if (!given) parent_missing("arm", key, "required unless arm.physical is given");
      }
      return;
    }
    for (auto [given, key] : {std::pair{kinematic, "arm.kinematic_parameters"},
                              std::pair{dynamic, "arm.dynamic_parameters"}}) {
      if (given) {
        add(key, key,
            "not allowed together with arm.physical (give the base parameters or the physical "
            "description, not both)");
      }
    }
    PhysicalArm& ph = *arm.physical;
    if (!reader_.present("arm.physical.payload")) ph.payload.reset();
    if (!reader_.present("arm.physical.derived.kinematic_parameters"))
      ph.derived_kinematic_parameters.reset();
    if (!reader_.present("arm.physical.derived.dynamic_parameters"))
      ph.derived_dynamic_parameters.reset();
    const bool model_ok = ok({"arm.model"});
    const bool vertical = arm.model == ArmModel::planar2r;
    if (model_ok && !vertical && reader_.present("arm.physical.gravity")) {
      add("arm.physical.gravity", "arm.physical.gravity",
          "must be absent for arm.model " + std::string(to_string(arm.model)) +
              " (gravity is normal to the plane of motion)");
    } else if (model_ok && vertical && !ph.gravity) {
      ph.gravity = kStandardGravity;
    }
    bool consistent = true;
    if (ok({"arm.physical.link_lengths", "arm.physical.centers_of_mass"}) &&
        reader_.present("arm.physical.link_lengths") &&
        reader_.present("arm.physical.centers_of_mass")) {
      for (std::size_t i = 0; i < ph.link_lengths.size(); ++i) {
        if (!(ph.centers_of_mass[i] <= ph.link_lengths[i])) {
          std::string idx(1, '[');  // appended: GCC 12 warns falsely about "[" + std::string
          idx += std::to_string(i);
          idx += ']';
          add("arm.physical.centers_of_mass", "arm.physical.centers_of_mass" + idx,
              "must be ≤ arm.physical.link_lengths" + idx + " = " +
                  text::number(ph.link_lengths[i]) +
                  " (the centre of mass lies on its link), got " +
                  text::number(ph.centers_of_mass[i]));
          consistent = false;
        }
      }
    }
    const bool complete = reader_.present("arm.physical.link_lengths") &&
                          reader_.present("arm.physical.link_masses") &&
                          reader_.present("arm.physical.centers_of_mass") &&
                          reader_.present("arm.physical.link_inertias");
    const bool read =
        ok({"arm.physical.link_lengths", "arm.physical.link_masses", "arm.physical.centers_of_mass",
            "arm.physical.link_inertias", "arm.physical.gravity"}) &&
        (!reader_.present("arm.physical.payload") ||
         ok({"arm.physical.payload.mass", "arm.physical.payload.inertia"}));
    if (!consistent || !complete || !read || !model_ok || kinematic || dynamic) {
      return;
    }
    auto [theta_k, theta_d] = derive_base_parameters(arm.model, ph);
    auto compare = [&](const std::optional<std::vector<double>>& given,
                       const std::vector<double>& derived, const char* key) {
      if (given && *given != derived) {
        add(key, key,
            "must equal what the physical values give, " + text::list(derived) + ", got " +
                text::list(*given) +
                " (it is written for the record; remove it to derive it again)");
      }
    };
    compare(ph.derived_kinematic_parameters, theta_k, "arm.physical.derived.kinematic_parameters");
    compare(ph.derived_dynamic_parameters, theta_d, "arm.physical.derived.dynamic_parameters");
    ph.derived_kinematic_parameters = theta_k;
    ph.derived_dynamic_parameters = theta_d;
    arm.kinematic_parameters = std::move(theta_k);
    arm.dynamic_parameters = std::move(theta_d);
    arm_parameters_derived_ = true;
  }

  // A serial arm: its description, and θk, θd, the torque limits and the friction from its file
  // (the derivation ran when the reader read the description, scenario_reader.hpp).
  void serial_form(Arm& arm, bool kinematic, bool dynamic, bool physical) {
    for (auto [given, key] :
         {std::pair{kinematic, "arm.kinematic_parameters"},
          std::pair{dynamic, "arm.dynamic_parameters"}, std::pair{physical, "arm.physical"}}) {
      if (given) {
        add(key, key,
            "not allowed with arm.model serial (θk and θd are derived from arm.description)");
      }
    }
    arm.physical.reset();
    if (!reader_.present("arm.description")) {
      parent_missing("arm", "arm.description", "required when arm.model is serial");
      arm.description.reset();
      return;
    }
    SerialDescription& d = *arm.description;
    if (!reader_.present("arm.description.derived.kinematic_parameters"))
      d.derived_kinematic_parameters.reset();
    if (!reader_.present("arm.description.derived.dynamic_parameters"))
      d.derived_dynamic_parameters.reset();
    const auto& derived = reader_.serial();
    if (!derived || kinematic || dynamic || physical) return;
    const std::string source = d.dh.empty() ? "the URDF" : "the DH table";
    auto compare = [&](const std::optional<std::vector<double>>& given,
                       const std::vector<double>& values, const char* key) {
      if (given && *given != values) {
        add(key, key,
            "must equal what " + source + " gives, " + text::list(values) + ", got " +
                text::list(*given) +
                " (it is written for the record; remove it to derive it again)");
      }
    };
    compare(d.derived_kinematic_parameters, derived->kinematic_parameters,
            "arm.description.derived.kinematic_parameters");
    compare(d.derived_dynamic_parameters, derived->dynamic_parameters,
            "arm.description.derived.dynamic_parameters");
    d.derived_kinematic_parameters = derived->kinematic_parameters;
    d.derived_dynamic_parameters = derived->dynamic_parameters;
    arm.kinematic_parameters = derived->kinematic_parameters;
    arm.dynamic_parameters = derived->dynamic_parameters;
    arm_parameters_derived_ = true;
    const chain::Chain& c = *derived->chain;
    if (!reader_.present("arm.torque_limits")) {
      std::vector<double> limits;
      std::string without;
      for (const chain::Joint& j : c.joints) {
        if (j.effort_limit) {
          limits.push_back(*j.effort_limit);
        } else {
          without += (without.empty() ? "" : ", ") + j.name + " (" + j.where + ")";
        }
      }
      if (without.empty()) {
        arm.torque_limits = std::move(limits);
      } else {
        parent_missing("arm", "arm.torque_limits",
                       d.dh.empty() ? "the URDF gives no <limit effort> for " + without
                                    : "the DH table gives no effort_limit for " + without);
      }
    }
    if (!reader_.present("arm.friction")) {
      Friction f;
      for (const chain::Joint& j : c.joints) {
        f.viscous.push_back(j.damping);
        f.coulomb_positive.push_back(j.friction);
        f.coulomb_negative.push_back(j.friction);
        f.enabled = f.enabled || j.damping != 0.0 || j.friction != 0.0;
      }
      if (f.enabled) arm.friction = std::move(f);
    }
  }

  // M(q; θd) and M̂0 = M(q; θ̂d(0)) positive definite for every q (validate.cpp). A physical
  // arm's θd is judged once derived; given with base parameters too, it is reported above.
  void inertia_matrices(const Scenario& s) {
    if (arm_parameters_derived_ || !s.arm.physical) report(rules::plant_inertia(s.arm));
    report(rules::initial_inertia(s.controller, s.arm));
  }

  bool arm_parameters_derived_ = false;

  void impedance(const Scenario& s) {
    if (!reader_.present("controller.impedance")) return;
    const bool damping = reader_.present("controller.impedance.damping");
    const bool stiffness = reader_.present("controller.impedance.stiffness");
    const bool free = std::holds_alternative<environment::FreeSpace>(s.environment);
    if (!free && reader_.present("environment.type") && ok({"environment.type"})) {
      const std::string type(to_string(s.environment));
      for (auto [given, key] : {std::pair{damping, "damping"}, std::pair{stiffness, "stiffness"}}) {
        if (!given) {
          parent_missing("controller.impedance", std::string("controller.impedance.") + key,
                         "required when environment.type is " + type);
        }
      }
    } else if (damping != stiffness) {
      const char* absent = damping ? "stiffness" : "damping";
      const char* given = damping ? "damping" : "stiffness";
      parent_missing("controller.impedance", std::string("controller.impedance.") + absent,
                     std::string("required together with controller.impedance.") + given);
    }
    report(rules::condition_12(s.controller));
  }

  void derivative_gain(const Controller& c) { report(rules::condition_20(c)); }

  void acceleration(const Controller& c) {
    if (!reader_.present("controller.acceleration_source") ||
        !ok({"controller.acceleration_source"})) {
      return;
    }
    const std::string path = "controller.acceleration_filter_time_constant";
    const bool given = reader_.present(path);
    if (c.acceleration_source == control::AccelerationSource::kFiltered && !given) {
      parent_missing("controller", path,
                     "required when controller.acceleration_source is filtered");
    } else if (c.acceleration_source == control::AccelerationSource::kExact && given) {
      add(path, path, "must be absent when controller.acceleration_source is exact");
    }
  }

  void simulation(const Simulation& s) { report(rules::steps(s)); }

  // Sensors sample at T_s; a noise on a differenced velocity has no meaning.
  void sensors(const Sensors& sn) {
    if (reader_.present("sensors") && !reader_.present("controller.sample_period")) {
      add("sensors", "sensors",
          "only allowed with controller.sample_period (sensors sample at T_s)");
    }
    report(rules::sensors(sn));
  }

  // The digital controller's keys: the delay only with T_s; the rules of T_s and the delay are
  // validate.cpp's.
  void sampling(const Controller& c, const Simulation& s) {
    const std::string period = "controller.sample_period";
    const std::string delay = "controller.sample_delay";
    if (!reader_.present(period)) {
      if (reader_.present(delay)) add(delay, delay, "only allowed with " + period);
      return;
    }
    report(rules::sampling(c, s));
  }

  // The discretization of eq. (5) belongs to a sampled controller; forward Euler of the filter
  // x̄' = λ (x − x̄) decays only for 0 < λ T_s < 2 (its multiplier is 1 − λ T_s).
  void kinematic_discretization(const Controller& c) {
    const std::string path = "controller.kinematic_discretization";
    const std::string period = "controller.sample_period";
    if (!reader_.present(path) || !ok({path.c_str()})) return;
    if (!reader_.present(period)) {
      add(path, path, "only allowed with " + period);
      return;
    }
    if (!c.kinematic_discretization ||
        *c.kinematic_discretization != control::KinematicDiscretization::kForwardEuler ||
        !c.sample_period || !ok({period.c_str(), "controller.kinematic_filter_cutoff"})) {
      return;
    }
    const double product = c.kinematic_filter_cutoff * *c.sample_period;
    if (!(product < 2.0)) {
      add(path, path,
          "euler needs λ T_s < 2 (forward Euler of the filters of eq. (5) decays only then), got "
          "controller.kinematic_filter_cutoff × controller.sample_period = " +
              text::number(c.kinematic_filter_cutoff) + " × " + text::number(*c.sample_period) +
              " = " + text::number(product) + "; take zoh or consistent, or sample_period < " +
              text::number(2.0 / c.kinematic_filter_cutoff));
    }
  }

  // The scale of the Tanh(P)D potential means nothing for PD.
  void potential_scale(const Controller& c) {
    const std::string path = "controller.tanh_scale";
    if (!reader_.present(path) || !reader_.present("controller.potential") ||
        !ok({"controller.potential"}) || c.potential == control::Potential::kTanhPd) {
      return;
    }
    add(path, path, "only allowed with controller.potential tanh_pd");
  }

  // Bounds of the projection: both or neither of a pair here; lower ≤ upper and the initial
  // estimate within them in validate.cpp.
  void robust_adaptation(const Controller& c) {
    for (const std::string which : {"dynamic", "kinematic"}) {
      const std::string section = "controller.robust_adaptation";
      const std::string lower_path = section + "." + which + "_lower_bound";
      const std::string upper_path = section + "." + which + "_upper_bound";
      const bool has_lower = reader_.present(lower_path);
      const bool has_upper = reader_.present(upper_path);
      if (has_lower != has_upper) {
        parent_missing(section, has_lower ? upper_path : lower_path,
                       "required together with " + (has_lower ? lower_path : upper_path));
      }
    }
    report(rules::projection(c));
  }

  // The σ-modification's stability limit (validate.cpp).
  void leakage(const Controller& c, const Simulation& s) { report(rules::leakage(c, s)); }

  // The problems of a rule of validate.cpp, at their keys, except those computed from a key
  // that failed to read (already reported, and its value is no value).
  void report(const std::vector<Problem>& found) {
    for (const Problem& p : found) {
      if (std::any_of(p.inputs.begin(), p.inputs.end(),
                      [&](const std::string& key) { return reader_.failed(key); })) {
        continue;
      }
      add(p.key, p.key, p.message);
    }
  }

  // The plant's keys: a MuJoCo plant's only with type mujoco; its model file made absolute; the
  // rules of validate.cpp (rules::mujoco_plant) once the arm, the environment and the path read.
  void plant(Scenario& s) {
    if (!reader_.present("plant") || !ok({"plant.type"})) return;
    if (s.plant.type != PlantType::mujoco) {
      for (const char* key : {"plant.model", "plant.tip", "plant.contact"}) {
        if (reader_.present(key)) add(key, key, "only allowed with plant.type mujoco");
      }
      return;
    }
    if (!reader_.present("plant.model")) {
      parent_missing("plant", "plant.model", "required with plant.type mujoco");
      return;
    }
    if (!ok({"plant.model", "arm.model", "environment.type", "path.type"})) return;
    s.plant.model = reader_.absolute_file("plant.model", s.plant.model);
    if (reader_.present("arm.description") && !reader_.serial()) return;
    report(rules::mujoco_plant(s));
  }

  // The environment and the path are written for the arm's task dimension: a planar one (ring,
  // wall, lissajous, circle, setpoint) for m = 2, a spatial one for m = 3 (free space: either).
  void world_dimension(const Scenario& s) {
    const std::optional<std::size_t> m = reader_.task_length();
    if (!m || !ok({"arm.model"})) return;
    auto check = [&](const char* key, std::string_view type, int dimension, const char* use) {
      if (dimension == 0 || static_cast<std::size_t>(dimension) == *m || !reader_.present(key) ||
          !ok({key})) {
        return;
      }
      const char* kind = dimension == 2 ? "planar (m = 2)" : "spatial (m = 3)";
      add(key, key,
          std::string(type) + " is " + kind + ", but the arm's task has " + std::to_string(*m) +
              " coordinates (" + arm_kind(s.arm) + "): use " + use);
    };
    const bool planar = *m == 2;
    check("environment.type", to_string(s.environment), task_dimension(s.environment),
          planar ? "free, ring or wall" : "free, sphere or plane");
    check("path.type", to_string(s.path), task_dimension(s.path),
          planar ? "lissajous, circle or setpoint" : "lissajous3, circle3, line3 or setpoint3");
  }
  static std::string arm_kind(const Arm& arm) {
    if (arm.model != ArmModel::serial) return "arm.model " + std::string(to_string(arm.model));
    const std::size_t joints =
        arm.description && arm.description->chain ? arm.description->chain->joints.size() : 0;
    return "arm.model serial, a chain of " + std::to_string(joints) + " joints";
  }

  // A circle's axes: orthogonal, then of unit length.
  void circle_axes(ScenarioPath& path) {
    auto* circle = std::get_if<path::Circle3>(&path);
    if (!circle || !ok({"path.axis_u", "path.axis_v"}) || !reader_.present("path.axis_u") ||
        !reader_.present("path.axis_v")) {
      return;
    }
    const Eigen::Vector3d& u = circle->axis_u;
    const Eigen::Vector3d& v = circle->axis_v;
    if (std::abs(u.dot(v)) > 1e-9 * u.norm() * v.norm()) {
      add("path.axis_v", "path.axis_v",
          "must be orthogonal to path.axis_u (|uᵀv| ≤ 1e-9 |u| |v|), got uᵀv = " +
              text::number(u.dot(v)) + " for |u| = " + text::number(u.norm()) +
              ", |v| = " + text::number(v.norm()));
      return;
    }
    normalise(circle->axis_u);
    normalise(circle->axis_v);
  }

  // Unit length; a vector already of unit length (to rounding) is kept as it is, so that the
  // written scenario reads back identically.
  template <int M>
  static void normalise(Eigen::Matrix<double, M, 1>& v) {
    double squared = 0.0;
    for (int i = 0; i < M; ++i) squared += v[i] * v[i];
    if (squared == 0.0 || std::abs(squared - 1.0) <= 4.0 * std::numeric_limits<double>::epsilon()) {
      return;
    }
    const double norm = std::sqrt(squared);
    for (int i = 0; i < M; ++i) v[i] /= norm;
  }

  const ScenarioReader& reader_;
  std::vector<std::string>& problems_;
};

}  // namespace

void check_rules(const ScenarioReader& reader, std::vector<std::string>& problems,
                 Scenario& scenario) {
  SemanticChecks(reader, problems).run(scenario);
}

}  // namespace aic::io::detail
