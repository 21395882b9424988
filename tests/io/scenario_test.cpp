#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "aic/io/scenario.hpp"
#include "scenario_text.hpp"

namespace aic::io {
namespace {

// Every YAML file under configs/ is a scenario, except the sweep definitions in configs/sweeps/.
bool is_scenario_file(const std::filesystem::directory_entry& entry) {
  return entry.is_regular_file() && entry.path().extension() == ".yaml" &&
         entry.path().parent_path().filename() != "sweeps";
}

// A valid free-space scenario; the tests edit single lines, so line numbers are fixed here.
const std::vector<std::string> kBase = {
    "arm:",                                                        // 1
    "  kinematic_parameters: [0.45, 0.45]",                        // 2
    "  dynamic_parameters: [2.351, 0.084, 0.102, 38.465, 1.825]",  // 3
    "  torque_limits: [150.0, 15.0]",                              // 4
    "  saturate_torque: true",                                     // 5
    "  initial:",                                                  // 6
    "    task_position: [0.45, -0.45]",                            // 7
    "    elbow: positive",                                         // 8
    "environment:",                                                // 9
    "  type: free",                                                // 10
    "path:",                                                       // 11
    "  type: lissajous",                                           // 12
    "  center: [0.35, -0.4]",                                      // 13
    "  amplitude: 0.25",                                           // 14
    "  frequencies: [3.0, 2.0]",                                   // 15
    "controller:",                                                 // 16
    "  potential: pd",                                             // 17
    "  proportional_gain: [15000.0, 15000.0]",                     // 18
    "  derivative_gain: [2000.0, 2000.0]",                         // 19
    "  impedance:",                                                // 20
    "    inertia: [2.0, 2.0]",                                     // 21
    "  adaptation:",                                               // 22
    "    dynamic_gain: [2000.0, 0.007, 0.8, 200.0, 1.5]",          // 23
    "    kinematic_gain: [1.2, 1.2]",                              // 24
    "    kinematic_filter_weight: [50.0, 50.0]",                   // 25
    "  kinematic_filter_cutoff: 10.0",                             // 26
    "  acceleration_source: filtered",                             // 27
    "  acceleration_filter_time_constant: 0.016666666666666666",   // 28
    "  initial_estimates:",                                        // 29
    "    kinematic: [0.5, 0.6]",                                   // 30
    "    dynamic: [2.0, 0.15, 0.15, 30.0, 1.0]",                   // 31
    "simulation:",                                                 // 32
    "  duration: 20.0",                                            // 33
    "  time_step: 1.0e-4",                                         // 34
};

using Text = scenario_text::Text<kBase>;
using scenario_text::problems_of;

void expect_problems(const Text& text, const std::vector<std::string>& expected,
                     const std::vector<std::string>& overrides = {}) {
  EXPECT_EQ(problems_of(text.str(), overrides), expected) << text.str();
}

TEST(ScenarioLoading, BaseScenarioIsValidAndDefaultsAreFilledIn) {
  const Scenario s = parse_scenario(Text{}.str(), "s.yaml");
  EXPECT_EQ(s.arm.model, ArmModel::planar2r);
  EXPECT_FALSE(s.arm.friction.enabled);
  EXPECT_EQ(s.arm.friction.viscous, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(s.arm.friction.coulomb_positive, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(s.arm.initial.joint_velocity, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ(s.arm.initial.elbow, model::Elbow::kPositive);
  EXPECT_FALSE(s.arm.initial.joint_position.has_value());
  EXPECT_TRUE(std::holds_alternative<environment::FreeSpace>(s.environment));
  ASSERT_TRUE(std::holds_alternative<path::Lissajous>(s.path));
  EXPECT_EQ(std::get<path::Lissajous>(s.path).frequencies, (Eigen::Vector2d{3.0, 2.0}));
  EXPECT_FALSE(s.controller.impedance.damping.has_value());
  EXPECT_EQ(s.controller.acceleration_filter_time_constant, 1.0 / 60.0);
  EXPECT_EQ(s.simulation.time_step, 1.0e-4);
  EXPECT_EQ(s.output.decimation, 10);
  EXPECT_EQ(s.output.compression, 0);
}

TEST(ScenarioLoading, WrongListLengthSaysExpectedAndGivenCount) {
  expect_problems(Text{}.replace(19, "  derivative_gain: [2000.0, 2000.0, 1.0]"),
                  {"s.yaml:19:20: controller.derivative_gain: expected a list of 2 numbers, got 3 "
                   "values"});
}

TEST(ScenarioLoading, ScalarWhereListExpectedIsAnError) {
  expect_problems(
      Text{}.replace(4, "  torque_limits: 150"),
      {"s.yaml:4:18: arm.torque_limits: expected a list of 2 numbers, got '150': for the "
       "same value on every axis write [150, 150]"});
  // A list-valued node that is not a scalar gets no hint.
  expect_problems(Text{}.replace(4, "  torque_limits: {a: 1}"),
                  {"s.yaml:4:18: arm.torque_limits: expected a list of 2 numbers, got a map"});
}

TEST(ScenarioLoading, UnknownKeySuggestsNearestValidKey) {
  expect_problems(
      Text{}.replace(19, "  derivitive_gain: [2000.0, 2000.0]"),
      {"s.yaml:16:1: controller.derivative_gain: missing required key",
       "s.yaml:19:3: controller.derivitive_gain: unknown key (did you mean 'derivative_gain'?)"});
}

TEST(ScenarioLoading, UnknownKeyFarFromEveryValidKeyHasNoSuggestion) {
  expect_problems(Text{}.insert_after(17, "  colour: red"),
                  {"s.yaml:18:3: controller.colour: unknown key"});
}

TEST(ScenarioLoading, UnknownTopLevelSectionIsReported) {
  expect_problems(Text{}.insert_after(34, "simulations: {}"),
                  {"s.yaml:35:1: simulations: unknown key (did you mean 'simulation'?)"});
}

TEST(ScenarioLoading, MissingRequiredKeyCitesTheParentKey) {
  expect_problems(Text{}.remove(4),
                  {"s.yaml:1:1: arm.torque_limits: missing required key (required unless "
                   "arm.model is serial)"});
  expect_problems(Text{}.remove(26),
                  {"s.yaml:16:1: controller.kinematic_filter_cutoff: missing required key"});
}

TEST(ScenarioLoading, MissingSectionIsReportedOnceWithoutItsKeys) {
  expect_problems(Text{}.remove(34).remove(33).remove(32),
                  {"s.yaml:1:1: simulation: missing required key"});
}

TEST(ScenarioLoading, DuplicateKeyNamesBothOccurrences) {
  expect_problems(
      Text{}.insert_after(17, "  potential: tanh_pd"),
      {"s.yaml:18:3: controller.potential: duplicate key (first given at s.yaml:17:3)"});
}

TEST(ScenarioLoading, EmptySectionIsAnError) {
  expect_problems(Text{}.remove(8).remove(7),
                  {"s.yaml:6:3: arm.initial: expected a map, got nothing (null)"});
}

TEST(ScenarioLoading, NonNumberIsAnError) {
  expect_problems(Text{}.replace(14, "  amplitude: abc"),
                  {"s.yaml:14:14: path.amplitude: expected a number, got 'abc'"});
  expect_problems(Text{}.replace(14, "  amplitude: \"0.25\""),
                  {"s.yaml:14:14: path.amplitude: expected a number, got the string \"0.25\" "
                   "(quoted): write the number without quotes, 0.25"});
  // A quoted word is just a string.
  expect_problems(Text{}.replace(14, "  amplitude: 'abc'"),
                  {"s.yaml:14:14: path.amplitude: expected a number, got 'abc'"});
  expect_problems(Text{}.replace(14, "  amplitude:"),
                  {"s.yaml:14:3: path.amplitude: expected a number, got nothing (null)"});
}

TEST(ScenarioLoading, NanAndInfinityAreRejected) {
  expect_problems(Text{}.replace(30, "    kinematic: [0.5, .nan]"),
                  {"s.yaml:30:22: controller.initial_estimates.kinematic[1]: expected a finite "
                   "number, got '.nan'"});
  expect_problems(Text{}.replace(33, "  duration: .inf"),
                  {"s.yaml:33:13: simulation.duration: expected a finite number, got '.inf'"});
  expect_problems(Text{}.replace(33, "  duration: 1e999"),
                  {"s.yaml:33:13: simulation.duration: expected a finite number, got '1e999'"});
}

TEST(ScenarioLoading, NonPositiveGainNamesTheComponent) {
  expect_problems(Text{}.replace(18, "  proportional_gain: [15000.0, 0.0]"),
                  {"s.yaml:18:32: controller.proportional_gain[1]: must be > 0, got 0"});
  expect_problems(Text{}.replace(24, "    kinematic_gain: [-1.2, 1.2]"),
                  {"s.yaml:24:22: controller.adaptation.kinematic_gain[0]: must be ≥ 0, got -1.2"});
}

TEST(ScenarioLoading, WrongTypesAreErrors) {
  expect_problems(Text{}.replace(20, "  impedance: 5").remove(21),
                  {"s.yaml:20:14: controller.impedance: expected a map, got '5'"});
  expect_problems(Text{}.replace(5, "  saturate_torque: yes"),
                  {"s.yaml:5:20: arm.saturate_torque: expected true or false, got 'yes'"});
  expect_problems(
      Text{}.replace(17, "  potential: pid"),
      {"s.yaml:17:14: controller.potential: expected pd or tanh_pd, got 'pid' (did you mean "
       "'pd'?)"});
  expect_problems(
      Text{}.replace(10, "  type: space"),
      {"s.yaml:10:9: environment.type: expected free, ring, wall, sphere or plane, got 'space'"});
}

TEST(ScenarioLoading, IntegerSettingsRejectFractionsAndOutOfRange) {
  expect_problems(Text{}.insert_after(34, "output:").insert_after(35, "  decimation: 2.5"),
                  {"s.yaml:36:15: output.decimation: expected an integer, got '2.5'"});
  expect_problems(Text{}.insert_after(34, "output:").insert_after(35, "  decimation: \"10\""),
                  {"s.yaml:36:15: output.decimation: expected an integer, got the string \"10\" "
                   "(quoted): write the number without quotes, 10"});
  expect_problems(Text{}.insert_after(34, "output: {compression: 12, decimation: 0}"),
                  {"s.yaml:35:39: output.decimation: must be ≥ 1, got 0",
                   "s.yaml:35:23: output.compression: must be from 0 to 9, got 12"});
}

TEST(ScenarioLoading, CircleStartAngleIsOptionalAndDefaultsToThePrintedForm) {
  const std::vector<std::string> circle = {"path.type=circle",    "path.center=[0.5,-0.4]",
                                           "path.radius=0.25",    "path.angular_velocity=0.785",
                                           "path.amplitude=null", "path.frequencies=null"};
  const Scenario printed = parse_scenario(Text{}.str(), "s.yaml", circle);
  ASSERT_TRUE(std::holds_alternative<path::Circle>(printed.path));
  EXPECT_EQ(std::get<path::Circle>(printed.path).start_angle, 0.0);
  auto with_angle = circle;
  with_angle.push_back("path.start_angle=-1.5707963267948966");
  const Scenario bottom = parse_scenario(Text{}.str(), "s.yaml", with_angle);
  EXPECT_EQ(std::get<path::Circle>(bottom.path).start_angle, -1.5707963267948966);
  with_angle.back() = "path.start_angle=down";
  EXPECT_EQ(problems_of(Text{}.str(), with_angle),
            (std::vector<std::string>{
                "--set path.start_angle=down: path.start_angle: expected a number, got 'down'"}));
  // Only a circle has a start angle.
  expect_problems(Text{}.insert_after(15, "  start_angle: 0.5"),
                  {"s.yaml:16:3: path.start_angle: unknown key"});
}

TEST(ScenarioLoading, JacobianRateIsHeldUnlessTotalIsChosen) {
  EXPECT_EQ(parse_scenario(Text{}.str(), "s.yaml").controller.jacobian_rate,
            control::JacobianRate::kHeld);
  EXPECT_EQ(parse_scenario(Text{}.insert_after(28, "  jacobian_rate: total").str(), "s.yaml")
                .controller.jacobian_rate,
            control::JacobianRate::kTotal);
  expect_problems(Text{}.insert_after(28, "  jacobian_rate: totl"),
                  {"s.yaml:29:18: controller.jacobian_rate: expected held or total, got 'totl' "
                   "(did you mean 'total'?)"});
}

TEST(ScenarioLoading, KeysOfAnotherEnvironmentTypeAreUnknown) {
  expect_problems(Text{}.insert_after(10, "  radius: 0.24"),
                  {"s.yaml:11:3: environment.radius: unknown key"});
}

TEST(ScenarioLoading, EveryProblemIsCollected) {
  const auto problems = problems_of(Text{}
                                        .replace(14, "  amplitude: -1")
                                        .replace(24, "    kinematic_gain: [1.2]")
                                        .replace(33, "  duration: x")
                                        .str());
  EXPECT_EQ(problems.size(), 3u);
}

TEST(ScenarioLoading, MissingFileSaysWhichAndWhy) {
  const std::string path = std::string(AIC_TEST_OUTPUT_DIR) + "/no/such/scenario.yaml";
  try {
    load_scenario(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot open scenario file '" + path + "': No such file or directory");
  }
}

TEST(ScenarioLoading, YamlSyntaxErrorHasLineAndColumn) {
  EXPECT_EQ(problems_of("arm: [1, 2]]\n"),
            (std::vector<std::string>{"s.yaml:1:12: YAML syntax error: illegal flow end"}));
}

// An unclosed '[' or '{' is reported where it opens (yaml-cpp gives up on a later line, or a line
// past the end, or at 1:1 when the text ends without a line break), with where the parser stopped
// when that is a token of the text, else the last line with text. Just inside: closed, it loads
// as far as the brackets go.
TEST(ScenarioLoading, UnclosedBracketIsReportedWhereItOpens) {
  auto only = [](const std::string& problem) { return std::vector<std::string>{problem}; };
  for (const auto& problem : problems_of("arm: [1, 2]\n"))  // closed: the scenario's own checks
    EXPECT_EQ(problem.find("YAML syntax error"), std::string::npos) << problem;
  EXPECT_EQ(problems_of("arm: [1, 2\nx: 1\n"),
            only("s.yaml:1:6: YAML syntax error: the '[' here is not closed: at 2:2 the parser "
                 "expected ',' or ']'"));
  EXPECT_EQ(problems_of("a: 1\narm: [1, 2\n"),
            only("s.yaml:2:6: YAML syntax error: the '[' here is not closed: no ']' by the end of "
                 "the file, line 2"));
  EXPECT_EQ(problems_of("a: 1\narm: [1, 2"),
            only("s.yaml:2:6: YAML syntax error: the '[' here is not closed: no ']' by the end of "
                 "the file, line 2"));
  EXPECT_EQ(problems_of("arm: {x: 1\n\n  \n# end\n\n"),
            only("s.yaml:1:6: YAML syntax error: the '{' here is not closed: no '}' by the end of "
                 "the file, line 4"));
  // Nested: the innermost bracket of the kind not found; one closed inside another is not it.
  EXPECT_EQ(problems_of("arm: [1, {x: [2, 3]\n"),
            only("s.yaml:1:10: YAML syntax error: the '{' here is not closed: no '}' by the end of "
                 "the file, line 1"));
  EXPECT_EQ(problems_of("arm: [1, [2, 3]\n"),
            only("s.yaml:1:6: YAML syntax error: the '[' here is not closed: no ']' by the end of "
                 "the file, line 1"));
}

// Found by tests/fuzz/fuzz_scenario: a document starting with a stray ',' made yaml-cpp 0.7's
// LoadAll loop forever, adding a node each time (aic-sim hung and its memory grew). Just inside:
// a ',' in a flow list or a plain scalar loads; on: a document that is ',' alone, first or after
// others; a second document is still "one document expected".
TEST(ScenarioLoading, AStrayCommaIsASyntaxErrorNotAnEndlessLoad) {
  EXPECT_EQ(problems_of(","),
            (std::vector<std::string>{"s.yaml:1:1: YAML syntax error: unexpected ','"}));
  EXPECT_EQ(problems_of("arm: 1\n---\n, x\n"),
            (std::vector<std::string>{"s.yaml:3:1: YAML syntax error: unexpected ','"}));
  EXPECT_EQ(problems_of("arm: [1, 2]\n---\n- 1\n"),
            (std::vector<std::string>{"s.yaml: expected one YAML document, got 2"}));
  EXPECT_EQ(problems_of("a\n,\n"),
            (std::vector<std::string>{"s.yaml:1:1: expected a map of sections (arm, environment, "
                                      "path, controller, simulation, output), got 'a ,'"}));
}

TEST(ScenarioLoading, DocumentThatIsNotAMapIsAnError) {
  EXPECT_EQ(problems_of("- 1\n"),
            (std::vector<std::string>{"s.yaml:1:1: expected a map of sections (arm, environment, "
                                      "path, controller, simulation, output), got a list of 1 "
                                      "values"}));
}

TEST(ScenarioLoading, FileErrorsCiteTheFileName) {
  const std::filesystem::path path = std::string(AIC_TEST_OUTPUT_DIR) + "/bad_scenario.yaml";
  std::ofstream(path) << Text{}.replace(14, "  amplitude: 0").str();
  try {
    load_scenario(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ":14:14: path.amplitude: must be > 0, got 0");
  }
  std::filesystem::remove(path);
}

// ---- semantic conditions ----

Text ring_scenario() {
  return Text{}
      .replace(10, "  type: ring")
      .insert_after(10, "  center: [0.5, -0.4]")
      .insert_after(11, "  radius: 0.24")
      .insert_after(12, "  stiffness: 5000")
      .insert_after(13, "  law: unilateral");
  // controller now starts at line 20, impedance at 24, inertia at 25
}

TEST(ScenarioConditions, ContactEnvironmentNeedsImpedanceDampingAndStiffness) {
  expect_problems(ring_scenario(),
                  {"s.yaml:24:3: controller.impedance.damping: missing required key (required "
                   "when environment.type is ring)",
                   "s.yaml:24:3: controller.impedance.stiffness: missing required key (required "
                   "when environment.type is ring)"});
}

TEST(ScenarioConditions, DampingWithoutStiffnessIsAnErrorInFreeSpace) {
  expect_problems(Text{}.insert_after(21, "    damping: [50, 50]"),
                  {"s.yaml:20:3: controller.impedance.stiffness: missing required key (required "
                   "together with controller.impedance.damping)"});
}

TEST(ScenarioConditions, Condition12NamesTheComponentsAndValues) {
  expect_problems(
      ring_scenario()
          .insert_after(25, "    damping: [10, 50]")
          .insert_after(26, "    stiffness: [150, 150]"),
      {"s.yaml:26:14: controller.impedance.damping: condition (12) b_d,i ≥ sqrt(4 k_d,i m_d,i) "
       "does not hold: b_d[0] = 10 < sqrt(4 k_d[0] m_d[0]) = sqrt(4 · 150 · 2) = "
       "34.64101615137755"});
  const Scenario ok = parse_scenario(ring_scenario()
                                         .insert_after(25, "    damping: [50, 50]")
                                         .insert_after(26, "    stiffness: [150, 150]")
                                         .str(),
                                     "s.yaml");
  EXPECT_EQ(ok.controller.impedance.damping, (std::vector<double>{50.0, 50.0}));
  ASSERT_TRUE(std::holds_alternative<environment::Ring>(ok.environment));
  EXPECT_EQ(std::get<environment::Ring>(ok.environment).damping, 0.0);
}

TEST(ScenarioConditions, Condition20NamesTheOffendingGains) {
  expect_problems(Text{}.replace(19, "  derivative_gain: [1.5, 2000.0]"),
                  {"s.yaml:19:20: controller.derivative_gain: condition (20) min K_D > max M_d "
                   "does not hold: min K_D = derivative_gain[0] = 1.5 ≤ max M_d = "
                   "impedance.inertia[1] = 3"},
                  {"controller.impedance.inertia=[2, 3]"});
}

TEST(ScenarioConditions, AccelerationFilterTimeConstantFollowsTheSource) {
  expect_problems(Text{}.remove(28),
                  {"s.yaml:16:1: controller.acceleration_filter_time_constant: missing required "
                   "key (required when controller.acceleration_source is filtered)"});
  expect_problems(Text{}.replace(27, "  acceleration_source: exact"),
                  {"s.yaml:28:38: controller.acceleration_filter_time_constant: must be absent "
                   "when controller.acceleration_source is exact"});
  EXPECT_FALSE(
      parse_scenario(Text{}.replace(27, "  acceleration_source: exact").remove(28).str(), "s.yaml")
          .controller.acceleration_filter_time_constant.has_value());
}

TEST(ScenarioConditions, InitialStateNeedsExactlyOneOfTaskAndJointPosition) {
  expect_problems(Text{}.replace(7, "    joint_velocity: [0, 0]").remove(8),
                  {"s.yaml:6:3: arm.initial: exactly one of task_position and joint_position is "
                   "required, got neither"});
  expect_problems(Text{}.insert_after(8, "    joint_position: [0.1, 0.2]"),
                  {"s.yaml:9:21: arm.initial.joint_position: not allowed together with "
                   "arm.initial.task_position (give exactly one of them)"});
  expect_problems(Text{}.remove(8), {"s.yaml:6:3: arm.initial.elbow: missing required key "
                                     "(required with arm.initial.task_position)"});
  expect_problems(Text{}.replace(7, "    joint_position: [0.1, 0.2]"),
                  {"s.yaml:8:12: arm.initial.elbow: must be absent when "
                   "arm.initial.joint_position is given"});
  const Scenario s =
      parse_scenario(Text{}.replace(7, "    joint_position: [0.1, 0.2]").remove(8).str(), "s.yaml");
  EXPECT_EQ(s.arm.initial.joint_position, (std::vector<double>{0.1, 0.2}));
  EXPECT_FALSE(s.arm.initial.elbow.has_value());
}

TEST(ScenarioConditions, EnabledFrictionNeedsItsCoefficients) {
  expect_problems(Text{}
                      .insert_after(5, "  friction:")
                      .insert_after(6, "    enabled: true")
                      .insert_after(7, "    viscous: [2.288, 0.175]"),
                  {"s.yaml:6:3: arm.friction.coulomb_positive: missing required key (required when "
                   "arm.friction.enabled is true)",
                   "s.yaml:6:3: arm.friction.coulomb_negative: missing required key (required when "
                   "arm.friction.enabled is true)"});
  expect_problems(Text{}.insert_after(5, "  friction: {viscous: [1, 1]}"),
                  {"s.yaml:6:3: arm.friction.enabled: missing required key"});
}

TEST(ScenarioConditions, TimeStepMustNotExceedDuration) {
  expect_problems(Text{}.replace(34, "  time_step: 30"),
                  {"s.yaml:34:14: simulation.time_step: must be ≤ simulation.duration = 20, got "
                   "30"});
}

// The one problem the overrides give, which must contain every one of `parts`.
void expect_one_problem_containing(const std::vector<std::string>& overrides,
                                   const std::vector<std::string>& parts) {
  const auto problems = problems_of(Text{}.str(), overrides);
  ASSERT_EQ(problems.size(), 1u) << ::testing::PrintToString(problems);
  for (const auto& part : parts)
    EXPECT_NE(problems[0].find(part), std::string::npos) << problems[0];
}

TEST(ScenarioConditions, SamplePeriodMustBeAWholeMultipleOfTheTimeStep) {
  EXPECT_TRUE(problems_of(Text{}.str(), {"controller.sample_period=0.001"}).empty());
  EXPECT_TRUE(problems_of(Text{}.str(), {"controller.sample_period=1.0e-4"}).empty());
  expect_one_problem_containing({"controller.sample_period=0.00015"},
                                {"controller.sample_period: must be a whole multiple of "
                                 "simulation.time_step = 1e-04, got 0.00015 (1.5 time steps)"});
  expect_one_problem_containing(
      {"controller.sample_period=5.0e-5"},
      {"controller.sample_period", "1e-04", "got 5e-05 (0.5 time steps)"});
  expect_one_problem_containing({"controller.sample_period=0"},
                                {"controller.sample_period", "must be > 0"});
}

TEST(ScenarioConditions, SampleDelayIsAWholeNonNegativeNumberOfSamplesAndNeedsAPeriod) {
  EXPECT_TRUE(
      problems_of(Text{}.str(), {"controller.sample_period=0.001", "controller.sample_delay=2"})
          .empty());
  expect_one_problem_containing({"controller.sample_period=0.001", "controller.sample_delay=1.5"},
                                {"controller.sample_delay"});
  expect_one_problem_containing({"controller.sample_period=0.001", "controller.sample_delay=-1"},
                                {"controller.sample_delay", "must be ≥ 0"});
  expect_one_problem_containing({"controller.sample_delay=1"},
                                {"controller.sample_delay: only allowed with "
                                 "controller.sample_period"});
}

TEST(ScenarioConditions, KinematicDiscretizationIsAChoiceOfTheSampledControllerOnly) {
  const std::string period = "controller.sample_period=0.001";
  EXPECT_FALSE(
      parse_scenario(Text{}.str(), "s.yaml", {period}).controller.kinematic_discretization);
  for (const auto& [name, value] :
       {std::pair{"zoh", control::KinematicDiscretization::kZeroOrderHold},
        {"consistent", control::KinematicDiscretization::kConsistent},
        {"euler", control::KinematicDiscretization::kForwardEuler}}) {
    const Scenario s =
        parse_scenario(Text{}.str(), "s.yaml",
                       {period, std::string("controller.kinematic_discretization=") + name});
    EXPECT_EQ(s.controller.kinematic_discretization, value) << name;
    // Written back as given.
    EXPECT_NE(to_yaml(s).find(std::string("kinematic_discretization: ") + name), std::string::npos);
  }
  expect_one_problem_containing({period, "controller.kinematic_discretization=trapezoid"},
                                {"controller.kinematic_discretization: expected zoh, consistent or "
                                 "euler, got 'trapezoid'"});
  expect_one_problem_containing({"controller.kinematic_discretization=zoh"},
                                {"controller.kinematic_discretization: only allowed with "
                                 "controller.sample_period"});
}

// Forward Euler of the filters of eq. (5) decays only for λ T_s < 2: just inside, on and just
// outside the limit (T_s = 1 ms, λ = 1999.9, 2000 and 2000.1 rad/s); zoh and consistent have no
// such limit.
TEST(ScenarioConditions, EulerKinematicDiscretizationNeedsLambdaTimesThePeriodBelowTwo) {
  const std::vector<std::string> euler = {"controller.sample_period=0.001",
                                          "controller.kinematic_discretization=euler"};
  auto with_cutoff = [&](const std::vector<std::string>& base, const char* cutoff) {
    auto o = base;
    o.push_back(std::string("controller.kinematic_filter_cutoff=") + cutoff);
    return o;
  };
  EXPECT_TRUE(problems_of(Text{}.str(), with_cutoff(euler, "1999.9")).empty());
  expect_one_problem_containing(with_cutoff(euler, "2000"),
                                {"controller.kinematic_discretization: euler needs λ T_s < 2",
                                 "= 2000 × 0.001 = 2", "sample_period < 0.001"});
  expect_one_problem_containing(with_cutoff(euler, "2000.1"),
                                {"controller.kinematic_discretization: euler needs λ T_s < 2"});
  for (const char* other : {"zoh", "consistent"}) {
    EXPECT_TRUE(
        problems_of(Text{}.str(),
                    with_cutoff({"controller.sample_period=0.001",
                                 std::string("controller.kinematic_discretization=") + other},
                                "2000.1"))
            .empty())
        << other;
  }
}

// A sample period longer than the run never samples it after t = 0 (`sample_period: 1000`, a
// rate written as a period, ran with 100 % saturation); 1e300 overflowed the decimation T_s / h.
// The edges: T_s = duration is one sample, accepted; just above it and far above, refused.
TEST(ScenarioConditions, SamplePeriodMustNotExceedTheDuration) {
  EXPECT_TRUE(problems_of(Text{}.str(), {"controller.sample_period=20"}).empty());
  expect_one_problem_containing({"controller.sample_period=20.0001"},
                                {"--set controller.sample_period=20.0001: "
                                 "controller.sample_period: must be ≤ simulation.duration = 20 (a "
                                 "longer sample period never samples the run after t = 0; a rate "
                                 "written as a period?), got 20.0001"});
  expect_one_problem_containing(
      {"controller.sample_period=1000"},
      {"controller.sample_period: must be ≤ simulation.duration = 20", "got 1000"});
  expect_one_problem_containing(
      {"controller.sample_period=1e300"},
      {"controller.sample_period: must be ≤ simulation.duration = 20", "got 1e+300"});
  // A duration as huge as the period is refused for its step count instead.
  expect_one_problem_containing(
      {"controller.sample_period=1e300", "simulation.duration=1e300"},
      {"simulation.time_step: simulation.duration / simulation.time_step = 1e+304 steps must be "
       "≤ 2^53"});
}

// The step count, duration / time_step, is an integer of the run loop: at most 2^53 (just
// inside, on, just outside), so that 1e300 s cannot overflow it.
TEST(ScenarioConditions, StepCountIsAtMostTwoToThe53) {
  // h = 1 s, so that the count is the duration, exactly.
  const std::string h = "simulation.time_step=1";
  EXPECT_TRUE(problems_of(Text{}.str(), {h, "simulation.duration=9007199254740991"}).empty());
  EXPECT_TRUE(problems_of(Text{}.str(), {h, "simulation.duration=9007199254740992"}).empty());
  expect_one_problem_containing(
      {h, "simulation.duration=9007199254740994"},
      {"--set simulation.time_step=1: simulation.time_step: simulation.duration / "
       "simulation.time_step = 9.0072e+15 steps must be ≤ 2^53 = 9007199254740992 (the step "
       "index counts in a 64-bit integer and times t = k h must be exact), got time_step 1 for "
       "duration 9007199254740994"});
  expect_one_problem_containing({"simulation.duration=1e300", "simulation.time_step=1e-300"},
                                {"simulation.time_step: simulation.duration / "
                                 "simulation.time_step = inf steps must be ≤ 2^53"});
}

// `sample_delay: 1000000000` allocated a pipeline of 16 GB (or died of std::bad_alloc). The
// delay is fewer than the run's samples (20 s at 1 ms: 20000; 19999 inside, 20000 on the edge
// and refused) and at most 10^6 whatever the run.
TEST(ScenarioConditions, SampleDelayIsShorterThanTheRunAndBounded) {
  const std::string period = "controller.sample_period=0.001";
  EXPECT_TRUE(problems_of(Text{}.str(), {period, "controller.sample_delay=19999"}).empty());
  expect_one_problem_containing(
      {period, "controller.sample_delay=20000"},
      {"--set controller.sample_delay=20000: controller.sample_delay: must be fewer than the "
       "run's 20000 samples (simulation.duration 20 s at controller.sample_period 0.001 s): with "
       "a delay of d samples the torque computed at t_k acts from t_{k+d}, so no torque computed "
       "after t = 0 would ever act; got 20000"});
  // A run that is not a whole number of samples has one more, partial, sample.
  EXPECT_TRUE(
      problems_of(Text{}.str(), {"simulation.duration=0.0025", period, "controller.sample_delay=2"})
          .empty());
  expect_one_problem_containing(
      {"simulation.duration=0.0025", period, "controller.sample_delay=3"},
      {"controller.sample_delay: must be fewer than the run's 3 samples"});
  EXPECT_TRUE(problems_of(Text{}.str(),
                          {"simulation.duration=2000", period, "controller.sample_delay=1000000"})
                  .empty());
  expect_one_problem_containing(
      {"simulation.duration=2000", period, "controller.sample_delay=1000001"},
      {"controller.sample_delay: must be ≤ 1000000 samples (a "
       "computation delay longer than that has no physical meaning; "
       "the delay pipeline holds d + 1 torques), got 1000001"});
  expect_one_problem_containing(
      {period, "controller.sample_delay=1000000000"},
      {"controller.sample_delay: must be ≤ 1000000 samples", "got 1000000000"});
}

// The same rules without YAML: validate() on the parsed (or hand-built) structs names the key,
// the values and the rule, and the loader's line is its message at the key's position.
TEST(Validate, EveryRuleIsCallableWithoutYamlAndIsTheLoadersMessage) {
  const Scenario good = parse_scenario(Text{}.str(), "s.yaml");
  EXPECT_TRUE(validate(good).empty());
  EXPECT_TRUE(validate(good.controller, good.arm.model, good.simulation).empty());
  EXPECT_TRUE(validate(good.arm).empty());
  EXPECT_TRUE(validate(good.simulation).empty());

  Scenario s = good;
  s.controller.derivative_gain = {1.5, 2000.0};  // condition (20): 1.5 ≤ M_d = 2
  s.controller.initial_estimates.dynamic = {0.2, 0.15, 0.1, 30.0, 1.0};
  s.controller.sample_period = 0.001;
  s.controller.sample_delay = 20000;  // the run has 20000 samples
  s.arm.dynamic_parameters = {2.0, 1.0, 1.0, 38.465, 1.825};
  s.simulation.time_step = 30.0;  // longer than the run
  const auto problems = validate(s);
  std::vector<std::string> keys;
  for (const auto& p : problems) keys.push_back(p.key);
  EXPECT_EQ(keys,
            (std::vector<std::string>{
                "arm.dynamic_parameters", "controller.initial_estimates.dynamic",
                "controller.derivative_gain", "simulation.time_step", "controller.sample_period"}))
      << ::testing::PrintToString(keys);
  EXPECT_EQ(problems[2].message,
            "condition (20) min K_D > max M_d does not hold: min K_D = derivative_gain[0] = 1.5 "
            "≤ max M_d = impedance.inertia[0] = 2");
  EXPECT_EQ(problems[2].inputs, (std::vector<std::string>{"controller.derivative_gain",
                                                          "controller.impedance.inertia"}));
  // The loader reports the same message at the key's position.
  const auto loaded = problems_of(Text{}.replace(19, "  derivative_gain: [1.5, 2000.0]"));
  ASSERT_EQ(loaded.size(), 1u);
  EXPECT_EQ(loaded[0], "s.yaml:19:20: controller.derivative_gain: " + problems[2].message);

  // Just inside the delay's edge with a time step of the run's: the delay alone.
  s = good;
  s.controller.sample_period = 0.001;
  s.controller.sample_delay = 19999;
  EXPECT_TRUE(validate(s).empty());
  s.controller.sample_delay = 20000;
  ASSERT_EQ(validate(s).size(), 1u);
  EXPECT_EQ(validate(s)[0].key, "controller.sample_delay");
  s.controller.sample_delay = kMaxSampleDelay + 1;
  s.simulation.duration = 2000.0;
  ASSERT_EQ(validate(s).size(), 1u);
  EXPECT_NE(validate(s)[0].message.find("must be ≤ 1000000 samples"), std::string::npos);
  // A hand-built controller without any of the YAML's defaults: its lists are empty, and the
  // rules that need them say nothing rather than reading past them.
  EXPECT_TRUE(validate(Controller{}, ArmModel::planar2r, good.simulation).empty());
  Sensors sensors;
  sensors.velocity_noise = 0.01;
  EXPECT_TRUE(validate(sensors).empty());
  sensors.joint_velocity = VelocitySensor::difference;
  ASSERT_EQ(validate(sensors).size(), 1u);
  EXPECT_EQ(validate(sensors)[0].key, "sensors.velocity_noise");
  EXPECT_EQ(
      problems_of(Text{}.str(),
                  {"controller.sample_period=0.001", "sensors.joint_velocity=difference",
                   "sensors.velocity_noise=0.01"}),
      (std::vector<std::string>{"--set sensors.velocity_noise=0.01: sensors.velocity_noise: " +
                                validate(sensors)[0].message}));
}

// The schema's per-value checks apply to a scenario in memory too, with the loader's message at
// the element's key; a rule computed from the failing value (condition (20) from M_d) is left
// out. M_d at 0 (on the edge of > 0), just below and just above it.
TEST(Validate, EveryValueCheckAppliesInMemoryWithTheLoadersMessage) {
  const Scenario good = parse_scenario(Text{}.str(), "s.yaml");
  Scenario s = good;
  s.controller.impedance.inertia = {-2.0, 2.0};
  auto problems = validate(s);
  ASSERT_EQ(problems.size(), 1u) << problems.back().key;
  EXPECT_EQ(problems[0].key, "controller.impedance.inertia[0]");
  EXPECT_EQ(problems[0].message, "must be > 0, got -2");
  EXPECT_EQ(problems[0].inputs, (std::vector<std::string>{"controller.impedance.inertia"}));
  const auto loaded = problems_of(Text{}.str(), {"controller.impedance.inertia=[-2.0, 2.0]"});
  ASSERT_EQ(loaded.size(), 1u);
  EXPECT_NE(loaded[0].find("controller.impedance.inertia[0]: " + problems[0].message),
            std::string::npos)
      << loaded[0];
  s.controller.impedance.inertia = {0.0, 2.0};
  ASSERT_EQ(validate(s).size(), 1u);
  EXPECT_EQ(validate(s)[0].message, "must be > 0, got 0");
  s.controller.impedance.inertia = {1e-300, 2.0};
  EXPECT_TRUE(validate(s).empty());
  // An integer, an optional value, a vector of the environment and a non-zero vector.
  s = good;
  s.output.decimation = 0;
  s.controller.tanh_scale = -1.0;
  s.environment = environment::Wall{};
  std::get<environment::Wall>(s.environment).normal.setZero();
  std::get<environment::Wall>(s.environment).stiffness = 5000.0;
  s.controller.impedance.damping = {50.0, 50.0};
  s.controller.impedance.stiffness = {150.0, 150.0};
  problems = validate(s);
  std::vector<std::string> keys;
  for (const auto& p : problems) keys.push_back(p.key + ": " + p.message);
  EXPECT_EQ(keys,
            (std::vector<std::string>{"environment.normal: must be a non-zero vector, got [0, 0]",
                                      "controller.tanh_scale: must be > 0, got -1",
                                      "output.decimation: must be ≥ 1, got 0"}));
}

TEST(ScenarioConditions, WallNormalIsNormalisedAndMustBeNonZero) {
  const std::vector<std::string> wall = {"environment.type=wall",
                                         "environment.point=[0.6, -0.4]",
                                         "environment.normal=[3, 4]",
                                         "environment.stiffness=5000",
                                         "environment.law=bilateral",
                                         "controller.impedance.damping=[50, 50]",
                                         "controller.impedance.stiffness=[150, 150]"};
  const Scenario s = parse_scenario(Text{}.str(), "s.yaml", wall);
  ASSERT_TRUE(std::holds_alternative<environment::Wall>(s.environment));
  const environment::Wall& w = std::get<environment::Wall>(s.environment);
  EXPECT_DOUBLE_EQ(w.normal[0], 0.6);
  EXPECT_DOUBLE_EQ(w.normal[1], 0.8);
  EXPECT_EQ(w.law, environment::ContactLaw::kBilateral);
  EXPECT_EQ(parse_scenario(to_yaml(s), "written"), s);

  std::vector<std::string> zero = wall;
  zero[2] = "environment.normal=[0, 0]";
  EXPECT_EQ(problems_of(Text{}.str(), zero),
            (std::vector<std::string>{"--set environment.normal=[0, 0]: environment.normal: must "
                                      "be a non-zero vector, got [0, 0]"}));
}

// ---- overrides ----

TEST(ScenarioOverrides, OverrideReplacesAFileValue) {
  const Scenario s = parse_scenario(Text{}.str(), "s.yaml",
                                    {"controller.proportional_gain=[1000, 2000.5]",
                                     "simulation.duration=3.5", "arm.saturate_torque=false"});
  EXPECT_EQ(s.controller.proportional_gain, (std::vector<double>{1000.0, 2000.5}));
  EXPECT_EQ(s.simulation.duration, 3.5);
  EXPECT_FALSE(s.arm.saturate_torque);
}

TEST(ScenarioOverrides, LaterOverrideOfTheSameKeyWins) {
  const Scenario s =
      parse_scenario(Text{}.str(), "s.yaml", {"simulation.duration=3", "simulation.duration=4"});
  EXPECT_EQ(s.simulation.duration, 4.0);
}

TEST(ScenarioOverrides, OverridesCanSwitchTheEnvironmentAndAddItsKeys) {
  const Scenario s =
      parse_scenario(Text{}.str(), "s.yaml",
                     {"environment.type=ring", "environment.center=[0.5,-0.4]",
                      "environment.radius=0.24", "environment.stiffness=5000",
                      "environment.law=bilateral", "controller.impedance.damping=[50,50]",
                      "controller.impedance.stiffness=[150,150]", "output.decimation=5"});
  ASSERT_TRUE(std::holds_alternative<environment::Ring>(s.environment));
  const environment::Ring& ring = std::get<environment::Ring>(s.environment);
  EXPECT_EQ(ring.center, (Eigen::Vector2d{0.5, -0.4}));
  EXPECT_EQ(ring.radius, 0.24);
  EXPECT_EQ(ring.law, environment::ContactLaw::kBilateral);
  EXPECT_EQ(s.output.decimation, 5);
  EXPECT_EQ(s.output.compression, 0);
}

TEST(ScenarioOverrides, ErrorsInOverriddenValuesCiteTheOverride) {
  expect_problems(Text{},
                  {"--set controller.proportional_gain=[1, -2]: "
                   "controller.proportional_gain[1]: must be > 0, got -2"},
                  {"controller.proportional_gain=[1, -2]"});
  expect_problems(Text{},
                  {"--set controller.derivitive_gain=3: controller.derivitive_gain: "
                   "unknown key (did you mean 'derivative_gain'?)"},
                  {"controller.derivitive_gain=3"});
  expect_problems(Text{}, {"--set extra.value=1: extra: unknown key"}, {"extra.value=1"});
}

TEST(ScenarioOverrides, MissingKeysAfterSwitchingTypeCiteTheFile) {
  expect_problems(Text{},
                  {"s.yaml:9:1: environment.center: missing required key",
                   "s.yaml:9:1: environment.radius: missing required key",
                   "s.yaml:9:1: environment.stiffness: missing required key",
                   "s.yaml:9:1: environment.law: missing required key",
                   "s.yaml:20:3: controller.impedance.damping: missing required key (required "
                   "when environment.type is ring)",
                   "s.yaml:20:3: controller.impedance.stiffness: missing required key (required "
                   "when environment.type is ring)"},
                  {"environment.type=ring"});
}

TEST(ScenarioOverrides, NullValueRemovesTheKey) {
  const Scenario s = parse_scenario(
      Text{}.str(), "s.yaml",
      {"controller.acceleration_source=exact", "controller.acceleration_filter_time_constant=null",
       "arm.initial.task_position=~", "arm.initial.elbow=", "arm.initial.joint_position=[0.1, 0.2]",
       "no.such.key=null"});
  EXPECT_EQ(s.controller.acceleration_source, control::AccelerationSource::kExact);
  EXPECT_FALSE(s.controller.acceleration_filter_time_constant.has_value());
  EXPECT_EQ(s.arm.initial.joint_position, (std::vector<double>{0.1, 0.2}));
  EXPECT_FALSE(s.arm.initial.task_position.has_value());
  expect_problems(Text{},
                  {"--set simulation.time_step=null: simulation.time_step: missing required key"},
                  {"simulation.time_step=null"});
}

TEST(ScenarioOverrides, MalformedOverridesAreErrors) {
  expect_problems(Text{}, {"--set simulation.duration: expected dotted.key=VALUE, found no '='"},
                  {"simulation.duration"});
  expect_problems(Text{}, {"--set =3: expected dotted.key=VALUE, got an empty or malformed key ''"},
                  {"=3"});
  expect_problems(
      Text{},
      {"--set simulation..duration=3: expected dotted.key=VALUE, got an empty or malformed key "
       "'simulation..duration'"},
      {"simulation..duration=3"});
  expect_problems(Text{},
                  {"--set path.center=[1,: VALUE is not valid YAML: end of sequence flow not "
                   "found"},
                  {"path.center=[1,"});
  expect_problems(Text{}, {"--set path.type.x=1: path.type is not a map, cannot set path.type.x"},
                  {"path.type.x=1"});
}

// ---- the YAML writer ----

TEST(ScenarioYaml, EveryShippedScenarioRoundTripsExactly) {
  const std::filesystem::path configs = std::filesystem::path(AIC_SOURCE_DIR) / "configs";
  std::size_t count = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(configs)) {
    if (!is_scenario_file(entry)) continue;
    SCOPED_TRACE(entry.path().string());
    const Scenario original = load_scenario(entry.path());
    const std::string written = to_yaml(original);
    const Scenario again = parse_scenario(written, "written");
    EXPECT_EQ(again, original) << written;
    EXPECT_EQ(to_yaml(again), written);
    ++count;
  }
  EXPECT_GE(count, 6u);
}

TEST(ScenarioYaml, WrittenScenarioHasEveryKeyExplicit) {
  const std::string written = to_yaml(parse_scenario(Text{}.str(), "s.yaml"));
  for (const char* key :
       {"  model: planar2r", "  friction:", "    enabled: false", "    viscous: [0.0, 0.0]",
        "    joint_velocity: [0.0, 0.0]", "output:", "  decimation: 10", "  compression: 0",
        "  time_step: 1.0e-04", "  duration: 20.0"}) {
    EXPECT_NE(written.find(std::string(key)), std::string::npos) << key << "\n" << written;
  }
}

TEST(ScenarioYaml, DoublesRoundTripBitForBit) {
  const Scenario s =
      parse_scenario(Text{}.str(), "s.yaml",
                     {"path.amplitude=0.1", "simulation.duration=0.30000000000000004",
                      "path.center=[1e-300, -2.2250738585072014e-308]"});
  const Scenario again = parse_scenario(to_yaml(s), "written");
  EXPECT_EQ(again, s);
  EXPECT_EQ(again.simulation.duration, 0.1 + 0.2);
}

}  // namespace
}  // namespace aic::io
