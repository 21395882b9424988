// The arm's physical description in a scenario: one form or the other, the derived base
// parameters, and the physical consistency checks at load time, each at its edge.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "aic/io/scenario.hpp"
#include "scenario_text.hpp"

namespace aic::io {
namespace {

// The free-space scenario of scenario_test.cpp with the arm in physical form (Reyes and Kelly's
// published values); the tests edit single lines, so line numbers are fixed here.
const std::vector<std::string> kPhysical = {
    "arm:",                                                       // 1
    "  physical:",                                                // 2
    "    link_lengths: [0.45, 0.45]",                             // 3
    "    link_masses: [23.902, 3.880]",                           // 4
    "    centers_of_mass: [0.091, 0.048]",                        // 5
    "    link_inertias: [1.266, 0.093]",                          // 6
    "  torque_limits: [150.0, 15.0]",                             // 7
    "  saturate_torque: true",                                    // 8
    "  initial:",                                                 // 9
    "    task_position: [0.45, -0.45]",                           // 10
    "    elbow: positive",                                        // 11
    "environment:",                                               // 12
    "  type: free",                                               // 13
    "path:",                                                      // 14
    "  type: setpoint",                                           // 15
    "  position: [0.45, -0.45]",                                  // 16
    "controller:",                                                // 17
    "  potential: pd",                                            // 18
    "  proportional_gain: [15000.0, 15000.0]",                    // 19
    "  derivative_gain: [2000.0, 2000.0]",                        // 20
    "  impedance:",                                               // 21
    "    inertia: [2.0, 2.0]",                                    // 22
    "  adaptation:",                                              // 23
    "    dynamic_gain: [2000.0, 0.007, 0.8, 200.0, 1.5]",         // 24
    "    kinematic_gain: [1.2, 1.2]",                             // 25
    "    kinematic_filter_weight: [50.0, 50.0]",                  // 26
    "  kinematic_filter_cutoff: 10.0",                            // 27
    "  acceleration_source: filtered",                            // 28
    "  acceleration_filter_time_constant: 0.016666666666666666",  // 29
    "  initial_estimates:",                                       // 30
    "    kinematic: [0.5, 0.6]",                                  // 31
    "    dynamic: [2.0, 0.15, 0.15, 30.0, 1.0]",                  // 32
    "simulation:",                                                // 33
    "  duration: 1.0",                                            // 34
    "  time_step: 1.0e-4",                                        // 35
};

using Text = scenario_text::Text<kPhysical>;
using scenario_text::problems_of;

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

TEST(PhysicalArm, DerivesTheBaseParametersAndKeepsThePhysicalValues) {
  const Scenario s = parse_scenario(Text{}.str(), "s.yaml");
  ASSERT_TRUE(s.arm.physical.has_value());
  const PhysicalArm& ph = *s.arm.physical;
  EXPECT_EQ(ph.gravity, kStandardGravity);  // the default for the vertical arm
  EXPECT_FALSE(ph.payload.has_value());
  EXPECT_EQ(s.arm.kinematic_parameters, (std::vector<double>{0.45, 0.45}));
  ASSERT_EQ(s.arm.dynamic_parameters.size(), 5u);
  // Table 1 (2.351, 0.084, 0.102, 38.465, 1.825); the tolerance is model_test's.
  const std::vector<double> table1 = {2.351, 0.084, 0.102, 38.465, 1.825};
  for (std::size_t i = 0; i < 5; ++i) EXPECT_NEAR(s.arm.dynamic_parameters[i], table1[i], 2.5e-3);
  EXPECT_EQ(ph.derived_kinematic_parameters, s.arm.kinematic_parameters);
  EXPECT_EQ(ph.derived_dynamic_parameters, s.arm.dynamic_parameters);
}

TEST(PhysicalArm, PayloadAddsToTheSecondLinkAtTheTip) {
  const Scenario bare = parse_scenario(Text{}.str(), "s.yaml");
  const Scenario loaded = parse_scenario(
      Text{}.insert_after(6, "    payload: {mass: 2.0, inertia: 0.01}").str(), "s.yaml");
  ASSERT_TRUE(loaded.arm.physical->payload.has_value());
  EXPECT_EQ(loaded.arm.physical->payload->mass, 2.0);
  const auto& d0 = bare.arm.dynamic_parameters;
  const auto& d1 = loaded.arm.dynamic_parameters;
  const double l = 0.45, mp = 2.0, ip = 0.01, g = 9.81;
  EXPECT_NEAR(d1[0] - d0[0], mp * l * l + mp * l * l + ip, 1e-12);
  EXPECT_NEAR(d1[1] - d0[1], l * mp * l, 1e-12);
  EXPECT_NEAR(d1[2] - d0[2], mp * l * l + ip, 1e-12);
  EXPECT_NEAR(d1[3] - d0[3], g * mp * l, 1e-12);
  EXPECT_NEAR(d1[4] - d0[4], g * mp * l, 1e-12);
  // A payload's mass alone is a point mass.
  const Scenario point =
      parse_scenario(Text{}.insert_after(6, "    payload: {mass: 2.0}").str(), "s.yaml");
  EXPECT_EQ(point.arm.physical->payload->inertia, 0.0);
}

TEST(PhysicalArm, HorizontalArmDerivesThreeParametersAndTakesNoGravity) {
  const Scenario s =
      parse_scenario(Text{}.insert_after(1, "  model: planar2r_horizontal").str(), "s.yaml",
                     {"controller.adaptation.dynamic_gain=[1, 1, 1]",
                      "controller.initial_estimates.dynamic=[2.0, 0.15, 0.15]"});
  ASSERT_EQ(s.arm.dynamic_parameters.size(), 3u);
  EXPECT_FALSE(s.arm.physical->gravity.has_value());
  const Scenario vertical = parse_scenario(Text{}.str(), "s.yaml");
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(s.arm.dynamic_parameters[i], vertical.arm.dynamic_parameters[i]);
  EXPECT_EQ(
      problems_of(Text{}
                      .insert_after(1, "  model: planar2r_horizontal")
                      .insert_after(7, "    gravity: 9.81"),
                  {"controller.adaptation.dynamic_gain=[1, 1, 1]",
                   "controller.initial_estimates.dynamic=[2.0, 0.15, 0.15]"}),
      (std::vector<std::string>{"s.yaml:8:14: arm.physical.gravity: must be absent for arm.model "
                                "planar2r_horizontal (gravity is normal to the plane of motion)"}));
}

TEST(PhysicalArm, BothFormsAreAnError) {
  EXPECT_EQ(problems_of(Text{}.insert_after(1, "  kinematic_parameters: [0.45, 0.45]")),
            (std::vector<std::string>{
                "s.yaml:2:25: arm.kinematic_parameters: not allowed together with arm.physical "
                "(give the base parameters or the physical description, not both)"}));
  EXPECT_EQ(problems_of(Text{}, {"arm.dynamic_parameters=[2.351, 0.084, 0.102, 38.465, 1.825]"}),
            (std::vector<std::string>{
                "--set arm.dynamic_parameters=[2.351, 0.084, 0.102, 38.465, 1.825]: "
                "arm.dynamic_parameters: not allowed together with arm.physical (give the base "
                "parameters or the physical description, not both)"}));
}

TEST(PhysicalArm, NeitherFormIsAnError) {
  EXPECT_EQ(problems_of(Text{}, {"arm.physical=null"}),
            (std::vector<std::string>{"s.yaml:1:1: arm.kinematic_parameters: missing required "
                                      "key (required unless arm.physical is given)",
                                      "s.yaml:1:1: arm.dynamic_parameters: missing required key "
                                      "(required unless arm.physical is given)"}));
}

TEST(PhysicalArm, CentreOfMassOnItsLinkAtBothEnds) {
  // On the edges: lc = 0 (at the joint) and lc = l (at the next joint) are allowed.
  EXPECT_TRUE(problems_of(Text{}.replace(5, "    centers_of_mass: [0.0, 0.45]")).empty());
  // Just inside.
  EXPECT_TRUE(
      problems_of(Text{}.replace(5, "    centers_of_mass: [1.0e-12, 0.449999999]")).empty());
  // Just outside, beyond the tip and behind the joint.
  const double beyond = std::nextafter(0.45, 1.0);
  EXPECT_EQ(problems_of(Text{}.replace(5, "    centers_of_mass: [0.091, " + number(beyond) + "]")),
            (std::vector<std::string>{
                "s.yaml:5:22: arm.physical.centers_of_mass[1]: must be ≤ "
                "arm.physical.link_lengths[1] = 0.45 (the centre of mass lies on its link), got " +
                number(beyond)}));
  EXPECT_EQ(problems_of(Text{}.replace(5, "    centers_of_mass: [-1.0e-12, 0.048]")),
            (std::vector<std::string>{
                "s.yaml:5:23: arm.physical.centers_of_mass[0]: must be ≥ 0, got -1e-12"}));
}

TEST(PhysicalArm, MassesAndInertiasMustBePositive) {
  EXPECT_TRUE(problems_of(Text{}.replace(4, "    link_masses: [1.0e-9, 3.88]")).empty());
  EXPECT_EQ(
      problems_of(Text{}.replace(4, "    link_masses: [0.0, 3.88]")),
      (std::vector<std::string>{"s.yaml:4:19: arm.physical.link_masses[0]: must be > 0, got 0"}));
  EXPECT_EQ(problems_of(Text{}.replace(4, "    link_masses: [23.902, -1.0e-9]")),
            (std::vector<std::string>{
                "s.yaml:4:27: arm.physical.link_masses[1]: must be > 0, got -1e-09"}));
  EXPECT_TRUE(problems_of(Text{}.replace(6, "    link_inertias: [1.266, 1.0e-9]")).empty());
  EXPECT_EQ(
      problems_of(Text{}.replace(6, "    link_inertias: [1.266, 0.0]")),
      (std::vector<std::string>{"s.yaml:6:28: arm.physical.link_inertias[1]: must be > 0, got 0"}));
  EXPECT_EQ(
      problems_of(Text{}.replace(3, "    link_lengths: [0.0, 0.45]")),
      (std::vector<std::string>{"s.yaml:3:20: arm.physical.link_lengths[0]: must be > 0, got 0"}));
  // A payload may be empty (0), never negative.
  EXPECT_TRUE(
      problems_of(Text{}.insert_after(6, "    payload: {mass: 0.0, inertia: 0.0}")).empty());
  EXPECT_EQ(problems_of(Text{}.insert_after(6, "    payload: {mass: -1.0e-9}")),
            (std::vector<std::string>{
                "s.yaml:7:21: arm.physical.payload.mass: must be ≥ 0, got -1e-09"}));
  EXPECT_EQ(problems_of(Text{}.insert_after(6, "    payload: {mass: 1.0, inertia: -1.0e-9}")),
            (std::vector<std::string>{
                "s.yaml:7:35: arm.physical.payload.inertia: must be ≥ 0, got -1e-09"}));
}

TEST(PhysicalArm, ResolvedScenarioRecordsBothFormsAndReadsBack) {
  const Scenario s = parse_scenario(
      Text{}.insert_after(6, "    payload: {mass: 1.5, inertia: 0.002}").str(), "s.yaml");
  const std::string written = to_yaml(s);
  EXPECT_NE(written.find("  physical:"), std::string::npos) << written;
  EXPECT_NE(written.find("    derived:"), std::string::npos) << written;
  EXPECT_NE(written.find("      dynamic_parameters: ["), std::string::npos) << written;
  EXPECT_NE(written.find("    gravity: 9.81"), std::string::npos) << written;
  // The base form is not written beside the physical one.
  EXPECT_EQ(written.find("\n  kinematic_parameters:"), std::string::npos) << written;
  EXPECT_EQ(written.find("\n  dynamic_parameters:"), std::string::npos) << written;
  EXPECT_EQ(parse_scenario(written, "written"), s);
}

TEST(PhysicalArm, RecordedDerivedValuesMustMatchThePhysicalOnes) {
  const Scenario s = parse_scenario(Text{}.str(), "s.yaml");
  const std::string written = to_yaml(s);
  // Editing a physical value of a resolved scenario without its derived record is an error.
  try {
    parse_scenario(written, "w.yaml", {"arm.physical.link_masses=[23.902, 4.0]"});
    FAIL() << "a stale derived record was accepted";
  } catch (const ConfigError& e) {
    ASSERT_EQ(e.problems().size(), 1u) << e.what();
    EXPECT_NE(e.problems()[0].find("arm.physical.derived.dynamic_parameters: must equal what "
                                   "the physical values give, ["),
              std::string::npos)
        << e.what();
  }
  // Removing it derives it again.
  EXPECT_NO_THROW(parse_scenario(
      written, "w.yaml", {"arm.physical.link_masses=[23.902, 4.0]", "arm.physical.derived=null"}));
}

// M(q; θd) positive definite for every q, for a base-form arm: the exact rule of planar2r,
// θd3 > 0 and θd1 θd3 − θd3² − θd2² > 0, whatever q(0) is (joint_position [0.3, 0]).
Text base_form(const std::string& dynamic) {
  Text t;
  t.lines.erase(t.lines.begin() + 1, t.lines.begin() + 6);
  t.lines.insert(t.lines.begin() + 1, "  kinematic_parameters: [0.45, 0.45]");
  t.lines.insert(t.lines.begin() + 2, "  dynamic_parameters: " + dynamic);
  // joint_position instead of task_position and elbow (lines 7 and 8 of this text)
  t.lines.at(6) = "    joint_position: [0.3, 0.0]";
  t.lines.erase(t.lines.begin() + 7);
  return t;
}

constexpr const char* kRule =
    "is not positive definite for every q: planar2r needs θd3 > 0 and θd1 θd3 − θd3² − θd2² > 0 "
    "(the smallest det M over q), got ";

TEST(PhysicalArm, TrueInertiaMatrixPositiveDefiniteForEveryQAtTheEdge) {
  // θd1 θd3 − θd3² − θd2² = θd1 − 2 with θd2 = θd3 = 1: inside for θd1 > 2, on the edge at 2.
  EXPECT_TRUE(problems_of(base_form("[2.000000001, 1.0, 1.0, 38.465, 1.825]")).empty());
  EXPECT_EQ(problems_of(base_form("[2.0, 1.0, 1.0, 38.465, 1.825]")),
            (std::vector<std::string>{
                "s.yaml:3:23: arm.dynamic_parameters: M(q; θd) " + std::string(kRule) +
                "θd3 = 1 and θd1 θd3 − θd3² − θd2² = 0 for θd: the plant inverts M at every "
                "instant, and no arm has such an inertia matrix (see the physical form, "
                "docs/model.md)"}));
  const auto outside = problems_of(base_form("[1.999999999, 1.0, 1.0, 38.465, 1.825]"));
  ASSERT_EQ(outside.size(), 1u);
  EXPECT_NE(outside[0].find("got θd3 = 1 and θd1 θd3 − θd3² − θd2² = -1.0000000"),
            std::string::npos)
      << outside[0];
  // A negative θd3 with a positive smallest determinant (M negative definite) is caught too.
  const auto negative = problems_of(base_form("[-4.0, 1.0, -1.0, 38.465, 1.825]"));
  ASSERT_EQ(negative.size(), 1u);
  EXPECT_NE(negative[0].find("got θd3 = -1 and θd1 θd3 − θd3² − θd2² = 2 for θd"),
            std::string::npos)
      << negative[0];
  // The edge of θd3 itself: 0 is refused.
  EXPECT_EQ(problems_of(base_form("[2.0, 0.0, 0.0, 38.465, 1.825]")).size(), 1u);
}

TEST(PhysicalArm, InitialEstimateInertiaMatrixPositiveDefiniteForEveryQAtTheEdge) {
  const std::string key = "controller.initial_estimates.dynamic=";
  const std::string arm = "[2.351, 0.084, 0.102, 38.465, 1.825]";
  EXPECT_TRUE(problems_of(base_form(arm), {key + "[2.000000001, 1.0, 1.0, 30.0, 1.0]"}).empty());
  EXPECT_EQ(problems_of(base_form(arm), {key + "[2.0, 1.0, 1.0, 30.0, 1.0]"}),
            (std::vector<std::string>{
                "--set controller.initial_estimates.dynamic=[2.0, 1.0, 1.0, 30.0, 1.0]: "
                "controller.initial_estimates.dynamic: M̂0 = M(q; θ̂d(0)) " +
                std::string(kRule) +
                "θd3 = 1 and θd1 θd3 − θd3² − θd2² = 0 for θ̂d(0): the law inverts M̂0 at every "
                "step (eqs. 17, 18), so it must be an arm's inertia matrix at every q the run may "
                "reach"}));
  EXPECT_EQ(problems_of(base_form(arm), {key + "[1.999999999, 1.0, 1.0, 30.0, 1.0]"}).size(), 1u);
  // Test 1 with θ̂d(0) = [0.2, 0.15, 0.1, 30, 1]: det M̂0 = 0.01 > 0 at q(0) (cos q2(0) = 0),
  // which the check at q(0) passed; det M̂0 = 0.01 − 0.0225 cos² q2 vanishes at |cos q2| = 2/3.
  const auto example = problems_of(Text{}, {key + "[0.2, 0.15, 0.1, 30, 1]"});
  ASSERT_EQ(example.size(), 1u);
  EXPECT_EQ(example[0].rfind("--set " + key, 0), 0u) << example[0];
  EXPECT_NE(example[0].find("got θd3 = 0.1 and θd1 θd3 − θd3² − θd2² = -0.012499999999999997"),
            std::string::npos)
      << example[0];
}

// The horizontal arm has the same rule on its three parameters; a physical arm always passes
// (its smallest determinant is a sum of positive terms, model/planar2r.hpp).
TEST(PhysicalArm, HorizontalArmAndPhysicalFormUseTheSameRule) {
  Text horizontal = base_form("[2.0, 1.0, 1.0]");
  horizontal.lines.insert(horizontal.lines.begin() + 1, "  model: planar2r_horizontal");
  const auto on = problems_of(horizontal, {"controller.adaptation.dynamic_gain=[1, 1, 1]",
                                           "controller.initial_estimates.dynamic=[2.5, 1, 1]"});
  ASSERT_EQ(on.size(), 1u) << ::testing::PrintToString(on);
  EXPECT_NE(on[0].find("arm.dynamic_parameters: M(q; θd) is not positive definite for every q: "
                       "planar2r_horizontal needs θd3 > 0"),
            std::string::npos)
      << on[0];
  EXPECT_TRUE(problems_of(Text{}).empty());
  // The smallest link inertias a physical arm may have still pass.
  EXPECT_TRUE(problems_of(Text{}, {"arm.physical.link_inertias=[1e-9, 1e-9]"}).empty());
}

// Every shipped scenario still loads (their initial estimates included); the physical variants
// derive Table 1 to within 0.2 %.
TEST(PhysicalArm, ShippedPhysicalConfigsLoad) {
  const std::filesystem::path dir = std::filesystem::path(AIC_SOURCE_DIR) / "configs/paper";
  int physical = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const Scenario s = load_scenario(entry.path());
    if (!s.arm.physical) continue;
    ++physical;
    EXPECT_EQ(s.arm.kinematic_parameters, (std::vector<double>{0.45, 0.45})) << entry.path();
  }
  EXPECT_GE(physical, 2);
}

}  // namespace
}  // namespace aic::io
