// Validation at every entry: control::validate of the controller's parameters names the field
// and the rule; the controller (so every loop, the sampled and the stepped controller) refuses
// parameters that fail it; runner::run, run_scenario, check_scenario and run_scenarios refuse a
// scenario built or edited in code that fails it, before any run starts and before any file.
// M_d just below, on and just above 0, and NaN.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "aic/control/stepped_controller.hpp"
#include "aic/io/scenario.hpp"
#include "aic/model/planar2r.hpp"
#include "aic/runner/batch.hpp"
#include "aic/runner/runner.hpp"
#include "aic/simulation/closed_loop.hpp"
#include "aic/simulation/paper_tests.hpp"

namespace {

namespace fs = std::filesystem;
using Arm = aic::model::Planar2R;
using Controller = aic::control::AdaptiveImpedanceController<Arm>;

constexpr double kTiny = std::numeric_limits<double>::denorm_min();
const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> fields(const std::vector<aic::control::ParameterProblem>& problems) {
  std::vector<std::string> out;
  for (const auto& p : problems) out.push_back(p.field + ": " + p.message);
  return out;
}

TEST(ParameterValidation, DesiredInertiaBelowOnAndAboveZeroAndNaN) {
  auto p = aic::simulation::paper::test1_controller();
  EXPECT_TRUE(aic::control::validate(p).empty());
  const std::vector<std::pair<double, std::string>> refused = {
      {-kTiny, "controller.impedance.inertia[0]: must be > 0, got -5e-324"},
      {-0.0, "controller.impedance.inertia[0]: must be > 0, got -0"},
      {0.0, "controller.impedance.inertia[0]: must be > 0, got 0"},
      {-2.0, "controller.impedance.inertia[0]: must be > 0, got -2"},
      {kNaN, "controller.impedance.inertia[0]: must be a finite number, got nan"}};
  for (const auto& [value, message] : refused) {
    p.impedance_inertia[0] = value;
    EXPECT_EQ(fields(aic::control::validate(p)), std::vector<std::string>{message}) << value;
    EXPECT_THROW(Controller{p}, aic::control::InvalidParameters) << value;
    EXPECT_THROW(aic::control::require_valid(p), aic::control::InvalidParameters) << value;
  }
  p.impedance_inertia[0] = kTiny;  // just above 0: valid (condition (20) is the scenario's)
  EXPECT_TRUE(aic::control::validate(p).empty());
  EXPECT_NO_THROW(Controller{p});
}

TEST(ParameterValidation, EveryValueMustBeFiniteAndEachRuleNamesItsField) {
  auto p = aic::simulation::paper::test1_controller();
  p.kinematic_filter_cutoff = 0.0;
  p.acceleration_filter_time_constant = -1.0;
  p.tanh_scale = std::numeric_limits<double>::infinity();
  p.derivative_gain[1] = -1e-9;
  p.dynamic_adaptation_gain[4] = kNaN;
  p.initial_kinematic_estimate[1] = kNaN;
  p.robust.dead_zone = -kTiny;
  EXPECT_EQ(fields(aic::control::validate(p)),
            (std::vector<std::string>{
                "controller.derivative_gain[1]: must be ≥ 0, got -1e-09",
                "controller.adaptation.dynamic_gain[4]: must be a finite number, got nan",
                "controller.kinematic_filter_cutoff: must be > 0, got 0",
                "controller.acceleration_filter_time_constant: must be > 0, got -1",
                "controller.tanh_scale: must be a finite number, got inf",
                "controller.initial_estimates.kinematic[1]: must be a finite number, got nan",
                "controller.robust_adaptation.dead_zone: must be ≥ 0, got -5e-324"}));
  try {
    Controller c(p);
    FAIL() << "constructed";
  } catch (const aic::control::InvalidParameters& e) {
    EXPECT_EQ(e.problems().size(), 7u);
    EXPECT_NE(std::string(e.what()).find("controller.tanh_scale: must be a finite number"),
              std::string::npos);
  }
}

TEST(ParameterValidation, NoLoopAndNoSteppedControllerStartFromParametersThatFail) {
  auto p = aic::simulation::paper::test1_controller();
  p.impedance_inertia[1] = 0.0;
  using Loop = aic::simulation::ClosedLoop<Arm>;
  EXPECT_THROW(Loop(aic::simulation::paper::plant(), p, aic::environment::FreeSpace{},
                    aic::simulation::paper::test1_path()),
               aic::control::InvalidParameters);
  // The stepped controller is made from a controller, which cannot be made from them.
  auto make_stepped = [&] {
    aic::control::SteppedController<Arm> stepped(Controller(p), 1e-3, Arm::TaskVector(0.5, 0.5),
                                                 Arm::JointVector(0.3, -1.0),
                                                 Arm::JointVector::Zero());
  };
  EXPECT_THROW(make_stepped(), aic::control::InvalidParameters);
}

aic::io::Scenario test1() {
  return aic::io::load_scenario(fs::path(AIC_SOURCE_DIR) / "configs/paper/test1_unconstrained.yaml",
                                {"simulation.duration=0.05"});
}

void expect_refused(const aic::io::Scenario& s, const std::string& problem) {
  const fs::path out = fs::temp_directory_path() / "aic_parameter_validation_test.h5";
  fs::remove(out);
  auto names_it = [&](const aic::io::ConfigError& e) {
    bool found = false;
    for (const auto& p : e.problems()) found = found || p.rfind(problem, 0) == 0;
    EXPECT_TRUE(found) << e.what();
  };
  try {
    aic::runner::RunRequest request;
    request.output = out;
    (void)aic::runner::run(s, request);
    ADD_FAILURE() << "runner::run ran";
  } catch (const aic::io::ConfigError& e) {
    names_it(e);
  }
  try {
    (void)aic::runner::run_scenario(s, out, nullptr, nullptr);
    ADD_FAILURE() << "run_scenario ran";
  } catch (const aic::io::ConfigError& e) {
    names_it(e);
  }
  try {
    aic::runner::check_scenario(s);
    ADD_FAILURE() << "check_scenario accepted it";
  } catch (const aic::io::ConfigError& e) {
    names_it(e);
  }
  EXPECT_FALSE(fs::exists(out));
  std::vector<aic::runner::ScenarioOutcome> outcomes;
  aic::runner::run_scenarios(
      {s, test1()}, 2, nullptr,
      [&](std::size_t, aic::runner::ScenarioOutcome&& o) { outcomes.push_back(std::move(o)); });
  ASSERT_EQ(outcomes.size(), 2u);
  int refused = 0;
  for (const auto& o : outcomes) {
    if (o.status != "config_error") continue;
    ++refused;
    EXPECT_FALSE(o.started);
    EXPECT_NE(o.message.find(problem), std::string::npos) << o.message;
  }
  EXPECT_EQ(refused, 1);
}

TEST(ParameterValidation, EveryRunnerEntryRefusesAScenarioEditedInCode) {
  for (const double value : {-kTiny, 0.0, kNaN}) {
    auto s = test1();
    s.controller.impedance.inertia[0] = value;
    expect_refused(s, "controller.impedance.inertia[0]: must be");
  }
  auto s = test1();
  s.controller.impedance.inertia[0] = kTiny;  // passes the law's check; the scenario's (20) too
  EXPECT_NO_THROW(aic::runner::check_scenario(s));
  // A NaN in a list the law reads.
  s = test1();
  s.controller.initial_estimates.kinematic[1] = kNaN;
  expect_refused(s, "controller.initial_estimates.kinematic[");
}

TEST(ParameterValidation, RunScenariosRunsEachInMemoryAndStopsWhenAsked) {
  const auto s = test1();
  const aic::runner::RunOutput alone = aic::runner::run(s, {});
  std::vector<aic::runner::ScenarioOutcome> outcomes(3);
  const std::size_t ran = aic::runner::run_scenarios(
      {s, s, s}, 2, nullptr,
      [&](std::size_t i, aic::runner::ScenarioOutcome&& o) { outcomes[i] = std::move(o); });
  EXPECT_EQ(ran, 3u);
  for (const auto& o : outcomes) {
    EXPECT_EQ(o.status, "completed");
    EXPECT_EQ(o.result.steps, alone.result.steps);
    EXPECT_EQ(o.result.final_time, alone.result.final_time);
  }
  std::atomic<bool> stop{true};
  EXPECT_EQ(aic::runner::run_scenarios({s, s}, 2, &stop, nullptr), 0u);
}

}  // namespace
