// Loading of the robust adaptation keys (controller.robust_adaptation) and of the Tanh(P)D scale
// (controller.tanh_scale): values, defaults, and every error with its exact message.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "aic/io/scenario.hpp"
#include "scenario_text.hpp"

namespace aic::io {
namespace {

// A valid free-space scenario with projection bounds of θ̂d; line numbers are fixed here.
const std::vector<std::string> kRobust = {
    "arm:",                                                        // 1
    "  kinematic_parameters: [0.45, 0.45]",                        // 2
    "  dynamic_parameters: [2.351, 0.084, 0.102, 38.465, 1.825]",  // 3
    "  torque_limits: [150.0, 15.0]",                              // 4
    "  saturate_torque: true",                                     // 5
    "  initial:",                                                  // 6
    "    task_position: [0.45, -0.45]",                            // 7
    "    elbow: negative",                                         // 8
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
    "  robust_adaptation:",                                        // 32
    "    dynamic_lower_bound: [0.5, 0.0, 0.01, 10.0, 0.1]",        // 33
    "    dynamic_upper_bound: [10.0, 0.5, 1.0, 60.0, 5.0]",        // 34
    "simulation:",                                                 // 35
    "  duration: 20.0",                                            // 36
    "  time_step: 1.0e-4",                                         // 37
};

using Text = scenario_text::Text<kRobust>;
using scenario_text::problems_of;

TEST(RobustAdaptationScenario, BoundsAreReadAndTheOtherOptionsDefaultToOff) {
  const Scenario s = parse_scenario(Text{}.str(), "s.yaml");
  const RobustAdaptation& ra = s.controller.robust_adaptation;
  EXPECT_EQ(ra.dynamic_lower_bound, (std::vector<double>{0.5, 0.0, 0.01, 10.0, 0.1}));
  EXPECT_EQ(ra.dynamic_upper_bound, (std::vector<double>{10.0, 0.5, 1.0, 60.0, 5.0}));
  EXPECT_FALSE(ra.kinematic_lower_bound.has_value());
  EXPECT_FALSE(ra.dynamic_leakage.has_value());
  EXPECT_FALSE(ra.dead_zone.has_value());
  EXPECT_FALSE(s.controller.tanh_scale.has_value());
  // Without the section nothing is set, and the resolved scenario writes no section.
  const Scenario plain = parse_scenario(Text{}.remove(34).remove(33).remove(32).str(), "s.yaml");
  EXPECT_EQ(plain.controller.robust_adaptation, RobustAdaptation{});
  EXPECT_EQ(to_yaml(plain).find("robust_adaptation"), std::string::npos);
}

TEST(RobustAdaptationScenario, EveryKeyRoundTripsThroughTheResolvedScenario) {
  const Scenario s =
      parse_scenario(Text{}.replace(17, "  potential: tanh_pd").str(), "s.yaml",
                     {"controller.robust_adaptation.kinematic_lower_bound=[0.3, 0.3]",
                      "controller.robust_adaptation.kinematic_upper_bound=[0.6, 0.6]",
                      "controller.robust_adaptation.dynamic_leakage=0.001",
                      "controller.robust_adaptation.kinematic_leakage=0.05",
                      "controller.robust_adaptation.dead_zone=2e-4", "controller.tanh_scale=0.01"});
  EXPECT_EQ(s.controller.robust_adaptation.dead_zone, 2e-4);
  EXPECT_EQ(s.controller.tanh_scale, 0.01);
  EXPECT_EQ(parse_scenario(to_yaml(s), "resolved.yaml"), s);
}

TEST(RobustAdaptationScenario, LowerAboveUpperNamesTheComponents) {
  EXPECT_EQ(problems_of(Text{}.replace(33, "    dynamic_lower_bound: [0.5, 0.0, 2.0, 70.0, 0.1]")),
            (std::vector<std::string>{
                "s.yaml:33:26: controller.robust_adaptation.dynamic_lower_bound: must not exceed "
                "controller.robust_adaptation.dynamic_upper_bound: lower[2] = 2 > upper[2] = 1; "
                "lower[3] = 70 > upper[3] = 60"}));
  // Equal bounds are allowed (they hold the estimate), given the initial estimate lies on them.
  EXPECT_TRUE(problems_of(Text{}
                              .replace(33, "    dynamic_lower_bound: [2.0, 0.0, 0.01, 10.0, 0.1]")
                              .replace(34, "    dynamic_upper_bound: [2.0, 0.5, 1.0, 60.0, 5.0]"))
                  .empty());
}

TEST(RobustAdaptationScenario, InitialEstimateOutsideTheBoundsIsAnError) {
  EXPECT_EQ(
      problems_of(Text{}
                      .replace(33, "    dynamic_lower_bound: [2.0000001, 0.0, 0.01, 10.0, 0.1]")
                      .replace(34, "    dynamic_upper_bound: [10.0, 0.5, 1.0, 29.9, 5.0]")),
      (std::vector<std::string>{
          "s.yaml:31:14: controller.initial_estimates.dynamic: must lie within the "
          "projection bounds of controller.robust_adaptation (dynamic_lower_bound, "
          "dynamic_upper_bound): dynamic[0] = 2 outside [2.0000001, 10]; dynamic[3] = 30 "
          "outside [10, 29.9]"}));
  EXPECT_EQ(
      problems_of(Text{}, {"controller.robust_adaptation.kinematic_lower_bound=[0.3, 0.3]",
                           "controller.robust_adaptation.kinematic_upper_bound=[0.6, 0.55]"}),
      (std::vector<std::string>{
          "s.yaml:30:16: controller.initial_estimates.kinematic: must lie within the projection "
          "bounds of controller.robust_adaptation (kinematic_lower_bound, kinematic_upper_bound): "
          "kinematic[1] = 0.6 outside [0.3, 0.55]"}));
  // On a bound is inside.
  EXPECT_TRUE(problems_of(Text{}, {"controller.robust_adaptation.kinematic_lower_bound=[0.5, 0.6]",
                                   "controller.robust_adaptation.kinematic_upper_bound=[0.5, 0.6]"})
                  .empty());
}

TEST(RobustAdaptationScenario, ABoundWithoutItsPairIsAnError) {
  EXPECT_EQ(problems_of(Text{}.remove(34)),
            (std::vector<std::string>{
                "s.yaml:32:3: controller.robust_adaptation.dynamic_upper_bound: missing required "
                "key (required together with controller.robust_adaptation.dynamic_lower_bound)"}));
  EXPECT_EQ(problems_of(Text{}, {"controller.robust_adaptation.kinematic_upper_bound=[1, 1]"}),
            (std::vector<std::string>{
                "s.yaml:32:3: controller.robust_adaptation.kinematic_lower_bound: missing "
                "required key (required together with "
                "controller.robust_adaptation.kinematic_upper_bound)"}));
}

// The leakage is a decay of rate σ Γ_i: forward Euler once a sample resolves it for
// σ Γ_i T_s < 2, RK4 at h for σ Γ_i h < 2.7853; Γ_d[0] = 2000 is the largest gain here.
TEST(RobustAdaptationScenario, LeakageTooFastForTheUpdateIsAnError) {
  const std::string sampled = "controller.sample_period=0.001";
  const std::string dynamic = "    dynamic_leakage: ";
  EXPECT_TRUE(problems_of(Text{}.insert_after(34, dynamic + "0.999999"), {sampled}).empty());
  EXPECT_EQ(problems_of(Text{}.insert_after(34, dynamic + "1.0"), {sampled}),
            (std::vector<std::string>{
                "s.yaml:35:22: controller.robust_adaptation.dynamic_leakage: σ_d Γ_d[0] T_s = 2 "
                "must be < 2 (forward Euler of the sampled controller, T_s = "
                "controller.sample_period): the leakage alone would make the estimate θ̂d[0] "
                "oscillate with a growing amplitude (controller.adaptation.dynamic_gain[0] = "
                "2000); take dynamic_leakage < 1"}));
  EXPECT_EQ(problems_of(Text{}.insert_after(34, dynamic + "1.000001"), {sampled}).size(), 1u);
  // The continuous loop's RK4: 13.9265 is the limit at h = 1e-4.
  EXPECT_TRUE(problems_of(Text{}.insert_after(34, dynamic + "13.9264")).empty());
  const auto rk4 = problems_of(Text{}.insert_after(34, dynamic + "13.9265"));
  ASSERT_EQ(rk4.size(), 1u);
  EXPECT_NE(rk4[0].find("σ_d Γ_d[0] h = 2.7853"), std::string::npos) << rk4[0];
  EXPECT_NE(rk4[0].find(" must be < 2.785293563405282 (RK4 at h = simulation.time_step)"),
            std::string::npos)
      << rk4[0];
  // θ̂k with its own gain (Γ_k = 1.2): just inside and just outside 2 / (1.2 × 0.001).
  const std::string kinematic = "    kinematic_leakage: ";
  EXPECT_TRUE(problems_of(Text{}.insert_after(34, kinematic + "1666.66"), {sampled}).empty());
  const auto k = problems_of(Text{}.insert_after(34, kinematic + "1666.67"), {sampled});
  ASSERT_EQ(k.size(), 1u);
  EXPECT_NE(k[0].find("s.yaml:35:24: controller.robust_adaptation.kinematic_leakage: σ_k Γ_k[0] "
                      "T_s = 2.00000"),
            std::string::npos)
      << k[0];
  // Off (σ = 0) whatever the gain and the period.
  EXPECT_TRUE(problems_of(Text{}.insert_after(34, dynamic + "0"),
                          {sampled, "controller.adaptation.dynamic_gain=[1e12, 1, 1, 1, 1]"})
                  .empty());
}

TEST(RobustAdaptationScenario, NegativeLeakageOrDeadZoneIsAnError) {
  EXPECT_EQ(problems_of(Text{}.insert_after(34, "    dynamic_leakage: -0.1")),
            (std::vector<std::string>{
                "s.yaml:35:22: controller.robust_adaptation.dynamic_leakage: must be ≥ 0, got "
                "-0.1"}));
  EXPECT_EQ(problems_of(Text{}.insert_after(34, "    kinematic_leakage: -1")),
            (std::vector<std::string>{
                "s.yaml:35:24: controller.robust_adaptation.kinematic_leakage: must be ≥ 0, got "
                "-1"}));
  EXPECT_EQ(problems_of(Text{}.insert_after(34, "    dead_zone: -1.0e-3")),
            (std::vector<std::string>{
                "s.yaml:35:16: controller.robust_adaptation.dead_zone: must be ≥ 0, got -0.001"}));
  // Zero is allowed and means off.
  EXPECT_TRUE(problems_of(Text{}.insert_after(34, "    dead_zone: 0")).empty());
  EXPECT_EQ(problems_of(Text{}.insert_after(34, "    dead_zoen: 0.1")),
            (std::vector<std::string>{"s.yaml:35:5: controller.robust_adaptation.dead_zoen: "
                                      "unknown key (did you mean 'dead_zone'?)"}));
}

TEST(RobustAdaptationScenario, TanhScaleIsPositiveAndOnlyForTheTanhPotential) {
  EXPECT_EQ(problems_of(Text{}.insert_after(31, "  tanh_scale: 0.01")),
            (std::vector<std::string>{
                "s.yaml:32:15: controller.tanh_scale: only allowed with controller.potential "
                "tanh_pd"}));
  EXPECT_EQ(
      problems_of(Text{}.replace(17, "  potential: tanh_pd").insert_after(31, "  tanh_scale: 0")),
      (std::vector<std::string>{"s.yaml:32:15: controller.tanh_scale: must be > 0, got 0"}));
  const Scenario s = parse_scenario(
      Text{}.replace(17, "  potential: tanh_pd").insert_after(31, "  tanh_scale: 0.01").str(),
      "s.yaml");
  EXPECT_EQ(s.controller.tanh_scale, 0.01);
}

}  // namespace
}  // namespace aic::io
