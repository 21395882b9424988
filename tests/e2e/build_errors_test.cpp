// The runner's own check of a scenario's list lengths (runner::fixed_vector), for a Scenario that
// did not come through the loader: a clear io::ConfigError naming the key, never the
// std::out_of_range of a vector's at() nor a silently dropped extra value. The loader rejects
// every such length first, so this is reached only through the library.
#include <gtest/gtest.h>

#include "aic/io/scenario.hpp"
#include "aic/runner/runner.hpp"
#include "e2e_support.hpp"

namespace {

using namespace e2e;

aic::io::Scenario test1() {
  return aic::io::load_scenario(config("configs/paper/test1_unconstrained.yaml"), {});
}

std::vector<std::string> problems_of_check(const aic::io::Scenario& s) {
  try {
    aic::runner::check_scenario(s);
  } catch (const aic::io::ConfigError& e) {
    return e.problems();
  }
  return {};
}

TEST(RunnerBuild, ListLengthsJustRightPassOneShortOrOneLongAreConfigErrorsNamingTheKey) {
  const auto good = test1();
  EXPECT_EQ(problems_of_check(good), std::vector<std::string>{});

  auto s = good;
  s.arm.kinematic_parameters.pop_back();
  EXPECT_EQ(problems_of_check(s),
            std::vector<std::string>{
                "arm.kinematic_parameters: expected a list of 2 numbers, got 1 values"});
  s = good;
  s.controller.initial_estimates.dynamic.push_back(1.0);
  EXPECT_EQ(
      problems_of_check(s),
      std::vector<std::string>{
          "controller.initial_estimates.dynamic: expected a list of 5 numbers, got 6 values"});
  s = good;
  s.controller.proportional_gain.clear();
  EXPECT_EQ(problems_of_check(s),
            std::vector<std::string>{
                "controller.proportional_gain: expected a list of 2 numbers, got 0 values"});
}

// run_scenario checks the lists it reads itself before it creates the trace file.
TEST(RunnerBuild, AShortInitialVelocityIsAConfigErrorBeforeAnyFileExists) {
  const auto dir = temp_dir("runner-build");
  auto s = test1();
  s.arm.initial.joint_velocity = {0.0};
  try {
    aic::runner::run_scenario(s, dir / "out.h5", nullptr, nullptr);
    ADD_FAILURE() << "no error";
  } catch (const aic::io::ConfigError& e) {
    EXPECT_EQ(e.problems(), std::vector<std::string>{"arm.initial.joint_velocity: expected a list "
                                                     "of 2 numbers, got 1 values"});
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

// A value the loader would refuse (M_d < 0) is refused by the runner too, before any file exists
// and before any step: never a "completed" run from a negative inertia.
TEST(RunnerBuild, AValueFailingItsCheckIsAConfigErrorOfEveryRunner) {
  const auto dir = temp_dir("runner-values");
  auto s = test1();
  s.controller.impedance.inertia = {-2.0, 2.0};
  const std::vector<std::string> expected{"controller.impedance.inertia[0]: must be > 0, got -2"};
  EXPECT_EQ(problems_of_check(s), expected);
  try {
    aic::runner::run_scenario(s, dir / "out.h5", nullptr, nullptr);
    ADD_FAILURE() << "no error";
  } catch (const aic::io::ConfigError& e) {
    EXPECT_EQ(e.problems(), expected);
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
