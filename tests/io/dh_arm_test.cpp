// A serial arm given as a DH table in the scenario (arm.description.dh): the same θk, θd, torque
// limits and friction as the paper's URDF, every refusal at its row and field, the exclusive
// forms (a URDF or a DH table), and the round trip through to_yaml.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "aic/io/scenario.hpp"
#include "scenario_text.hpp"

namespace aic::io {
namespace {

const std::string kSource = std::string(AIC_SOURCE_DIR) + "/";

// The free-space scenario of serial_arm_test.cpp with the paper's arm as a DH table: frame i at
// the far end of link i, x_i along it; offset -π/2 hangs q = 0 down along -y as the URDF does.
const std::vector<std::string> kDh = {
    "arm:",                                                       // 1
    "  model: serial",                                            // 2
    "  description:",                                             // 3
    "    dh:",                                                    // 4
    "      - name: shoulder",                                     // 5
    "        a: 0.45",                                            // 6
    "        alpha: 0.0",                                         // 7
    "        d: 0.0",                                             // 8
    "        offset: -1.5707963267948966",                        // 9
    "        mass: 23.902",                                       // 10
    "        center_of_mass: [-0.359, 0.0, 0.0]",                 // 11
    "        inertia: [0.0, 1.266, 1.266]",                       // 12
    "        effort_limit: 150.0",                                // 13
    "        viscous: 2.288",                                     // 14
    "        coulomb: 7.6095",                                    // 15
    "      - name: elbow",                                        // 16
    "        a: 0.45",                                            // 17
    "        alpha: 0.0",                                         // 18
    "        d: 0.0",                                             // 19
    "        mass: 3.880",                                        // 20
    "        center_of_mass: [-0.402, 0.0, 0.0]",                 // 21
    "        inertia: [0.0, 0.093, 0.093]",                       // 22
    "        effort_limit: 15.0",                                 // 23
    "        viscous: 0.175",                                     // 24
    "        coulomb: 1.734",                                     // 25
    "    gravity: [0.0, -9.81, 0.0]",                             // 26
    "  saturate_torque: true",                                    // 27
    "  initial:",                                                 // 28
    "    task_position: [0.45, -0.45]",                           // 29
    "    elbow: positive",                                        // 30
    "environment:",                                               // 31
    "  type: free",                                               // 32
    "path:",                                                      // 33
    "  type: setpoint",                                           // 34
    "  position: [0.45, -0.45]",                                  // 35
    "controller:",                                                // 36
    "  potential: pd",                                            // 37
    "  proportional_gain: [15000.0, 15000.0]",                    // 38
    "  derivative_gain: [2000.0, 2000.0]",                        // 39
    "  impedance:",                                               // 40
    "    inertia: [2.0, 2.0]",                                    // 41
    "  adaptation:",                                              // 42
    "    dynamic_gain: [2000.0, 0.007, 0.8, 200.0, 1.5]",         // 43
    "    kinematic_gain: [1.2, 1.2]",                             // 44
    "    kinematic_filter_weight: [50.0, 50.0]",                  // 45
    "  kinematic_filter_cutoff: 10.0",                            // 46
    "  acceleration_source: filtered",                            // 47
    "  acceleration_filter_time_constant: 0.016666666666666666",  // 48
    "  initial_estimates:",                                       // 49
    "    kinematic: [0.5, 0.6]",                                  // 50
    "    dynamic: [2.0, 0.15, 0.15, 30.0, 1.0]",                  // 51
    "simulation:",                                                // 52
    "  duration: 1.0",                                            // 53
    "  time_step: 1.0e-4",                                        // 54
};

using Text = scenario_text::Text<kDh>;
using scenario_text::problems_of;

// The same scenario with the URDF instead of the table (lines 4 to 25).
Text urdf_text() {
  Text t;
  for (int line = 25; line >= 5; --line) t.remove(static_cast<std::size_t>(line));
  return t.replace(4, "    urdf: " + kSource + "configs/arms/paper_2r.urdf");
}

// θk and θd of the table are the URDF's to rounding: the two chains place the same lengths, centres
// of mass and inertias by different operations (the table's frame 1 turned by -π/2, whose cosine
// is 6e-17, and lc = l + r, 0.45 - 0.359). Measured: θk equal, θd within 4e-16 relative.
constexpr double kRelative = 1e-14;

void expect_same_parameters(const Scenario& dh, const Scenario& urdf) {
  ASSERT_EQ(dh.arm.kinematic_parameters.size(), urdf.arm.kinematic_parameters.size());
  for (std::size_t i = 0; i < dh.arm.kinematic_parameters.size(); ++i)
    EXPECT_NEAR(dh.arm.kinematic_parameters[i], urdf.arm.kinematic_parameters[i],
                kRelative * std::abs(urdf.arm.kinematic_parameters[i]))
        << "θk" << i + 1;
  ASSERT_EQ(dh.arm.dynamic_parameters.size(), urdf.arm.dynamic_parameters.size());
  for (std::size_t i = 0; i < dh.arm.dynamic_parameters.size(); ++i)
    EXPECT_NEAR(dh.arm.dynamic_parameters[i], urdf.arm.dynamic_parameters[i],
                kRelative * std::abs(urdf.arm.dynamic_parameters[i]))
        << "θd" << i + 1;
}

TEST(DhArm, ThePaperArmAsATableGivesTheUrdfsThetaLimitsAndFriction) {
  const Scenario s = parse_scenario(Text{}.str(), "s.yaml");
  const Scenario u = parse_scenario(urdf_text().str(), "s.yaml");
  ASSERT_TRUE(s.arm.description && s.arm.description->chain);
  const SerialDescription& d = *s.arm.description;
  EXPECT_TRUE(d.urdf.empty());
  ASSERT_EQ(d.dh.size(), 2u);
  expect_same_parameters(s, u);
  EXPECT_EQ(d.derived_kinematic_parameters, s.arm.kinematic_parameters);
  EXPECT_EQ(d.derived_dynamic_parameters, s.arm.dynamic_parameters);
  // The joints carry the rows' names and are cited at their rows.
  ASSERT_EQ(d.chain->joints.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(d.chain->joints[i].name, u.arm.description->chain->joints[i].name);
    EXPECT_EQ(d.chain->joints[i].where, "arm.description.dh[" + std::to_string(i) + "]");
  }
  // θk are the rows' a (the URDF's are named after its joint and tip); θd's formulas follow.
  EXPECT_EQ(d.kinematic_parameter_definitions,
            (std::vector<std::string>{"θk1 = a1 (m)", "θk2 = a2 (m)"}));
  EXPECT_EQ(d.dynamic_parameter_definitions.size(),
            u.arm.description->dynamic_parameter_definitions.size());
  EXPECT_EQ(d.dynamic_parameter_definitions[2], "θd3 = J2zz (N m s²/rad)");
  // Not given in the scenario: the rows' effort_limit, viscous and coulomb, as the URDF's.
  EXPECT_EQ(s.arm.torque_limits, (std::vector<double>{150.0, 15.0}));
  EXPECT_EQ(s.arm.torque_limits, u.arm.torque_limits);
  EXPECT_EQ(s.arm.friction, u.arm.friction);
  EXPECT_TRUE(s.arm.friction.enabled);
}

// A shipped table config and its URDF config: the same θk and θd to rounding, and everything but
// the arm's description and its parameters the same.
void expect_table_config_is_urdf_config(const std::string& table, const std::string& urdf_file) {
  const Scenario dh = load_scenario(kSource + table);
  const Scenario urdf = load_scenario(kSource + urdf_file);
  expect_same_parameters(dh, urdf);
  Scenario same = dh;
  same.arm.description = urdf.arm.description;
  same.arm.kinematic_parameters = urdf.arm.kinematic_parameters;
  same.arm.dynamic_parameters = urdf.arm.dynamic_parameters;
  EXPECT_EQ(same, urdf);
}

TEST(DhArm, TheShippedTableConfigIsTheUrdfConfigToRounding) {
  expect_table_config_is_urdf_config("configs/serial/test1_paper_arm_dh.yaml",
                                     "configs/serial/test1_paper_arm_urdf.yaml");
}

// The PUMA 560's first three joints as the toolbox's DH table, the wrist lumped into row 3
// (configs/puma/test1_free_space_dh.yaml): a chain of 3 joints from a table, with 6 inertia
// elements, gives the URDF's four lengths and 17 θd. Measured: θk equal, θd within 3e-16 relative.
TEST(DhArm, ThePumaAsATableIsItsUrdfToRounding) {
  EXPECT_EQ(load_scenario(kSource + "configs/puma/test1_free_space_dh.yaml")
                .arm.dynamic_parameters.size(),
            17u);
  expect_table_config_is_urdf_config("configs/puma/test1_free_space_dh.yaml",
                                     "configs/puma/test1_free_space.yaml");
}

TEST(DhArm, SixInertiaElementsAreTheMatrixThreeItsDiagonal) {
  const Scenario three = parse_scenario(Text{}.str(), "s.yaml");
  const Scenario six = parse_scenario(
      Text{}.replace(22, "        inertia: [0.0, 0.093, 0.093, 0.0, 0.0, 0.0]").str(), "s.yaml");
  EXPECT_EQ(six.arm.dynamic_parameters, three.arm.dynamic_parameters);
  EXPECT_EQ(six.arm.description->dh[1].inertia.size(), 6u);
  // Products of inertia about x and y do not enter this planar chain's θd; Izz does.
  const Scenario products = parse_scenario(
      Text{}.replace(22, "        inertia: [0.05, 0.093, 0.093, 0.01, 0.02, 0.03]").str(),
      "s.yaml");
  EXPECT_EQ(products.arm.dynamic_parameters, three.arm.dynamic_parameters);
  const Scenario izz =
      parse_scenario(Text{}.replace(22, "        inertia: [0.0, 0.093, 0.094]").str(), "s.yaml");
  EXPECT_NEAR(izz.arm.dynamic_parameters[2] - three.arm.dynamic_parameters[2], 0.001, 1e-15);
}

TEST(DhArm, TheTipsLengthsAreKinematicParameters) {
  // Link 2 shortened to 0.25 m and the tip 0.2 m further along x_2: three lengths.
  const Scenario s = parse_scenario(Text{}
                                        .replace(17, "        a: 0.25")
                                        .insert_after(25, "    dh_tip:")
                                        .insert_after(26, "      a: 0.2")
                                        .str(),
                                    "s.yaml",
                                    {"controller.adaptation.kinematic_gain=[1.2, 1.2, 1.2]",
                                     "controller.initial_estimates.kinematic=[0.5, 0.3, 0.2]"});
  EXPECT_EQ(s.arm.kinematic_parameters, (std::vector<double>{0.45, 0.25, 0.2}));
  EXPECT_EQ(s.arm.description->kinematic_parameter_definitions,
            (std::vector<std::string>{"θk1 = a1 (m)", "θk2 = a2 (m)", "θk3 = a3 (m)"}));
  EXPECT_EQ(s.arm.description->dh_tip, (DhTip{0.0, 0.2}));
}

TEST(DhArm, AMissingFieldIsReportedAtItsRow) {
  EXPECT_EQ(problems_of(Text{}.remove(10)),
            (std::vector<std::string>{"s.yaml:5:9: arm.description.dh[0].mass: missing required "
                                      "key"}));
  EXPECT_EQ(problems_of(Text{}.remove(21)),
            (std::vector<std::string>{"s.yaml:16:9: arm.description.dh[1].center_of_mass: "
                                      "missing required key"}));
  // Optional fields take their defaults: offset 0, no name, no friction.
  const Scenario s = parse_scenario(
      Text{}.remove(25).remove(24).remove(17).replace(16, "      - a: 0.45").str(), "s.yaml");
  EXPECT_EQ(s.arm.description->dh[1].name, std::nullopt);
  EXPECT_EQ(s.arm.description->chain->joints[1].name, "joint2");
  EXPECT_EQ(s.arm.description->dh[1].offset, 0.0);
  EXPECT_EQ(s.arm.friction.viscous, (std::vector<double>{2.288, 0.0}));
  // Without a row's effort_limit the scenario must give arm.torque_limits.
  EXPECT_EQ(problems_of(Text{}.remove(23)),
            (std::vector<std::string>{"s.yaml:1:1: arm.torque_limits: missing required key (the "
                                      "DH table gives no effort_limit for elbow "
                                      "(arm.description.dh[1]))"}));
  EXPECT_TRUE(
      problems_of(Text{}.remove(23).insert_after(26, "  torque_limits: [150.0, 15.0]")).empty());
}

TEST(DhArm, BadValuesAreReportedAtTheirRowAndField) {
  // Mass: 0 is a massless link, taken (the forearm's first moment h2 is then 0, so θd has 3
  // parameters and the lists of 5 are refused), just below is refused.
  EXPECT_EQ(problems_of(Text{}.replace(20, "        mass: 0.0")),
            (std::vector<std::string>{"s.yaml:43:19: controller.adaptation.dynamic_gain: expected "
                                      "a list of 3 numbers, got 5 values",
                                      "s.yaml:51:14: controller.initial_estimates.dynamic: "
                                      "expected a list of 3 numbers, got 5 values"}));
  EXPECT_EQ(problems_of(Text{}.replace(20, "        mass: -1.0e-9")),
            (std::vector<std::string>{
                "s.yaml:20:15: arm.description.dh[1].mass: must be ≥ 0, got -1e-09"}));
  EXPECT_EQ(problems_of(Text{}.replace(6, "        a: long")),
            (std::vector<std::string>{
                "s.yaml:6:12: arm.description.dh[0].a: expected a number, got 'long'"}));
  EXPECT_EQ(problems_of(Text{}.replace(23, "        effort_limit: 0.0")),
            (std::vector<std::string>{
                "s.yaml:23:23: arm.description.dh[1].effort_limit: must be > 0, got 0"}));
  EXPECT_EQ(problems_of(Text{}.replace(14, "        viscous: -0.1")),
            (std::vector<std::string>{
                "s.yaml:14:18: arm.description.dh[0].viscous: must be ≥ 0, got -0.1"}));
  EXPECT_EQ(problems_of(Text{}.replace(21, "        center_of_mass: [-0.402, 0.0]")),
            (std::vector<std::string>{"s.yaml:21:25: arm.description.dh[1].center_of_mass: "
                                      "expected a list of 3 numbers, got 2 values"}));
  EXPECT_EQ(problems_of(Text{}.insert_after(20, "        masss: 1.0")),
            (std::vector<std::string>{
                "s.yaml:21:9: arm.description.dh[1].masss: unknown key (did you mean 'mass'?)"}));
}

TEST(DhArm, TheInertiaMustBeARigidBodysAtTheEdge) {
  EXPECT_EQ(problems_of(Text{}.replace(22, "        inertia: [0.0, 0.093]")),
            (std::vector<std::string>{"s.yaml:22:18: arm.description.dh[1].inertia: expected a "
                                      "list of 3 or 6 numbers, got 2 values"}));
  // Three principal values: each ≥ 0 (0 on the edge).
  EXPECT_EQ(problems_of(Text{}.replace(22, "        inertia: [-1.0e-9, 0.093, 0.093]")),
            (std::vector<std::string>{
                "s.yaml:22:19: arm.description.dh[1].inertia[0]: must be ≥ 0, got -1e-09"}));
  // Six elements: positive semidefinite. [[a, p, 0], [p, a, 0], [0, 0, a]] has the principal
  // moments a - p, a + p, a: singular at p = a, refused just beyond.
  auto six = [](const std::string& p) {
    return Text{}.replace(22, "        inertia: [0.093, 0.093, 0.093, " + p + ", 0.0, 0.0]");
  };
  EXPECT_TRUE(problems_of(six("0.0929")).empty());
  EXPECT_TRUE(problems_of(six("0.093")).empty());
  const std::vector<std::string> beyond = problems_of(six("0.0930001"));
  ASSERT_EQ(beyond.size(), 1u);
  EXPECT_EQ(beyond[0].rfind("s.yaml:22:18: arm.description.dh[1].inertia: must be a rigid "
                            "body's inertia, a positive semidefinite matrix [[Ixx, Ixy, Ixz], "
                            "[Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]], got principal moments [-1",
                            0),
            0u)
      << beyond[0];
}

TEST(DhArm, TheTableMustBeAListOfMaps) {
  EXPECT_EQ(problems_of(Text{}
                            .replace(4, "    dh: []")
                            .remove(25)
                            .remove(24)
                            .remove(23)
                            .remove(22)
                            .remove(21)
                            .remove(20)
                            .remove(19)
                            .remove(18)
                            .remove(17)
                            .remove(16)
                            .remove(15)
                            .remove(14)
                            .remove(13)
                            .remove(12)
                            .remove(11)
                            .remove(10)
                            .remove(9)
                            .remove(8)
                            .remove(7)
                            .remove(6)
                            .remove(5)),
            (std::vector<std::string>{
                "s.yaml:4:9: arm.description.dh: expected at least one row, got an empty list"}));
  EXPECT_EQ(problems_of(Text{}.insert_after(15, "      - 0.45")),
            (std::vector<std::string>{
                "s.yaml:16:9: arm.description.dh[1]: expected a map (one row), got '0.45'"}));
}

TEST(DhArm, ExactlyOneOfUrdfAndDh) {
  EXPECT_EQ(
      problems_of(Text{}.insert_after(3, "    urdf: " + kSource + "configs/arms/paper_2r.urdf")),
      (std::vector<std::string>{
          "s.yaml:6:7: arm.description.dh: not allowed together with arm.description.urdf "
          "(give exactly one of them: a URDF file or a DH table)"}));
  Text neither;
  for (int line = 25; line >= 4; --line) neither.remove(static_cast<std::size_t>(line));
  EXPECT_EQ(problems_of(neither),
            (std::vector<std::string>{"s.yaml:3:3: arm.description: exactly one of urdf (a URDF "
                                      "file) and dh (a DH table) is required, got neither"}));
  // The URDF's keys of its tip and lengths are refused with a table, the table's tip with a URDF.
  EXPECT_EQ(problems_of(Text{}.insert_after(25, "    tip: link2")),
            (std::vector<std::string>{
                "s.yaml:26:10: arm.description.tip: only allowed with arm.description.urdf (a DH "
                "table's tip is arm.description.dh_tip, its lengths its nonzero a and d)"}));
  EXPECT_EQ(problems_of(Text{}.insert_after(25, "    split_axes: false")),
            (std::vector<std::string>{
                "s.yaml:26:17: arm.description.split_axes: only allowed with "
                "arm.description.urdf (a DH table's tip is arm.description.dh_tip, its lengths "
                "its nonzero a and d)"}));
  EXPECT_EQ(problems_of(urdf_text().insert_after(4, "    dh_tip:").insert_after(5, "      d: 0.0")),
            (std::vector<std::string>{"s.yaml:5:5: arm.description.dh_tip: only allowed with "
                                      "arm.description.dh (a URDF's tip is arm.description.tip)"}));
}

TEST(DhArm, RecordedDerivedValuesMustMatchTheTable) {
  EXPECT_TRUE(problems_of(Text{}
                              .insert_after(26, "    derived:")
                              .insert_after(27, "      kinematic_parameters: [0.45, 0.45]"))
                  .empty());
  EXPECT_EQ(problems_of(Text{}
                            .insert_after(26, "    derived:")
                            .insert_after(27, "      kinematic_parameters: [0.45, 0.46]")),
            (std::vector<std::string>{
                "s.yaml:28:29: arm.description.derived.kinematic_parameters: must equal what the "
                "DH table gives, [0.45, 0.45], got [0.45, 0.46] (it is written for the record; "
                "remove it to derive it again)"}));
}

// A table given by --set replaces the file's; its problems cite the override.
TEST(DhArm, ATableFromAnOverrideIsCitedThere) {
  const std::string row =
      "{a: 0.45, alpha: 0.0, d: 0.0, mass: 1.0, center_of_mass: [0.0, 0.0, 0.0], inertia: [1.0, "
      "1.0, 1.0], effort_limit: 10.0}";
  const std::string table = "arm.description.dh=[" + row + ", " + row + "]";
  const Scenario s = parse_scenario(Text{}.str(), "s.yaml", {table});
  EXPECT_EQ(s.arm.description->dh.size(), 2u);
  EXPECT_EQ(s.arm.torque_limits, (std::vector<double>{10.0, 10.0}));
  const std::string bad = "arm.description.dh=[" + row + ", {a: 0.45}]";
  const std::vector<std::string> problems = problems_of(Text{}, {bad});
  ASSERT_FALSE(problems.empty());
  EXPECT_EQ(problems[0], "--set " + bad + ": arm.description.dh[1].alpha: missing required key");
}

TEST(DhArm, ResolvedScenarioReadsBackIdentically) {
  const Scenario s = parse_scenario(Text{}.str(), "s.yaml");
  const std::string yaml = to_yaml(s);
  EXPECT_NE(yaml.find("    dh:"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("      - name: \"shoulder\""), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("        inertia: [0.0, 1.266, 1.266]"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("    dh_tip:"), std::string::npos) << yaml;
  EXPECT_EQ(yaml.find("urdf:"), std::string::npos) << yaml;
  const Scenario back = parse_scenario(yaml, "resolved.yaml");
  EXPECT_EQ(back, s);
  EXPECT_EQ(to_yaml(back), yaml);
  // The URDF's resolved scenario writes no table.
  const std::string urdf_yaml = to_yaml(parse_scenario(urdf_text().str(), "s.yaml"));
  EXPECT_EQ(urdf_yaml.find("dh:"), std::string::npos) << urdf_yaml;
  EXPECT_EQ(urdf_yaml.find("dh_tip:"), std::string::npos) << urdf_yaml;
}

TEST(DhArm, DescriptionsDifferWhenTheirTablesDo) {
  const Scenario s = parse_scenario(Text{}.str(), "s.yaml");
  SerialDescription other = *s.arm.description;
  EXPECT_EQ(other, *s.arm.description);
  other.dh[1].coulomb = 1.735;
  EXPECT_NE(other, *s.arm.description);
  other = *s.arm.description;
  other.dh[0].inertia = {0.0, 1.266, 1.266, 0.0, 0.0, 0.0};  // the same matrix, written otherwise
  EXPECT_NE(other, *s.arm.description);
  other = *s.arm.description;
  other.dh_tip.d = 0.1;
  EXPECT_NE(other, *s.arm.description);
  other = *s.arm.description;
  other.dh.pop_back();
  EXPECT_NE(other, *s.arm.description);
}

}  // namespace
}  // namespace aic::io
