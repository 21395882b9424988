// A serial arm in a scenario (arm.model serial with arm.description): θk, θd, the torque limits
// and the friction derived from its URDF, the lengths of every list following from the file, and
// every refusal at its key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "aic/io/scenario.hpp"
#include "aic/model/physical.hpp"
#include "scenario_text.hpp"

namespace aic::io {
namespace {

const std::string kArms = std::string(AIC_SOURCE_DIR) + "/configs/arms/";

// The free-space scenario of physical_arm_test.cpp with the arm read from the paper's URDF.
const std::vector<std::string> kSerial = {
    "arm:",                                                       // 1
    "  model: serial",                                            // 2
    "  description:",                                             // 3
    "    urdf: " + kArms + "paper_2r.urdf",                       // 4
    "    gravity: [0.0, -9.81, 0.0]",                             // 5
    "  saturate_torque: true",                                    // 6
    "  initial:",                                                 // 7
    "    task_position: [0.45, -0.45]",                           // 8
    "    elbow: positive",                                        // 9
    "environment:",                                               // 10
    "  type: free",                                               // 11
    "path:",                                                      // 12
    "  type: setpoint",                                           // 13
    "  position: [0.45, -0.45]",                                  // 14
    "controller:",                                                // 15
    "  potential: pd",                                            // 16
    "  proportional_gain: [15000.0, 15000.0]",                    // 17
    "  derivative_gain: [2000.0, 2000.0]",                        // 18
    "  impedance:",                                               // 19
    "    inertia: [2.0, 2.0]",                                    // 20
    "  adaptation:",                                              // 21
    "    dynamic_gain: [2000.0, 0.007, 0.8, 200.0, 1.5]",         // 22
    "    kinematic_gain: [1.2, 1.2]",                             // 23
    "    kinematic_filter_weight: [50.0, 50.0]",                  // 24
    "  kinematic_filter_cutoff: 10.0",                            // 25
    "  acceleration_source: filtered",                            // 26
    "  acceleration_filter_time_constant: 0.016666666666666666",  // 27
    "  initial_estimates:",                                       // 28
    "    kinematic: [0.5, 0.6]",                                  // 29
    "    dynamic: [2.0, 0.15, 0.15, 30.0, 1.0]",                  // 30
    "simulation:",                                                // 31
    "  duration: 1.0",                                            // 32
    "  time_step: 1.0e-4",                                        // 33
};

using Text = scenario_text::Text<kSerial>;
using scenario_text::problems_of;

model::PhysicalParameters reyes_kelly() {
  model::PhysicalParameters a;
  a.link_lengths = {0.45, 0.45};
  a.link_masses = {23.902, 3.880};
  a.centers_of_mass = {0.091, 0.048};
  a.link_inertias = {1.266, 0.093};
  return a;
}

TEST(SerialArm, DerivesThetaTorqueLimitsAndFrictionFromTheUrdf) {
  const Scenario s = parse_scenario(Text{}.str(), "s.yaml");
  ASSERT_EQ(s.arm.model, ArmModel::serial);
  ASSERT_TRUE(s.arm.description.has_value());
  const SerialDescription& d = *s.arm.description;
  ASSERT_TRUE(d.chain);
  EXPECT_EQ(d.chain->joints.size(), 2u);
  EXPECT_EQ(s.arm.kinematic_parameters, (std::vector<double>{0.45, 0.45}));
  const auto physical = model::dynamic_parameters_of(reyes_kelly());
  ASSERT_EQ(s.arm.dynamic_parameters.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i)
    EXPECT_NEAR(s.arm.dynamic_parameters[i], physical[static_cast<int>(i)],
                1e-12 * std::abs(physical[static_cast<int>(i)]))
        << "θd" << i + 1;
  EXPECT_EQ(d.derived_dynamic_parameters, s.arm.dynamic_parameters);
  EXPECT_EQ(d.derived_kinematic_parameters, s.arm.kinematic_parameters);
  ASSERT_EQ(d.dynamic_parameter_definitions.size(), 5u);
  EXPECT_EQ(d.dynamic_parameter_definitions[2], "θd3 = J2zz (N m s²/rad)");
  EXPECT_EQ(d.kinematic_parameter_definitions,
            (std::vector<std::string>{"θk1 = elbow (m)", "θk2 = tip (m)"}));
  // Not given in the scenario: the URDF's <limit effort> and <dynamics>.
  EXPECT_EQ(s.arm.torque_limits, (std::vector<double>{150.0, 15.0}));
  EXPECT_TRUE(s.arm.friction.enabled);
  EXPECT_EQ(s.arm.friction.viscous, (std::vector<double>{2.288, 0.175}));
  EXPECT_EQ(s.arm.friction.coulomb_positive, (std::vector<double>{7.6095, 1.734}));
  EXPECT_EQ(s.arm.friction.coulomb_negative, (std::vector<double>{7.6095, 1.734}));
  // Given in the scenario, the scenario's win.
  const Scenario given = parse_scenario(Text{}
                                            .insert_after(5, "  torque_limits: [100.0, 10.0]")
                                            .insert_after(5, "  friction:")
                                            .insert_after(6, "    enabled: false")
                                            .str(),
                                        "s.yaml");
  EXPECT_EQ(given.arm.torque_limits, (std::vector<double>{100.0, 10.0}));
  EXPECT_FALSE(given.arm.friction.enabled);
}

TEST(SerialArm, GravityDefaultsToMinusZAndNormalToThePlaneRemovesTheGravityParameters) {
  // Gravity along -z is normal to the plane of the paper's arm (its axes are along z): the
  // horizontal arm, whose θd is the first three.
  const Scenario s = parse_scenario(Text{}.remove(5).str(), "s.yaml",
                                    {"controller.adaptation.dynamic_gain=[1, 1, 1]",
                                     "controller.initial_estimates.dynamic=[2.0, 0.15, 0.15]"});
  EXPECT_EQ(s.arm.description->gravity, (std::vector<double>{0.0, 0.0, -9.81}));
  ASSERT_EQ(s.arm.dynamic_parameters.size(), 3u);
  const Scenario vertical = parse_scenario(Text{}.str(), "s.yaml");
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(s.arm.dynamic_parameters[i], vertical.arm.dynamic_parameters[i]);
  // The lists follow the file: five gains are one too many for this arm.
  EXPECT_EQ(
      problems_of(Text{}.remove(5), {"controller.initial_estimates.dynamic=[2.0, 0.15, 0.15]"}),
      (std::vector<std::string>{"s.yaml:21:19: controller.adaptation.dynamic_gain: "
                                "expected a list of 3 numbers, got 5 values"}));
}

TEST(SerialArm, ResolvedScenarioReadsBackIdentically) {
  const Scenario s = parse_scenario(Text{}.str(), "s.yaml");
  const std::string yaml = to_yaml(s);
  EXPECT_NE(yaml.find("# θd2 = −l_elbow·h2y (N m s²/rad)"), std::string::npos) << yaml;
  const Scenario back = parse_scenario(yaml, "resolved.yaml");
  EXPECT_EQ(back, s);
  EXPECT_EQ(to_yaml(back), yaml);
}

TEST(SerialArm, RelativeUrdfIsRelativeToTheScenarioFile) {
  const std::filesystem::path dir = std::filesystem::path(AIC_TEST_OUTPUT_DIR) / "serial_relative";
  std::filesystem::create_directories(dir / "arms");
  std::filesystem::copy_file(kArms + "paper_2r.urdf", dir / "arms" / "two_link.urdf",
                             std::filesystem::copy_options::overwrite_existing);
  const std::filesystem::path file = dir / "scenario.yaml";
  std::ofstream(file) << Text{}.replace(4, "    urdf: arms/two_link.urdf").str();
  const Scenario s = load_scenario(file);
  EXPECT_EQ(
      s.arm.description->urdf,
      (std::filesystem::absolute(dir) / "arms" / "two_link.urdf").lexically_normal().string());
  EXPECT_EQ(s.arm.kinematic_parameters, (std::vector<double>{0.45, 0.45}));
}

TEST(SerialArm, AnUnreadableFileIsAnErrorAtItsKeyAndNoListIsJudged) {
  const std::vector<std::string> problems =
      problems_of(Text{}.replace(4, "    urdf: /nonexistent/arm.urdf"));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("s.yaml:4:11: arm.description.urdf: /nonexistent/arm.urdf", 0), 0u)
      << problems[0];
}

// Without the file's lengths a list of any length is taken; a single number where a list belongs
// is still refused, without the hint that repeats it over the (unknown) length.
TEST(SerialArm, AScalarForAListIsRefusedWhenTheFileGaveNoLengths) {
  const std::vector<std::string> problems =
      problems_of(Text{}
                      .replace(4, "    urdf: /nonexistent/arm.urdf")
                      .insert_after(5, "  torque_limits: 150.0"));
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[1], "s.yaml:6:18: arm.torque_limits: expected a list of numbers, got '150.0'");
}

TEST(SerialArm, TheFormsAreExclusive) {
  EXPECT_EQ(problems_of(Text{}.insert_after(2, "  kinematic_parameters: [0.45, 0.45]")),
            (std::vector<std::string>{"s.yaml:3:25: arm.kinematic_parameters: not allowed with "
                                      "arm.model serial (θk and θd are derived from "
                                      "arm.description)"}));
  EXPECT_EQ(problems_of(Text{}.remove(5).remove(4).remove(3)),
            (std::vector<std::string>{"s.yaml:1:1: arm.description: missing required key "
                                      "(required when arm.model is serial)"}));
  // A description for a closed-form model.
  EXPECT_EQ(
      problems_of(Text{}
                      .replace(2, "  model: planar2r")
                      .insert_after(5, "  kinematic_parameters: [0.45, 0.45]")
                      .insert_after(6, "  dynamic_parameters: [2.351, 0.084, 0.102, 38.465, 1.825]")
                      .insert_after(7, "  torque_limits: [150.0, 15.0]")),
      (std::vector<std::string>{"s.yaml:3:3: arm.description: only allowed with arm.model serial "
                                "(the closed-form models' parameters are arm.kinematic_parameters "
                                "and arm.dynamic_parameters, or arm.physical)"}));
}

TEST(SerialArm, RecordedDerivedValuesMustMatchTheFile) {
  const Scenario s = parse_scenario(Text{}.str(), "s.yaml");
  EXPECT_TRUE(problems_of(Text{}
                              .insert_after(5, "    derived:")
                              .insert_after(6, "      kinematic_parameters: [0.45, 0.45]"))
                  .empty());
  EXPECT_EQ(problems_of(Text{}
                            .insert_after(5, "    derived:")
                            .insert_after(6, "      kinematic_parameters: [0.45, 0.46]")),
            (std::vector<std::string>{
                "s.yaml:7:29: arm.description.derived.kinematic_parameters: must equal what the "
                "URDF gives, [0.45, 0.45], got [0.45, 0.46] (it is written for the record; remove "
                "it to derive it again)"}));
}

TEST(SerialArm, TorqueLimitsAreRequiredWhenTheFileGivesNone) {
  const std::filesystem::path dir = std::filesystem::path(AIC_TEST_OUTPUT_DIR) / "serial_limits";
  std::filesystem::create_directories(dir);
  std::ifstream in(kArms + "paper_2r.urdf");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string effort = "<limit effort=\"15.0\" velocity=\"100.0\"/>";
  text.replace(text.find(effort), effort.size(), "");
  const std::filesystem::path urdf = dir / "no_elbow_limit.urdf";
  std::ofstream(urdf) << text;
  const std::vector<std::string> problems =
      problems_of(Text{}.replace(4, "    urdf: " + urdf.string()));
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].rfind("s.yaml:1:1: arm.torque_limits: missing required key (the URDF "
                              "gives no <limit effort> for elbow (" +
                                  urdf.string() + ":",
                              0),
            0u)
      << problems[0];
  // Given in the scenario, it loads.
  EXPECT_TRUE(problems_of(Text{}
                              .replace(4, "    urdf: " + urdf.string())
                              .insert_after(5, "  torque_limits: [150.0, 15.0]"))
                  .empty());
}

// M̂0 = M(q; θ̂d(0)) of the paper's arm has det = θd1 θd3 − θd3² − θd2² cos² q2, smallest at
// q2 = 0 and π, points of the loader's 5° grid (its smallest eigenvalue is lowest at π): positive
// definite just inside the edge, refused just outside and beyond.
TEST(SerialArm, InitialInertiaPositiveDefiniteAtTheEdge) {
  const double th1 = 2.0, th3 = 0.15;
  const double edge = std::sqrt(th1 * th3 - th3 * th3);  // θd2 where det M̂0 = 0 at q2 = 0
  auto estimate = [&](double th2) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "controller.initial_estimates.dynamic=[%.17g, %.17g, %.17g, 30.0, 1.0]", th1, th2,
                  th3);
    return std::string(buf);
  };
  EXPECT_TRUE(problems_of(Text{}, {estimate(edge * (1.0 - 1e-9))}).empty());
  for (double th2 : {edge * (1.0 + 1e-9), edge * 1.01}) {
    const std::vector<std::string> problems = problems_of(Text{}, {estimate(th2)});
    ASSERT_EQ(problems.size(), 1u) << th2;
    EXPECT_NE(problems[0].find("controller.initial_estimates.dynamic: M̂0 = M(q; θ̂d(0)) is not "
                               "positive definite: its smallest eigenvalue is"),
              std::string::npos)
        << problems[0];
    EXPECT_NE(problems[0].find("at q = [0, 3.141592653589793] rad"), std::string::npos)
        << problems[0];
  }
}

}  // namespace
}  // namespace aic::io
