// The scenario of one simulation run: arm, environment, desired path, controller gains,
// integration settings and output settings. The environment, the path and the controller's
// choices are the physics types themselves (aic/environment, aic/path, aic/control, aic/model);
// the lists whose length depends on the arm model are plain vectors, fixed by the runner.
// The keys, defaults, units and checks of every field are declared once, in scenario_schema.hpp
// (library-internal), from which the loader, the YAML writer and docs/scenario.md follow.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "aic/chain/chain.hpp"
#include "aic/control/adaptive_impedance.hpp"
#include "aic/control/potential.hpp"
#include "aic/control/sampled_controller.hpp"
#include "aic/environment/contact.hpp"
#include "aic/model/arm_model.hpp"
#include "aic/path/desired_path.hpp"

namespace aic::io {

// Every problem found in a scenario, one line per problem:
// "FILE:LINE:COL: dotted.key: what is wrong" (or "--set key=value: dotted.key: ...").
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<std::string> problems);
  // The individual problems, in the order found (what() joins them with '\n').
  const std::vector<std::string>& problems() const noexcept { return problems_; }

 private:
  std::vector<std::string> problems_;
};

enum class ArmModel { planar2r, planar2r_horizontal, serial };

// Vector lengths of an arm model: n joints, m task coordinates, r kinematic and p dynamic
// parameters. A serial arm's come from its description (dimensions(const Arm&)).
struct ModelDimensions {
  std::size_t joints = 0;     // n
  std::size_t task = 0;       // m
  std::size_t kinematic = 0;  // r
  std::size_t dynamic = 0;    // p
};
ModelDimensions dimensions(ArmModel model);  // the closed-form models; not serial

// Friction of the plant only (unmodelled by the controller). When disabled, the coefficients
// are zeros.
struct Friction {
  bool enabled = false;
  std::vector<double> viscous;           // f_v [n] (N m s/rad)
  std::vector<double> coulomb_positive;  // f_c for q̇ > 0 [n] (N m)
  std::vector<double> coulomb_negative;  // f_c for q̇ < 0 [n] (N m)
  bool operator==(const Friction&) const = default;
};

// Exactly one of task_position (with elbow) or joint_position is set.
struct InitialState {
  std::optional<std::vector<double>> task_position;   // x(0) [m] (m)
  std::optional<model::Elbow> elbow;                  // set iff task_position is set
  std::optional<std::vector<double>> joint_position;  // q(0) [n] (rad)
  std::vector<double> joint_velocity;                 // q̇(0) [n] (rad/s), default zeros
  bool operator==(const InitialState&) const = default;
};

// A payload rigidly held at the tip: a mass there, with its own moment of inertia about the tip.
struct Payload {
  double mass = 0.0;     // m_p (kg)
  double inertia = 0.0;  // I_p (kg m²), 0: a point mass
  bool operator==(const Payload&) const = default;
};

// The physical description of the arm, the alternative to the base parameters θk, θd (the
// formulas that derive them are in aic/model/physical.hpp, documented in docs/model.md).
struct PhysicalArm {
  std::vector<double> link_lengths;     // l [n] (m)
  std::vector<double> link_masses;      // m [n] (kg)
  std::vector<double> centers_of_mass;  // lc [n] (m), from joint i along link i
  std::vector<double> link_inertias;    // I [n] (kg m²), about the centre of mass
  std::optional<double> gravity;        // g (m/s²), planar2r only; absent: 9.81
  std::optional<Payload> payload;       // absent: none
  // θk and θd derived from the above: filled in by the loader and written by to_yaml for the
  // record; a file that gives them must give the values the physical ones derive.
  std::optional<std::vector<double>> derived_kinematic_parameters;  // θk [r] (m)
  std::optional<std::vector<double>> derived_dynamic_parameters;    // θd [p]
  bool operator==(const PhysicalArm&) const = default;
};

inline constexpr double kStandardGravity = 9.81;  // m/s², the value Table 1 was computed with

// One row of a standard (distal) Denavit–Hartenberg table (docs/arms.md, "DH table"): the pose of
// DH frame i in frame i-1, A_i = Rot(z, q_i + offset) Trans(z, d) Trans(x, a) Rot(x, alpha), and
// link i's inertial parameters in DH frame i, as Corke's Robotics Toolbox gives them.
struct DhLink {
  std::optional<std::string> name;     // the joint's name; absent: "joint<i>" (1-based)
  double a = 0.0;                      // a_i (m), along x_i
  double alpha = 0.0;                  // α_i (rad), about x_i
  double d = 0.0;                      // d_i (m), along z_{i-1}
  double offset = 0.0;                 // θ_i = q_i + offset (rad)
  double mass = 0.0;                   // m_i (kg)
  std::vector<double> center_of_mass;  // r_i [3] (m), in DH frame i
  // I_i (kg m²) about the centre of mass in frame i's axes: [Ixx, Iyy, Izz] or
  // [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] (the matrix's elements), as written.
  std::vector<double> inertia;
  std::optional<double> effort_limit;  // |τ_i| bound (N m); absent: none
  double viscous = 0.0;                // viscous friction (N m s/rad)
  double coulomb = 0.0;                // Coulomb friction (N m), both directions
  bool operator==(const DhLink&) const = default;
};

// The tip of a DH table: the point d z_n + a x_n of the last DH frame n.
struct DhTip {
  double d = 0.0;  // m
  double a = 0.0;  // m
  bool operator==(const DhTip&) const = default;
};

// A serial arm described by a URDF file or a DH table (docs/arms.md); its θk and θd are derived
// from the chain by the generic model (aic/chain/serial_arm.hpp, docs/arm_derivation.md).
struct SerialDescription {
  // The URDF file. As read: relative to the scenario file's folder (or to the working folder for
  // text without a file); the loader makes it absolute, which the resolved scenario records.
  // Empty when the chain is the DH table.
  std::string urdf;
  std::optional<std::string> tip;  // URDF: the tip link; absent: the end of the chain
  bool split_axes = false;         // URDF: one length per nonzero component of a joint offset
  std::vector<DhLink> dh;          // the DH table, one row per joint from the base; empty: none
  DhTip dh_tip;                    // with dh: the tip point in the last DH frame
  std::vector<double> gravity;     // (m/s²) in the chain's base frame; absent: [0, 0, -9.81]
  // θk and θd derived from the chain: written by the resolved scenario for the record; a file
  // that gives them must give the values the URDF or the DH table derives.
  std::optional<std::vector<double>> derived_kinematic_parameters;  // θk [r] (m)
  std::optional<std::vector<double>> derived_dynamic_parameters;    // θd [p]
  // Filled by the loader, not read: the chain the description gives, and what θk and θd are
  // (names, with units; written as comments by the resolved scenario).
  std::shared_ptr<const chain::Chain> chain;
  std::vector<std::string> kinematic_parameter_definitions;
  std::vector<std::string> dynamic_parameter_definitions;
  // Two descriptions are the same when they say the same; the loaded chain follows from them.
  bool operator==(const SerialDescription& o) const {
    return urdf == o.urdf && tip == o.tip && split_axes == o.split_axes && dh == o.dh &&
           dh_tip == o.dh_tip && gravity == o.gravity &&
           derived_kinematic_parameters == o.derived_kinematic_parameters &&
           derived_dynamic_parameters == o.derived_dynamic_parameters;
  }
};

// The gravity a serial description gives, or its default [0, 0, −g] when the list is empty (a
// description built in code; the loader fills the list in).
Eigen::Vector3d gravity_of(const SerialDescription& description);

struct Arm {
  ArmModel model = ArmModel::planar2r;
  // The arm's file, for arm.model serial (and only then).
  std::optional<SerialDescription> description;
  // The base parameters the plant uses: as given, or derived from `physical` by the loader.
  std::vector<double> kinematic_parameters;  // θk [r] (m)
  std::vector<double> dynamic_parameters;    // θd [p]
  // Given instead of kinematic_parameters and dynamic_parameters (never with them).
  std::optional<PhysicalArm> physical;
  Friction friction;
  std::vector<double> torque_limits;  // T [n] (N m)
  bool saturate_torque = false;       // clip τ to ±T before the plant
  InitialState initial;
  bool operator==(const Arm&) const = default;
};

// Desired impedance M_d ẍ_fe + B_d ẋ_fe + K_d x_fe = f_e (diagonal matrices).
struct Impedance {
  std::vector<double> inertia;                   // M_d [m] (kg)
  std::optional<std::vector<double>> damping;    // B_d [m] (N s/m); set unless free space
  std::optional<std::vector<double>> stiffness;  // K_d [m] (N/m); set iff damping is set
  bool operator==(const Impedance&) const = default;
};

struct Adaptation {
  std::vector<double> dynamic_gain;             // Γ_d [p]
  std::vector<double> kinematic_gain;           // Γ_k [r]
  std::vector<double> kinematic_filter_weight;  // Λ_k [m]
  bool operator==(const Adaptation&) const = default;
};

struct InitialEstimates {
  std::vector<double> kinematic;  // θ̂k(0) [r] (m)
  std::vector<double> dynamic;    // θ̂d(0) [p]
  bool operator==(const InitialEstimates&) const = default;
};

// Robust modifications of the adaptation laws (17), (18); every one is off when its keys are
// absent (the paper's laws). Bounds come in lower/upper pairs.
struct RobustAdaptation {
  std::optional<std::vector<double>> dynamic_lower_bound;    // l_d [p]
  std::optional<std::vector<double>> dynamic_upper_bound;    // u_d [p]
  std::optional<std::vector<double>> kinematic_lower_bound;  // l_k [r] (m)
  std::optional<std::vector<double>> kinematic_upper_bound;  // u_k [r] (m)
  std::optional<double> dynamic_leakage;                     // σ_d ≥ 0
  std::optional<double> kinematic_leakage;                   // σ_k ≥ 0
  std::optional<double> dead_zone;                           // d_0 ≥ 0 on ‖ξ̃ + ζ̂‖
  bool operator==(const RobustAdaptation&) const = default;
};

struct Controller {
  control::Potential potential = control::Potential::kPd;
  std::vector<double> proportional_gain;  // K_P [m]
  std::vector<double> derivative_gain;    // K_D [m]
  Impedance impedance;
  Adaptation adaptation;
  double kinematic_filter_cutoff = 0.0;  // λ (rad/s), eq. (5)
  control::AccelerationSource acceleration_source = control::AccelerationSource::kFiltered;
  // λ_a (s) of α = s/(λ_a s + 1) q̇; set iff acceleration_source is filtered.
  std::optional<double> acceleration_filter_time_constant;
  control::JacobianRate jacobian_rate = control::JacobianRate::kHeld;
  InitialEstimates initial_estimates;
  // T_s (s) of the sampled controller, a whole multiple of simulation.time_step; absent: the
  // continuous controller.
  std::optional<double> sample_period;
  // Computation delay in whole samples (the torque from the samples at t_k acts from t_{k+d});
  // only with sample_period; absent: 0.
  std::optional<int> sample_delay;
  // How the filters of eq. (5) are discretized; only with sample_period; absent: consistent.
  std::optional<control::KinematicDiscretization> kinematic_discretization;
  // s (m) of the Tanh(P)D potential, ∇U_P = K_P s tanh(ξ̃/s); only with potential tanh_pd;
  // absent: 1 m, the form as printed.
  std::optional<double> tanh_scale;
  RobustAdaptation robust_adaptation;
  bool operator==(const Controller&) const = default;
};

// How the joint velocity is measured: a velocity sensor (with Gaussian noise), or the backward
// difference of the sampled (quantized) joint position over T_s.
enum class VelocitySensor { measured, difference };

// The sensors of a sampled controller; every one is ideal when its keys are absent.
struct Sensors {
  std::optional<int> encoder_counts;               // counts per revolution, every joint
  std::optional<VelocitySensor> joint_velocity;    // absent: measured
  std::optional<double> velocity_noise;            // σ (rad/s), measured velocity only
  std::optional<std::vector<double>> force_noise;  // σ per axis [m] (N)
  std::optional<std::vector<double>> force_bias;   // per axis [m] (N)
  std::optional<double> force_resolution;          // quantum of the force reading (N)
  std::optional<int> seed;                         // of the noise generator; absent: 1
  bool operator==(const Sensors&) const = default;
};

// The criteria a run's verdict is judged by (docs/scenario.md's verdict section): each bound is
// on one /summary metric; absent: that criterion is not judged, and a run with none has no
// verdict. A value on its bound passes.
struct Verdict {
  std::optional<double> max_rms_tracking_error_last_quarter;   // on x̃ (m)
  std::optional<double> max_rms_impedance_error_last_quarter;  // on ξ̃ (m)
  std::optional<double> max_saturation_fraction;               // 0 to 1
  std::optional<double> min_contact_fraction;                  // 0 to 1; needs a surface
  bool operator==(const Verdict&) const = default;
};

struct Simulation {
  double duration = 0.0;   // s
  double time_step = 0.0;  // RK4 step h (s)
  bool operator==(const Simulation&) const = default;
};

// The plant's physics: the closed form (eq. (7) with the spring contact of the environment) or
// MuJoCo's rigid-body dynamics and contacts (docs/mujoco.md).
enum class PlantType { closed_form, mujoco };

// MuJoCo's contact between the tip's sphere and the environment's geometry (docs/mujoco.md).
struct MujocoContact {
  // [timeconst, dampratio] or [−k, −b]; absent: the environment's stiffness and damping.
  std::optional<std::vector<double>> solref;
  std::vector<double> solimp{0.05, 0.05, 0.001, 0.5, 2.0};  // [d0, dwidth, width, midpoint, power]
  double friction = 0.0;                                    // μ; 0: frictionless
  int ring_segments = 180;                                  // capsules of a ring
  double ring_thickness = 0.01;                             // their radius (m)
  bool operator==(const MujocoContact&) const = default;
};

struct PlantSettings {
  PlantType type = PlantType::closed_form;
  // The MJCF file of a MuJoCo plant; as read, relative to the scenario file's folder; the loader
  // makes it absolute.
  std::string model;
  std::string tip = "tip";  // the site (and sphere geom) at the tip
  MujocoContact contact;
  bool operator==(const PlantSettings&) const = default;
};

// What a trace file holds: everything, or the root attributes and /summary only.
enum class OutputContent { traces, summary };

struct Output {
  int decimation = 10;  // log every decimation-th step
  int compression = 0;  // deflate level 0..9 (0: none, the fastest)
  OutputContent content = OutputContent::traces;
  bool operator==(const Output&) const = default;
};

// What the end effector touches and the path it follows: planar ones (m = 2: ring, wall and the
// paper's paths) and spatial ones (m = 3: sphere, plane and the paths in space); free space is
// either. The loader accepts only those of the arm's task dimension (task_dimension below).
using ScenarioEnvironment = std::variant<environment::FreeSpace, environment::Ring,
                                         environment::Wall, environment::Ball, environment::Plane>;
using ScenarioPath = std::variant<path::Lissajous, path::Circle, path::SetPoint, path::Lissajous3,
                                  path::Circle3, path::Line3, path::SetPoint3>;

// The task dimension m an environment or a path is written for: 2 or 3; 0 for free space (any).
int task_dimension(const ScenarioEnvironment& environment);
int task_dimension(const ScenarioPath& path);

struct Scenario {
  Arm arm;
  PlantSettings plant;
  // Wall and plane normals and a circle's axes are of unit length (the loader normalises them).
  ScenarioEnvironment environment;
  ScenarioPath path;
  Controller controller;
  Sensors sensors;
  Simulation simulation;
  Output output;
  Verdict verdict;
  bool operator==(const Scenario&) const = default;
};

// ---- the rules that relate several values, callable without YAML -----------------------------

// One problem of a set of parameters: the key it is about, dotted as the loader names it
// ("controller.derivative_gain"), and what is wrong, with the values and the rule
// ("condition (20) min K_D > max M_d does not hold: ..."). `inputs` are the keys the rule read;
// the loader reports the problem only when none of them failed to read, and prefixes
// "FILE:LINE:COL: key: " to the message.
struct Problem {
  std::string key;
  std::string message;
  std::vector<std::string> inputs;
  bool operator==(const Problem&) const = default;
};

// The most steps a run may take (2^53: every step index is then exact as a double) and the
// longest computation delay, in samples (the delay pipeline holds d + 1 torques).
inline constexpr double kMaxSteps = 9007199254740992.0;
inline constexpr int kMaxSampleDelay = 1000000;

// The arm: M(q; θd) positive definite for every q (the plant inverts it at every instant).
std::vector<Problem> validate(const Arm& arm);
// The integration: h ≤ duration, at most kMaxSteps steps.
std::vector<Problem> validate(const Simulation& simulation);
// The controller, for an arm model and an integration: conditions (12) and (20), M̂0 positive
// definite for every q, the sampled controller's period and delay, the projection bounds and the
// leakage's stability limit. The rules of which keys go together are the loader's.
std::vector<Problem> validate(const Controller& controller, ArmModel model,
                              const Simulation& simulation);
// The sensors: a velocity noise only on a measured velocity.
std::vector<Problem> validate(const Sensors& sensors);
// Every value against the check its key declares (docs/scenario.md's "check" column: > 0, ≥ 0,
// a non-zero vector, ...; the problem at KEY[i] for a list's element), then all of the above, in
// the order the loader reports them, less those computed from a value that failed its check.
// The runner calls it before every run (runner::run_scenario, runner::check_scenario).
std::vector<Problem> validate(const Scenario& scenario);

// Reads, applies the overrides to, and validates a scenario file. Overrides are
// "dotted.key=VALUE" with VALUE parsed as YAML; they may add keys the file lacks. A relative file
// named in the scenario (arm.description.urdf) is relative to the file's folder (to the working
// folder when an override gives it).
// Throws ConfigError listing every problem found.
Scenario load_scenario(const std::filesystem::path& file,
                       const std::vector<std::string>& overrides = {});

// The same from YAML text; source_name is used in place of the file name in messages, and a
// relative file named in the text is relative to the working folder.
Scenario parse_scenario(std::string_view yaml_text, std::string_view source_name,
                        const std::vector<std::string>& overrides = {});

// The fully resolved scenario as YAML, every key explicit (defaults filled in), doubles written
// so that they read back exactly: parse_scenario(to_yaml(s), ...) == s.
std::string to_yaml(const Scenario& scenario);

// The Markdown reference of every key (type, default, unit, paper symbol, rule), generated from
// the same declarations as the loader; docs/scenario.md embeds it.
std::string scenario_reference_markdown();

// The same reference as one JSON object, from the same walk of the schema:
// {"schema_version": 1, "keys": {"DOTTED.KEY": {"type", "symbol", "unit", "presence"
// (required | optional | conditional), "default" (text or null), "doc", "choices" (names, only
// for a choice)}, ...}} in schema order, each key once.
std::string scenario_reference_json();

// Names as written in the scenario files.
std::string_view to_string(ArmModel value);
std::string_view to_string(model::Elbow value);
std::string_view to_string(environment::ContactLaw value);
std::string_view to_string(OutputContent value);
std::string_view to_string(PlantType value);
std::string_view to_string(control::Potential value);
std::string_view to_string(control::AccelerationSource value);
std::string_view to_string(const ScenarioEnvironment& value);  // its type: "ring", "plane", ...
std::string_view to_string(const ScenarioPath& value);         // its type: "circle", "line3", ...

}  // namespace aic::io
