// The one place that declares the scenario's keys: for every field its key, type, default,
// paper symbol, unit and per-value check. The loader (ScenarioReader), the YAML writer
// (ScenarioWriter) and the Markdown reference (ScenarioDocumenter) all walk these functions.
// Checks that relate several fields (conditions (12) and (20), "exactly one of", "required when")
// are the semantic step in scenario.cpp; their rules are stated here in `rule` for the reference.
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include "aic/io/scenario.hpp"

namespace aic::io::schema {

// Whether a key must be written. `conditional`: the semantic step decides (see `rule`).
enum class Presence { required, optional, conditional };

// Per-value check, applied to a number or to every element of a list.
// inertia: a rigid body's inertia as 3 principal values (each ≥ 0) or 6 elements [Ixx, Iyy, Izz,
// Ixy, Iyz, Ixz] of a positive semidefinite matrix.
enum class Check {
  none,
  positive,
  nonnegative,
  nonzero,
  nonzero_vector,
  at_least_one,
  level_0_9,
  fraction,
  inertia
};

// Length of a list, in terms of the arm model's dimensions.
// space: 3, a base-frame vector; inertia: 3 or 6 (Check::inertia).
// solref, solimp: 2 and 5, MuJoCo's solver parameters.
enum class Dim { joints, task, kinematic, dynamic, space, inertia, solref, solimp };

struct Spec {
  std::string_view symbol;  // paper symbol, e.g. "K_P"
  std::string_view unit;    // SI unit, empty if none
  std::string_view doc;     // what it is
  Check check = Check::none;
  Presence presence = Presence::required;
  std::string_view default_text = {};  // for optional keys: the default, as the reference says it
  std::string_view rule = {};          // cross-field rule, for the reference
};

template <class Enum>
struct Choice {
  std::string_view name;
  Enum value;
  std::string_view doc;
};

struct Alternative {
  std::string_view name;
  std::string_view doc;
};

inline constexpr std::array<Choice<ArmModel>, 3> kArmModels{{
    {"planar2r", ArmModel::planar2r, "2-DOF direct-drive planar arm of Table 1 (q = 0 hangs down)"},
    {"planar2r_horizontal", ArmModel::planar2r_horizontal,
     "the same arm moving in a horizontal plane: no gravity, θd = [θd1, θd2, θd3]"},
    {"serial", ArmModel::serial,
     "a chain of 2 or 3 revolute joints read from a URDF file or a DH table (arm.description; "
     "docs/arms.md), θk and θd derived from it (docs/arm_derivation.md); its task is the tip "
     "position, m = n"},
}};
inline constexpr std::array<Choice<PlantType>, 2> kPlantTypes{{
    {"closed_form", PlantType::closed_form,
     "eq. (7) with arm.friction, and the environment's spring contact"},
    {"mujoco", PlantType::mujoco,
     "MuJoCo's dynamics of plant.model and its contacts with the environment as MuJoCo geometry "
     "(docs/mujoco.md)"},
}};

inline constexpr std::array<Choice<model::Elbow>, 2> kElbows{{
    {"positive", model::Elbow::kPositive, "q2 > 0"},
    {"negative", model::Elbow::kNegative, "q2 < 0"},
}};
inline constexpr std::array<Choice<environment::ContactLaw>, 2> kContactLaws{{
    {"unilateral", environment::ContactLaw::kUnilateral,
     "the surface only pushes; no force off the surface"},
    {"bilateral", environment::ContactLaw::kBilateral,
     "eq. (42) as printed; the force changes sign off the surface"},
}};
inline constexpr std::array<Choice<control::Potential>, 2> kPotentials{{
    {"pd", control::Potential::kPd, "U_P = ½ ξ̃ᵀ K_P ξ̃ (eq. 34)"},
    {"tanh_pd", control::Potential::kTanhPd, "∇U_P = K_P tanh(ξ̃) (Remark 1)"},
}};
inline constexpr std::array<Choice<control::AccelerationSource>, 2> kAccelerationSources{{
    {"filtered", control::AccelerationSource::kFiltered, "α = s/(λ_a s + 1) q̇ (Section 5.1)"},
    {"exact", control::AccelerationSource::kExact,
     "the plant's q̈ (the stability proof's assumption)"},
}};
inline constexpr std::array<Choice<control::JacobianRate>, 2> kJacobianRates{{
    {"held", control::JacobianRate::kHeld,
     "Ĵ̇ q̇ = J̇(q, q̇; θ̂k) q̇, the derivative along q̇ with θ̂k held"},
    {"total", control::JacobianRate::kTotal,
     "Ĵ̇ q̇ = J̇(q, q̇; θ̂k) q̇ + Y_k(q, q̇) θ̂̇k, the total time derivative of Ĵ(q; θ̂k) with θ̂̇k "
     "of eq. (18)"},
}};
inline constexpr std::array<Choice<control::KinematicDiscretization>, 3> kKinematicDiscretizations{{
    {"zoh", control::KinematicDiscretization::kZeroOrderHold,
     "each filter exact for its own input held over the sample: x̄_{k+1} = x_k + e (x̄_k − x_k), "
     "W_{k+1} = Y_k + e (W_k − Y_k), z_k = λ (x_k − x̄_k), e = e^{−λ T_s}; W_k θk − z = O(T_s)"},
    {"consistent", control::KinematicDiscretization::kConsistent,
     "both from the same sample interval: z_{k+1} = e z_k + (1 − e)(x_{k+1} − x_k)/T_s, "
     "W_{k+1} = e W_k + (1 − e)(Y_k + Y_{k+1})/2 (the trapezoid of Y_k); W_k θk − z = O(T_s²)"},
    {"euler", control::KinematicDiscretization::kForwardEuler,
     "forward Euler of both filters: x̄_{k+1} = x̄_k + λ T_s (x_k − x̄_k), "
     "W_{k+1} = W_k + λ T_s (Y_k − W_k); W_k θk − z = O(T_s); needs λ T_s < 2"},
}};
inline constexpr std::array<Choice<OutputContent>, 2> kOutputContents{{
    {"traces", OutputContent::traces, "the root attributes, every time series and /summary"},
    {"summary", OutputContent::summary,
     "the root attributes and /summary only, no time series (for sweeps that need the table)"},
}};
inline constexpr std::array<Choice<VelocitySensor>, 2> kVelocitySensors{{
    {"measured", VelocitySensor::measured, "a velocity sensor: q̇ plus Gaussian noise"},
    {"difference", VelocitySensor::difference,
     "the backward difference of the sampled joint position over T_s (0 at the first sample)"},
}};
inline constexpr std::array<Choice<environment::FreeSide>, 2> kFreeSides{{
    {"inside", environment::FreeSide::kInside,
     "free space is inside the surface: the arm moves within it and presses outwards (Test 2)"},
    {"outside", environment::FreeSide::kOutside,
     "free space is outside: an obstacle the arm presses on from without"},
}};
// The order is the variant's (ScenarioEnvironment, ScenarioPath).
inline constexpr std::array<Alternative, 5> kEnvironments{{
    {"free", "no contact: f_e ≡ 0 (any arm)"},
    {"ring", "ring surface of eqs. (42)-(43), a circle of the plane (planar arm, m = 2)"},
    {"wall", "flat wall, a half plane (planar arm, m = 2)"},
    {"sphere", "spherical surface, pressed from inside or from outside (spatial arm, m = 3)"},
    {"plane", "flat surface bounding a half-space (spatial arm, m = 3)"},
}};
inline constexpr std::array<Alternative, 7> kPaths{{
    {"lissajous", "Lissajous curve, eq. (39) (planar arm, m = 2)"},
    {"circle",
     "circle x_d = x_o + ρ [cos(ωt - φ_0), -sin(ωt - φ_0)], eq. (41) for φ_0 = 0 (planar arm, "
     "m = 2)"},
    {"setpoint", "constant desired position (planar arm, m = 2)"},
    {"lissajous3",
     "Lissajous curve in space, x_d,i = x_o,i + a_i sin(ω_i t + ψ_i) (spatial arm, m = 3)"},
    {"circle3",
     "circle in any plane of space, x_d = x_o + ρ (u cos(φ_0 - ωt) + v sin(φ_0 - ωt)); with u = "
     "e_1, v = e_2 it is eq. (41) (spatial arm, m = 3)"},
    {"line3",
     "straight line from start to end with the minimum-jerk time law over a duration, then "
     "holding at end (spatial arm, m = 3)"},
    {"setpoint3", "constant desired position (spatial arm, m = 3)"},
}};

// ---- the declarations -------------------------------------------------------------------------

template <class A>
void describe(A& a, Friction& f) {
  a.value("enabled", f.enabled,
          Spec{"", "", "friction acts on the plant (never modelled by the controller)"});
  constexpr std::string_view when = "required when enabled is true";
  a.vector("viscous", f.viscous, Dim::joints,
           Spec{"f_v", "N m s/rad", "viscous coefficients", Check::nonnegative,
                Presence::conditional, "zeros", when});
  a.vector("coulomb_positive", f.coulomb_positive, Dim::joints,
           Spec{"f_c+", "N m", "Coulomb friction for q̇ > 0", Check::nonnegative,
                Presence::conditional, "zeros", when});
  a.vector("coulomb_negative", f.coulomb_negative, Dim::joints,
           Spec{"f_c-", "N m", "Coulomb friction for q̇ < 0", Check::nonnegative,
                Presence::conditional, "zeros", when});
}

template <class A>
void describe(A& a, InitialState& s) {
  a.vector("task_position", s.task_position, Dim::task,
           Spec{"x(0)",
                "m",
                "initial end-effector position; q(0) by inverse kinematics",
                Check::none,
                Presence::conditional,
                {},
                "exactly one of task_position and joint_position"});
  a.choice("elbow", s.elbow, kElbows,
           Spec{"",
                "",
                "inverse-kinematics branch: sign of q2",
                Check::none,
                Presence::conditional,
                {},
                "required with task_position, must be absent with joint_position"});
  a.vector("joint_position", s.joint_position, Dim::joints,
           Spec{"q(0)",
                "rad",
                "initial joint position",
                Check::none,
                Presence::conditional,
                {},
                "exactly one of task_position and joint_position"});
  a.vector(
      "joint_velocity", s.joint_velocity, Dim::joints,
      Spec{"q̇(0)", "rad/s", "initial joint velocity", Check::none, Presence::optional, "zeros"});
}

// ---- the arm's physical description (an alternative to its base parameters) ------------------

// The writer writes what a scenario holds; the reader and the documenter visit every key.
template <class A>
inline constexpr bool kWrites = requires {
  A::kWrites;
};

template <class A>
void describe(A& a, Payload& p);
template <class A>
void describe(A& a, PhysicalArm& ph);
template <class A>
void describe(A& a, SerialDescription& d);

// An optional section held in a std::optional: the reader fills a value (the semantic step
// drops it when the section is absent), the writer writes it only when set.
template <class A, class T>
void describe_optional(A& a, std::optional<T>& v) {
  if constexpr (kWrites<A>) {
    if (v) describe(a, *v);
  } else {
    if (!v) v.emplace();
    describe(a, *v);
  }
}

template <class A>
void describe(A& a, Payload& p) {
  a.value("mass", p.mass, Spec{"m_p", "kg", "mass held at the tip", Check::nonnegative});
  a.value("inertia", p.inertia,
          Spec{"I_p", "kg m²", "its moment of inertia about the tip (0: a point mass)",
               Check::nonnegative, Presence::optional, "0"});
}

template <class A>
void describe(A& a, PhysicalArm& ph) {
  a.vector("link_lengths", ph.link_lengths, Dim::joints,
           Spec{"l", "m", "link lengths l1, l2 (= θk)", Check::positive});
  a.vector("link_masses", ph.link_masses, Dim::joints,
           Spec{"m", "kg", "link masses", Check::positive});
  a.vector("centers_of_mass", ph.centers_of_mass, Dim::joints,
           Spec{"lc",
                "m",
                "distance of link i's centre of mass from joint i, along the link",
                Check::nonnegative,
                Presence::required,
                {},
                "0 ≤ lc_i ≤ l_i (on the link)"});
  a.vector(
      "link_inertias", ph.link_inertias, Dim::joints,
      Spec{"I", "kg m²", "moment of inertia of link i about its centre of mass", Check::positive});
  a.value("gravity", ph.gravity,
          Spec{"g", "m/s²", "gravitational acceleration, along −x2", Check::nonnegative,
               Presence::optional, "9.81", "planar2r only: absent for planar2r_horizontal"});
  a.section("payload", Presence::optional, "a payload held rigidly at the tip; absent: none",
            [&] { describe_optional(a, ph.payload); });
  a.section(
      "derived", Presence::optional,
      "output only: the base parameters the physical values give (docs/model.md), written by "
      "the resolved scenario (aic-sim --print-config) for the record; a file that gives them must "
      "give exactly these values",
      [&] {
        a.vector("kinematic_parameters", ph.derived_kinematic_parameters, Dim::kinematic,
                 Spec{"θk", "m", "derived kinematic parameters [l1, l2]", Check::none,
                      Presence::optional, "derived"});
        a.vector("dynamic_parameters", ph.derived_dynamic_parameters, Dim::dynamic,
                 Spec{"θd", "N m s²/rad ×3, N m ×2", "derived dynamic parameters", Check::none,
                      Presence::optional, "derived"});
      });
}

// One row of arm.description.dh: standard DH, with link i's inertial parameters in DH frame i
// (Corke's Robotics Toolbox's RevoluteDH: a, alpha, d, offset, m, r, I, B, Tc).
template <class A>
void describe(A& a, DhLink& l) {
  a.value("name", l.name,
          Spec{"", "", "the joint's name, in messages and in the θd formulas", Check::none,
               Presence::optional, "joint<i>: joint1, joint2, … by row"});
  a.value("a", l.a, Spec{"a_i", "m", "link length: from z_{i-1} to z_i along x_i"});
  a.value("alpha", l.alpha, Spec{"α_i", "rad", "link twist: from z_{i-1} to z_i about x_i"});
  a.value("d", l.d, Spec{"d_i", "m", "link offset: from x_{i-1} to x_i along z_{i-1}"});
  a.value("offset", l.offset,
          Spec{"θ_off,i", "rad", "joint angle offset: θ_i = q_i + θ_off,i", Check::none,
               Presence::optional, "0"});
  a.value("mass", l.mass, Spec{"m_i", "kg", "mass of link i", Check::nonnegative});
  a.vector("center_of_mass", l.center_of_mass, Dim::space,
           Spec{"r_i", "m", "centre of mass of link i in DH frame i (at the link's far end)"});
  a.vector("inertia", l.inertia, Dim::inertia,
           Spec{"I_i", "kg m²",
                "inertia of link i about its centre of mass, in DH frame i's axes: [Ixx, Iyy, "
                "Izz] (a diagonal matrix) or [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] (the matrix's "
                "elements, as URDF's ixy, iyz, ixz)",
                Check::inertia});
  a.value("effort_limit", l.effort_limit,
          Spec{"T_i", "N m", "actuator torque limit: τ_i within ±T_i", Check::positive,
               Presence::optional, "absent: none",
               "arm.torque_limits is required unless every row gives one"});
  a.value("viscous", l.viscous,
          Spec{"B_i", "N m s/rad", "viscous friction coefficient", Check::nonnegative,
               Presence::optional, "0"});
  a.value("coulomb", l.coulomb,
          Spec{"T_c,i", "N m", "Coulomb friction, the same for both directions", Check::nonnegative,
               Presence::optional, "0"});
}

template <class A>
void describe(A& a, SerialDescription& d) {
  constexpr std::string_view one_chain = "exactly one of urdf and dh";
  // The writer writes the keys of the form the description has, the URDF's or the table's.
  const bool urdf_keys = !kWrites<A> || d.dh.empty();
  if (urdf_keys) {
    a.value("urdf", d.urdf,
            Spec{"",
                 "",
                 "the URDF file of the chain, relative to the scenario file's folder",
                 Check::none,
                 Presence::conditional,
                 {},
                 one_chain});
    a.value("tip", d.tip,
            Spec{"", "", "the link the tip is on (the last moving link or a link fixed to it)",
                 Check::none, Presence::optional, "the end of the chain", "only with urdf"});
    a.value("split_axes", d.split_axes,
            Spec{"", "",
                 "one kinematic parameter per nonzero component of a joint's origin instead of one "
                 "per joint",
                 Check::none, Presence::optional, "false", "only with urdf"});
  }
  a.table(
      "dh", d.dh,
      Spec{"",
           "",
           "the chain as a standard (distal) Denavit–Hartenberg table, one map per revolute "
           "joint from the base (docs/arms.md)",
           Check::none,
           Presence::conditional,
           {},
           one_chain},
      "Row k of the DH table (0-based, as messages give it), joint i = k + 1: the pose of DH frame "
      "i in frame i − 1, A_i = Rot(z, q_i + θ_off,i) · Trans(z, d_i) · Trans(x, a_i) · "
      "Rot(x, α_i), and link i's inertial parameters in DH frame i, as Corke's Robotics "
      "Toolbox gives them",
      [&](DhLink& row) { describe(a, row); });
  if (!kWrites<A> || !d.dh.empty()) {
    a.section("dh_tip", Presence::optional,
              "the tip of a DH table: the point d z_n + a x_n of its last frame n (the next row's "
              "d and a); absent: the origin of frame n; rule: only with dh",
              [&] {
                a.value("d", d.dh_tip.d,
                        Spec{"d_tip", "m", "along z_n", Check::none, Presence::optional, "0"});
                a.value("a", d.dh_tip.a,
                        Spec{"a_tip", "m", "along x_n", Check::none, Presence::optional, "0"});
              });
  }
  a.vector("gravity", d.gravity, Dim::space,
           Spec{"g", "m/s²",
                "gravitational acceleration in the chain's base frame (the URDF's, or DH frame 0)",
                Check::none, Presence::optional, "[0, 0, -9.81]"});
  a.section(
      "derived", Presence::optional,
      "output only: the base parameters the chain gives (docs/arm_derivation.md), written with "
      "their definitions by the resolved scenario (aic-sim --print-config) for the record; a "
      "file that gives them must give exactly these values",
      [&] {
        a.vector("kinematic_parameters", d.derived_kinematic_parameters, Dim::kinematic,
                 Spec{"θk", "m", "derived kinematic parameters, the chain's lengths", Check::none,
                      Presence::optional, "derived"},
                 d.kinematic_parameter_definitions);
        a.vector("dynamic_parameters", d.derived_dynamic_parameters, Dim::dynamic,
                 Spec{"θd", "N m s²/rad, N m", "derived dynamic parameters", Check::none,
                      Presence::optional, "derived"},
                 d.dynamic_parameter_definitions);
      });
}

template <class A>
void describe(A& a, Arm& arm) {
  a.choice("model", arm.model, kArmModels,
           Spec{"", "", "arm model; fixes the lengths n, m, r, p of the lists", Check::none,
                Presence::optional, "planar2r"});
  a.section("description", Presence::conditional,
            "the arm's chain, a URDF file or a DH table, for arm.model serial; it fixes n, m, r, "
            "p; rule: required "
            "for arm.model serial, not allowed otherwise",
            [&] { describe_optional(a, arm.description); });
  // The list lengths of a serial arm follow from its description, read just above.
  a.resolve_lengths(arm);
  constexpr std::string_view one_form =
      "exactly one form: kinematic_parameters with dynamic_parameters, or physical (or, for "
      "arm.model serial, neither: they are derived from arm.description)";
  // A physical or serial arm's resolved scenario records its base parameters under derived.
  if (!(kWrites<A> && (arm.physical || arm.description))) {
    a.vector("kinematic_parameters", arm.kinematic_parameters, Dim::kinematic,
             Spec{"θk",
                  "m",
                  "true kinematic parameters (link lengths l1, l2)",
                  Check::positive,
                  Presence::conditional,
                  {},
                  one_form});
    a.vector("dynamic_parameters", arm.dynamic_parameters, Dim::dynamic,
             Spec{"θd",
                  "N m s²/rad ×3, N m ×2",
                  "true dynamic parameters (Table 1)",
                  Check::none,
                  Presence::conditional,
                  {},
                  "exactly one form: kinematic_parameters with dynamic_parameters, or physical; "
                  "M(q; θd) positive definite for every q (θd3 > 0, θd1 θd3 − θd3² − θd2² > 0)"});
  }
  a.section("physical", Presence::optional,
            "the arm's physical description, from which θk and θd are derived (docs/model.md); "
            "rule: given instead of arm.kinematic_parameters and arm.dynamic_parameters, never "
            "with them",
            [&] { describe_optional(a, arm.physical); });
  a.section("friction", Presence::optional,
            "plant friction; absent: disabled (arm.model serial: the URDF's <dynamics> damping "
            "and friction, or the DH rows' viscous and coulomb, when it gives any)",
            [&] { describe(a, arm.friction); });
  a.vector("torque_limits", arm.torque_limits, Dim::joints,
           Spec{"T",
                "N m",
                "actuator torque limits",
                Check::positive,
                Presence::conditional,
                {},
                "required, except for arm.model serial when the URDF gives every joint's "
                "<limit effort> or the DH table every row's effort_limit"});
  a.value("saturate_torque", arm.saturate_torque, Spec{"", "", "clip τ to ±T before the plant"});
  a.section("initial", Presence::required, "initial state of the arm",
            [&] { describe(a, arm.initial); });
}

inline constexpr std::string_view kLawDoc = "contact law";

template <class A>
void describe(A&, environment::FreeSpace&) {}

template <class A, int M>
void describe(A& a, environment::Sphere<M>& r) {
  constexpr bool planar = M == 2;
  a.vector("center", r.center, Spec{"x_o", "m", planar ? "ring center" : "sphere center"});
  a.value("radius", r.radius,
          Spec{"ρ_e", "m", planar ? "radius of the ring surface" : "radius of the sphere",
               Check::positive});
  a.value("stiffness", r.stiffness, Spec{"k_e", "N/m", "surface stiffness", Check::positive});
  a.value("damping", r.damping,
          Spec{"b_e", "N s/m", "surface damping", Check::nonnegative, Presence::optional, "0"});
  a.choice("law", r.law, kContactLaws, Spec{"", "", kLawDoc});
  a.choice("free_side", r.free_side, kFreeSides,
           Spec{"", "", "which side of the surface is free space", Check::none, Presence::optional,
                "inside"});
}

template <class A, int M>
void describe(A& a, environment::HalfSpace<M>& w) {
  a.vector("point", w.point,
           Spec{"", "m", M == 2 ? "a point on the wall surface" : "a point on the plane"});
  a.vector("normal", w.normal,
           Spec{"n", "", "normal pointing from free space into the surface; normalised on loading",
                Check::nonzero_vector});
  a.value("stiffness", w.stiffness, Spec{"k_e", "N/m", "surface stiffness", Check::positive});
  a.value("damping", w.damping,
          Spec{"b_e", "N s/m", "surface damping", Check::nonnegative, Presence::optional, "0"});
  a.choice("law", w.law, kContactLaws, Spec{"", "", kLawDoc});
}

template <class A>
void describe(A& a, path::Lissajous& p) {
  a.vector("center", p.center, Spec{"x_o", "m", "center of the curve"});
  a.value("amplitude", p.amplitude, Spec{"ρ", "m", "amplitude", Check::positive});
  a.vector("frequencies", p.frequencies,
           Spec{"ω", "rad/s", "frequencies [ω_a, ω_b] of the two coordinates", Check::positive});
}

template <class A>
void describe(A& a, path::Circle& p) {
  a.vector("center", p.center, Spec{"x_o", "m", "center of the circle"});
  a.value("radius", p.radius, Spec{"ρ", "m", "radius", Check::positive});
  a.value("angular_velocity", p.angular_velocity,
          Spec{"ω", "rad/s", "angular velocity (sign: direction)", Check::nonzero});
  a.value("start_angle", p.start_angle,
          Spec{"φ_0", "rad",
               "polar angle of x_d(0) - x_o, counterclockwise from the x1 axis (0: eq. (41) as "
               "printed, x_d(0) = x_o + [ρ, 0]; -π/2: the bottom of the circle)",
               Check::none, Presence::optional, "0"});
}

template <class A, int M>
void describe(A& a, path::BasicSetPoint<M>& p) {
  a.vector("position", p.position, Spec{"x_d", "m", "desired position"});
}

template <class A>
void describe(A& a, path::Lissajous3& p) {
  a.vector("center", p.center, Spec{"x_o", "m", "center of the curve"});
  a.vector("amplitudes", p.amplitudes,
           Spec{"a", "m", "amplitude of each coordinate", Check::nonnegative});
  a.vector("frequencies", p.frequencies,
           Spec{"ω", "rad/s", "frequency of each coordinate", Check::nonnegative});
  a.vector(
      "phases", p.phases,
      Spec{"ψ", "rad", "phase of each coordinate", Check::none, Presence::optional, "[0, 0, 0]"});
}

template <class A>
void describe(A& a, path::Circle3& p) {
  a.vector("center", p.center, Spec{"x_o", "m", "center of the circle"});
  a.vector("axis_u", p.axis_u,
           Spec{"u",
                "",
                "direction of φ = 0 in the circle's plane; normalised on loading",
                Check::nonzero_vector,
                Presence::required,
                {},
                "axis_u and axis_v orthogonal (|uᵀv| ≤ 1e-9 |u| |v|)"});
  a.vector("axis_v", p.axis_v,
           Spec{"v",
                "",
                "direction of φ = π/2 in the circle's plane; normalised on loading",
                Check::nonzero_vector,
                Presence::required,
                {},
                "axis_u and axis_v orthogonal (|uᵀv| ≤ 1e-9 |u| |v|)"});
  a.value("radius", p.radius, Spec{"ρ", "m", "radius", Check::positive});
  a.value("angular_velocity", p.angular_velocity,
          Spec{"ω", "rad/s", "angular velocity (ω > 0: from v towards u, clockwise about u × v)",
               Check::nonzero});
  a.value("start_angle", p.start_angle,
          Spec{"φ_0", "rad", "angle of x_d(0) - x_o from u towards v", Check::none,
               Presence::optional, "0"});
}

template <class A, int M>
void describe(A& a, path::BasicLine<M>& p) {
  a.vector("start", p.start, Spec{"", "m", "x_d(t) for t ≤ 0"});
  a.vector("end", p.end, Spec{"", "m", "x_d(t) for t ≥ duration"});
  a.value("duration", p.duration,
          Spec{"T", "s", "time from start to end (minimum jerk: 10τ³ − 15τ⁴ + 6τ⁵, τ = t/T)",
               Check::positive});
}

template <class A>
void describe(A& a, Impedance& i) {
  a.vector("inertia", i.inertia, Dim::task,
           Spec{"M_d", "kg", "desired inertia (diagonal)", Check::positive});
  constexpr std::string_view rule =
      "required unless environment.type is free; damping and stiffness go together; "
      "condition (12): b_d,i ≥ sqrt(4 k_d,i m_d,i)";
  a.vector("damping", i.damping, Dim::task,
           Spec{"B_d",
                "N s/m",
                "desired damping (diagonal)",
                Check::positive,
                Presence::conditional,
                {},
                rule});
  a.vector("stiffness", i.stiffness, Dim::task,
           Spec{"K_d",
                "N/m",
                "desired stiffness (diagonal)",
                Check::positive,
                Presence::conditional,
                {},
                rule});
}

template <class A>
void describe(A& a, Adaptation& ad) {
  a.vector(
      "dynamic_gain", ad.dynamic_gain, Dim::dynamic,
      Spec{"Γ_d", "", "adaptation gain of θ̂d, eq. (17) (diagonal; 0 freezes)", Check::nonnegative});
  a.vector(
      "kinematic_gain", ad.kinematic_gain, Dim::kinematic,
      Spec{"Γ_k", "", "adaptation gain of θ̂k, eq. (18) (diagonal; 0 freezes)", Check::nonnegative});
  a.vector("kinematic_filter_weight", ad.kinematic_filter_weight, Dim::task,
           Spec{"Λ_k", "", "weight of the filtered kinematic error, eq. (18) (diagonal)",
                Check::nonnegative});
}

template <class A>
void describe(A& a, InitialEstimates& e) {
  a.vector("kinematic", e.kinematic, Dim::kinematic,
           Spec{"θ̂k(0)", "m", "initial kinematic estimate", Check::positive});
  a.vector("dynamic", e.dynamic, Dim::dynamic,
           Spec{"θ̂d(0)",
                "",
                "initial dynamic estimate",
                Check::none,
                Presence::required,
                {},
                "M(q; θ̂d(0)) positive definite for every q (θd3 > 0, θd1 θd3 − θd3² − θd2² > 0)"});
}

template <class A>
void describe(A& a, RobustAdaptation& ra) {
  constexpr std::string_view dynamic_rule =
      "dynamic_lower_bound and dynamic_upper_bound go together; lower ≤ upper; "
      "initial_estimates.dynamic within them";
  a.vector("dynamic_lower_bound", ra.dynamic_lower_bound, Dim::dynamic,
           Spec{"l_d", "", "lower bounds of θ̂d: projection of (17) onto [l_d, u_d]", Check::none,
                Presence::optional, "absent: no projection of θ̂d", dynamic_rule});
  a.vector("dynamic_upper_bound", ra.dynamic_upper_bound, Dim::dynamic,
           Spec{"u_d", "", "upper bounds of θ̂d", Check::none, Presence::optional,
                "absent: no projection of θ̂d", dynamic_rule});
  constexpr std::string_view kinematic_rule =
      "kinematic_lower_bound and kinematic_upper_bound go together; lower ≤ upper; "
      "initial_estimates.kinematic within them";
  a.vector("kinematic_lower_bound", ra.kinematic_lower_bound, Dim::kinematic,
           Spec{"l_k", "m", "lower bounds of θ̂k: projection of (18) onto [l_k, u_k]", Check::none,
                Presence::optional, "absent: no projection of θ̂k", kinematic_rule});
  a.vector("kinematic_upper_bound", ra.kinematic_upper_bound, Dim::kinematic,
           Spec{"u_k", "m", "upper bounds of θ̂k", Check::none, Presence::optional,
                "absent: no projection of θ̂k", kinematic_rule});
  a.value("dynamic_leakage", ra.dynamic_leakage,
          Spec{"σ_d", "", "σ-modification of (17): θ̂̇d = Γ_d [Φ_dᵀ M_d (ξ̃ + ζ̂) − σ_d (θ̂d − θ̂d(0))]",
               Check::nonnegative, Presence::optional, "0 (off)"});
  a.value("kinematic_leakage", ra.kinematic_leakage,
          Spec{"σ_k", "", "σ-modification of (18): the term −σ_k Γ_k (θ̂k − θ̂k(0)) is added",
               Check::nonnegative, Presence::optional, "0 (off)"});
  a.value("dead_zone", ra.dead_zone,
          Spec{"d_0", "m",
               "dead zone: the terms of (17), (18) driven by ξ̃ + ζ̂ are off while ‖ξ̃ + ζ̂‖ ≤ d_0",
               Check::nonnegative, Presence::optional, "0 (off)"});
}

template <class A>
void describe(A& a, Controller& c) {
  a.choice("potential", c.potential, kPotentials, Spec{"U_P", "", "potential of the P term"});
  a.vector("proportional_gain", c.proportional_gain, Dim::task,
           Spec{"K_P", "N/m", "proportional gain (diagonal)", Check::positive});
  a.vector("derivative_gain", c.derivative_gain, Dim::task,
           Spec{"K_D",
                "N s/m",
                "derivative gain (diagonal)",
                Check::positive,
                Presence::required,
                {},
                "condition (20): min K_D > max M_d"});
  a.section("impedance", Presence::required, "desired impedance F(s)",
            [&] { describe(a, c.impedance); });
  a.section("adaptation", Presence::required, "adaptation laws (17), (18)",
            [&] { describe(a, c.adaptation); });
  a.value("kinematic_filter_cutoff", c.kinematic_filter_cutoff,
          Spec{"λ", "rad/s", "cutoff of the filters z and W_k, eq. (5)", Check::positive});
  a.choice("acceleration_source", c.acceleration_source, kAccelerationSources,
           Spec{"α", "", "the joint acceleration used by the controller"});
  a.value("acceleration_filter_time_constant", c.acceleration_filter_time_constant,
          Spec{"λ_a",
               "s",
               "time constant of the acceleration filter",
               Check::positive,
               Presence::conditional,
               {},
               "required when acceleration_source is filtered, absent when exact"});
  a.choice("jacobian_rate", c.jacobian_rate, kJacobianRates,
           Spec{"Ĵ̇ q̇", "", "how Ĵ is differentiated in the term Ĵ̇ q̇ of eq. (16)", Check::none,
                Presence::optional, "held"});
  a.section("initial_estimates", Presence::required, "initial parameter estimates",
            [&] { describe(a, c.initial_estimates); });
  a.value("sample_period", c.sample_period,
          Spec{"T_s", "s",
               "sample period of the digital controller: its law is evaluated on the samples at "
               "t_k = k T_s, its states advance once a sample, its torque is held in between",
               Check::positive, Presence::optional, "absent: the continuous controller",
               "a whole multiple of simulation.time_step, ≤ simulation.duration; needs "
               "acceleration_source filtered"});
  a.value("sample_delay", c.sample_delay,
          Spec{"d", "samples",
               "computation delay: the torque computed at t_k is applied from t_{k+d} (integer)",
               Check::nonnegative, Presence::optional, "0",
               "only with sample_period; fewer than the run's samples and ≤ 1000000"});
  a.choice(
      "kinematic_discretization", c.kinematic_discretization, kKinematicDiscretizations,
      Spec{"z, W_k", "",
           "how the sampled controller updates the filters of z and W_k, eq. (5), once a "
           "sample (docs/digital-controller.md)",
           Check::none, Presence::optional, "consistent",
           "only with sample_period; euler needs kinematic_filter_cutoff × sample_period < 2"});
  a.value("tanh_scale", c.tanh_scale,
          Spec{"s", "m",
               "scale of the Tanh(P)D potential: ∇U_P = K_P s tanh(ξ̃/s), "
               "U_P = Σ K_P,i s² ln cosh(ξ̃_i/s)",
               Check::positive, Presence::optional, "1 (the form as printed)",
               "only with potential tanh_pd"});
  a.section("robust_adaptation", Presence::optional,
            "robust modifications of the adaptation laws (17), (18) (docs/robust-adaptation.md); "
            "absent: the paper's laws",
            [&] { describe(a, c.robust_adaptation); });
}

template <class A>
void describe(A& a, Sensors& sn) {
  a.value("encoder_counts", sn.encoder_counts,
          Spec{"", "counts/rev",
               "joint encoder resolution: q is read as 2π/counts · round(q counts/2π) (integer)",
               Check::at_least_one, Presence::optional, "absent: exact q"});
  a.choice("joint_velocity", sn.joint_velocity, kVelocitySensors,
           Spec{"", "", "how q̇ is measured", Check::none, Presence::optional, "measured"});
  a.value("velocity_noise", sn.velocity_noise,
          Spec{"σ_q̇", "rad/s", "standard deviation of the velocity sensor's Gaussian noise",
               Check::nonnegative, Presence::optional, "0", "only with joint_velocity measured"});
  a.vector("force_noise", sn.force_noise, Dim::task,
           Spec{"σ_f", "N", "standard deviation of the force sensor's Gaussian noise, per axis",
                Check::nonnegative, Presence::optional, "zeros"});
  a.vector("force_bias", sn.force_bias, Dim::task,
           Spec{"", "N", "constant bias of the force sensor, per axis", Check::none,
                Presence::optional, "zeros"});
  a.value("force_resolution", sn.force_resolution,
          Spec{"", "N", "quantum of the force reading (rounded to the nearest)", Check::positive,
               Presence::optional, "absent: no quantization"});
  a.value("seed", sn.seed,
          Spec{"", "",
               "seed of the noise generator (std::mt19937_64, Box-Muller normals): the same seed "
               "gives the same run bit for bit (integer)",
               Check::nonnegative, Presence::optional, "1"});
}

template <class A>
void describe(A& a, MujocoContact& c) {
  constexpr std::string_view surface = "used only with an environment that has a surface";
  a.vector("solref", c.solref, Dim::solref,
           Spec{"", "s, 1 (or 1/s², 1/s when negative)",
                "MuJoCo's solref of the contact: [timeconst, dampratio], or [−k, −b] of the "
                "reference acceleration −b v − k r (docs/mujoco.md, \"Contact\")",
                Check::none, Presence::optional,
                "the spring of environment.stiffness and environment.damping (docs/mujoco.md)",
                surface});
  a.vector("solimp", c.solimp, Dim::solimp,
           Spec{"", "1, 1, m, 1, 1",
                "MuJoCo's solimp of the contact: [d0, dwidth, width, midpoint, power], the "
                "impedance d from d0 to dwidth over the penetration width",
                Check::none, Presence::optional, "[0.05, 0.05, 0.001, 0.5, 2]",
                "d0 = dwidth when solref is absent"});
  a.value("friction", c.friction,
          Spec{"μ", "", "sliding friction coefficient of the contact; 0: frictionless (condim 1)",
               Check::nonnegative, Presence::optional, "0", surface});
  a.value("ring_segments", c.ring_segments,
          Spec{"", "", "capsules of the polygon that makes a ring in MuJoCo (integer)",
               Check::at_least_one, Presence::optional, "180", "at least 8"});
  a.value(
      "ring_thickness", c.ring_thickness,
      Spec{"", "m", "radius of a ring's capsules", Check::positive, Presence::optional, "0.01"});
}

template <class A>
void describe(A& a, PlantSettings& p) {
  constexpr std::string_view with_mujoco = "only with type mujoco";
  // The closed-form plant's section is written as absent: the keys below belong to MuJoCo's.
  if constexpr (kWrites<A>) {
    if (p.type == PlantType::closed_form) return;
  }
  a.choice("type", p.type, kPlantTypes,
           Spec{"", "", "the plant's physics", Check::none, Presence::optional, "closed_form"});
  a.value("model", p.model,
          Spec{"",
               "",
               "the arm's MJCF file, relative to the scenario file's folder (docs/mujoco.md says "
               "what it must have)",
               Check::none,
               Presence::conditional,
               {},
               "required with type mujoco, not allowed otherwise"});
  a.value("tip", p.tip,
          Spec{"", "",
               "the name of the tip's site in the model (x is its position), and of the tip's "
               "sphere geom that touches the environment",
               Check::none, Presence::optional, "tip", with_mujoco});
  a.section("contact", Presence::optional,
            "MuJoCo's contact of the tip with the environment (only with type mujoco); absent: "
            "the environment's spring, frictionless",
            [&] { describe(a, p.contact); });
}

template <class A>
void describe(A& a, Simulation& s) {
  a.value("duration", s.duration, Spec{"", "s", "simulated time", Check::positive});
  a.value("time_step", s.time_step,
          Spec{"h",
               "s",
               "fixed RK4 step",
               Check::positive,
               Presence::required,
               {},
               "time_step ≤ duration; at most 2^53 steps (duration / time_step)"});
}

template <class A>
void describe(A& a, Output& o) {
  a.value("decimation", o.decimation,
          Spec{"", "", "log every decimation-th step (integer)", Check::at_least_one,
               Presence::optional, "10"});
  a.value("compression", o.compression,
          Spec{"", "", "deflate level of the trace datasets, 0: none, the fastest (integer)",
               Check::level_0_9, Presence::optional, "0"});
  a.choice("content", o.content, kOutputContents,
           Spec{"", "", "what the trace file holds", Check::none, Presence::optional, "traces"});
}

template <class A>
void describe(A& a, Verdict& v) {
  a.value("max_rms_tracking_error_last_quarter", v.max_rms_tracking_error_last_quarter,
          Spec{"x̃", "m",
               "pass when RMS ‖x_d − x‖ over the last quarter of the run "
               "(/summary/rms_tracking_error_last_quarter) is at most this",
               Check::nonnegative, Presence::optional, "absent: not judged"});
  a.value("max_rms_impedance_error_last_quarter", v.max_rms_impedance_error_last_quarter,
          Spec{"ξ̃", "m",
               "pass when RMS ‖ξ̃‖ over the last quarter of the run "
               "(/summary/rms_impedance_error_last_quarter) is at most this",
               Check::nonnegative, Presence::optional, "absent: not judged"});
  a.value("max_saturation_fraction", v.max_saturation_fraction,
          Spec{"", "",
               "pass when the fraction of the run's time with a torque saturated "
               "(/summary/saturation_fraction) is at most this",
               Check::fraction, Presence::optional, "absent: not judged"});
  a.value("min_contact_fraction", v.min_contact_fraction,
          Spec{"", "",
               "pass when the fraction of the run's time in contact (/summary/contact_fraction) "
               "is at least this",
               Check::fraction, Presence::optional, "absent: not judged",
               "not allowed with environment.type free"});
}

template <class A>
void describe(A& a, Scenario& s) {
  a.section("arm", Presence::required, "the robot arm", [&] { describe(a, s.arm); });
  a.section("plant", Presence::optional,
            "the plant's physics (docs/mujoco.md); absent: the closed form",
            [&] { describe(a, s.plant); });
  a.section("environment", Presence::required, "what the end effector touches", [&] {
    a.variant("type", s.environment, kEnvironments, Spec{"", "", "kind of environment"},
              [&](auto& alternative) { describe(a, alternative); });
  });
  a.section("path", Presence::required, "desired path x_d(t)", [&] {
    a.variant("type", s.path, kPaths, Spec{"", "", "kind of path"},
              [&](auto& alternative) { describe(a, alternative); });
  });
  a.section("controller", Presence::required, "adaptive impedance controller, eq. (16)",
            [&] { describe(a, s.controller); });
  a.section("sensors", Presence::optional,
            "what the sampled controller measures; absent: ideal sensors (rule: only with "
            "controller.sample_period)",
            [&] { describe(a, s.sensors); });
  a.section("simulation", Presence::required, "integration", [&] { describe(a, s.simulation); });
  a.section("output", Presence::optional, "trace file settings; absent: defaults",
            [&] { describe(a, s.output); });
  a.section("verdict", Presence::optional,
            "criteria the run passes or fails, judged on its /summary metrics "
            "(docs/hdf5-format.md); a run passes when it completed and meets every criterion "
            "given; absent (or empty): no criteria, the run has no verdict",
            [&] { describe(a, s.verdict); });
}

}  // namespace aic::io::schema
