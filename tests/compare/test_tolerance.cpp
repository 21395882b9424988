#include <gtest/gtest.h>

#include <fstream>

#include "aic/compare/error.hpp"
#include "aic/compare/tolerance.hpp"
#include "trace_writer.hpp"

namespace aic::compare {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    (void)parse_tolerance_yaml(yaml, "tol.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Glob, SingleStarStaysWithinOnePathLevel) {
  EXPECT_TRUE(glob_match("/estimate/*", "/estimate/kinematic"));
  EXPECT_TRUE(glob_match("/estimate/*", "/estimate/"));
  EXPECT_FALSE(glob_match("/estimate/*", "/estimate/a/b"));
  EXPECT_FALSE(glob_match("/*", "/joint/position"));
  EXPECT_TRUE(glob_match("/*/position", "/joint/position"));
  EXPECT_TRUE(glob_match("/*/position", "/task/position"));
  EXPECT_FALSE(glob_match("/*/position", "/task/desired"));
  EXPECT_TRUE(glob_match("/control/torque*", "/control/torque_command"));
  EXPECT_FALSE(glob_match("/control/torque*", "/control/tor"));
}

TEST(Glob, DoubleStarCrossesLevels) {
  EXPECT_TRUE(glob_match("/**", "/joint/position"));
  EXPECT_TRUE(glob_match("/**/V", "/lyapunov/V"));
  EXPECT_TRUE(glob_match("/**/V", "/a/b/c/V"));
  EXPECT_FALSE(glob_match("/**/V", "/lyapunov/W"));
}

TEST(Glob, QuestionMarkMatchesOneCharacterButNotSlash) {
  EXPECT_TRUE(glob_match("/lyapunov/?", "/lyapunov/V"));
  EXPECT_FALSE(glob_match("/lyapunov/?", "/lyapunov/VV"));
  EXPECT_FALSE(glob_match("/a?b", "/a/b"));
}

TEST(Glob, LiteralPatternMatchesOnlyItself) {
  EXPECT_TRUE(glob_match("/joint/position", "/joint/position"));
  EXPECT_FALSE(glob_match("/joint/position", "/joint/positions"));
  EXPECT_FALSE(glob_match("/joint/position", "/joint/positio"));
}

TEST(ToleranceSet, FirstMatchingRuleWinsInOrder) {
  ToleranceSet set;
  set.fallback = {1.0, 0.0, 0.0};
  set.rules = {{"/estimate/kinematic", {2.0, std::nullopt, std::nullopt}, "a"},
               {"/estimate/*", {3.0, 0.5, std::nullopt}, "b"},
               {"/**", {4.0, std::nullopt, 0.1}, "c"}};
  EXPECT_EQ(set.find_rule("/estimate/kinematic"), 0u);
  EXPECT_EQ(set.find_rule("/estimate/dynamic"), 1u);
  EXPECT_EQ(set.find_rule("/joint/position"), 2u);
  EXPECT_DOUBLE_EQ(set.resolve("/estimate/kinematic").absolute, 2.0);
  EXPECT_DOUBLE_EQ(set.resolve("/estimate/dynamic").absolute, 3.0);
  EXPECT_DOUBLE_EQ(set.resolve("/estimate/dynamic").relative, 0.5);
  EXPECT_DOUBLE_EQ(set.resolve("/joint/position").time, 0.1);
}

TEST(ToleranceSet, UnsetRuleFieldsInheritTheDefault) {
  ToleranceSet set;
  set.fallback = {1e-3, 1e-4, 0.02};
  set.rules = {{"/joint/*", {std::nullopt, 0.5, std::nullopt}, "a"}};
  const Tolerance t = set.resolve("/joint/velocity");
  EXPECT_DOUBLE_EQ(t.absolute, 1e-3);
  EXPECT_DOUBLE_EQ(t.relative, 0.5);
  EXPECT_DOUBLE_EQ(t.time, 0.02);
  const Tolerance d = set.resolve("/task/position");
  EXPECT_DOUBLE_EQ(d.relative, 1e-4);
}

TEST(CombineTolerances, OptionRulesComeBeforeFileRulesAndOptionDefaultOverridesFileDefault) {
  const ToleranceFile file = parse_tolerance_yaml(
      "default:\n  atol: 0.1\n  rtol: 0.2\ndatasets:\n  - pattern: /error/*\n    atol: 5\n",
      "tol.yaml");
  TolerancePatch option_default;
  option_default.relative = 0.3;
  const ToleranceRule option_rule = parse_tolerance_rule("/error/tracking=7,0");
  const ToleranceSet set = combine_tolerances(&file, option_default, {option_rule});
  EXPECT_DOUBLE_EQ(set.fallback.absolute, 0.1);                     // from the file
  EXPECT_DOUBLE_EQ(set.fallback.relative, 0.3);                     // option over file
  EXPECT_DOUBLE_EQ(set.fallback.time, kDefaultTolerance.time);      // built-in
  EXPECT_DOUBLE_EQ(set.resolve("/error/tracking").absolute, 7.0);   // option rule first
  EXPECT_DOUBLE_EQ(set.resolve("/error/impedance").absolute, 5.0);  // then the file's rule
  EXPECT_DOUBLE_EQ(set.resolve("/error/impedance").relative, 0.3);  // inherited default
}

TEST(CombineTolerances, WithoutAnySourceTheBuiltInDefaultApplies) {
  const ToleranceSet set = combine_tolerances(nullptr, {}, {});
  EXPECT_DOUBLE_EQ(set.fallback.absolute, 1e-9);
  EXPECT_DOUBLE_EQ(set.fallback.relative, 1e-6);
  EXPECT_DOUBLE_EQ(set.fallback.time, 0.0);
  EXPECT_TRUE(set.rules.empty());
}

TEST(ToleranceFile, ParsesDefaultAndRulesInFileOrder) {
  const ToleranceFile file = parse_tolerance_yaml(
      "default:\n"
      "  atol: 1.0e-6\n"
      "  rtol: 1.0e-5\n"
      "  time_tolerance: 0\n"
      "datasets:\n"
      "  - pattern: /estimate/*\n"
      "    atol: 1.0e-4\n"
      "  - pattern: /contact/force\n"
      "    rtol: 0.01\n"
      "    time_tolerance: 2.0e-4\n",
      "tol.yaml");
  EXPECT_DOUBLE_EQ(*file.default_values.absolute, 1e-6);
  EXPECT_DOUBLE_EQ(*file.default_values.relative, 1e-5);
  EXPECT_DOUBLE_EQ(*file.default_values.time, 0.0);
  ASSERT_EQ(file.rules.size(), 2u);
  EXPECT_EQ(file.rules[0].pattern, "/estimate/*");
  EXPECT_DOUBLE_EQ(*file.rules[0].values.absolute, 1e-4);
  EXPECT_FALSE(file.rules[0].values.relative.has_value());
  EXPECT_EQ(file.rules[0].origin, "tol.yaml:6:5");
  EXPECT_EQ(file.rules[1].pattern, "/contact/force");
  EXPECT_DOUBLE_EQ(*file.rules[1].values.time, 2e-4);
}

TEST(ToleranceFile, EmptyFileSetsNothing) {
  const ToleranceFile file = parse_tolerance_yaml("# nothing\n", "tol.yaml");
  EXPECT_FALSE(file.default_values.absolute.has_value());
  EXPECT_TRUE(file.rules.empty());
}

TEST(ToleranceFile, UnknownTopLevelKeyIsAnErrorWithLineAndColumn) {
  EXPECT_EQ(error_of("default:\n  atol: 1\ntolerances: 3\n"),
            "tol.yaml:3:1: unknown key 'tolerances' (expected one of: default, datasets)");
}

TEST(ToleranceFile, UnknownKeyInARuleIsAnErrorWithLineAndColumn) {
  EXPECT_EQ(error_of("datasets:\n  - pattern: /a\n    atoll: 1\n"),
            "tol.yaml:3:5: datasets[0]: unknown key 'atoll' (expected one of: pattern, atol, "
            "rtol, time_tolerance)");
}

TEST(ToleranceFile, UnknownKeyInDefaultIsAnError) {
  EXPECT_EQ(error_of("default:\n  pattern: /a\n"),
            "tol.yaml:2:3: default: unknown key 'pattern' (expected one of: atol, rtol, "
            "time_tolerance)");
}

TEST(ToleranceFile, NegativeToleranceIsAnError) {
  EXPECT_EQ(error_of("default:\n  rtol: -1e-3\n"),
            "tol.yaml:2:9: default.rtol: '-1e-3' must be a finite number >= 0");
}

TEST(ToleranceFile, NonNumericToleranceIsAnError) {
  EXPECT_EQ(error_of("datasets:\n  - pattern: /a\n    atol: small\n"),
            "tol.yaml:3:11: datasets[0].atol: 'small' is not a number");
  EXPECT_EQ(error_of("default:\n  atol: 1e-3x\n"),
            "tol.yaml:2:9: default.atol: '1e-3x' is not a number");
  EXPECT_EQ(error_of("default:\n  atol: .inf\n"),
            "tol.yaml:2:9: default.atol: '.inf' is not a number");
}

TEST(ToleranceFile, MissingValueIsAnError) {
  EXPECT_EQ(error_of("default:\n  atol:\n  rtol: 1\n"),
            "tol.yaml:2:3: default.atol: expected a number, found nothing");
}

TEST(ToleranceFile, SequenceValueIsAnError) {
  EXPECT_EQ(error_of("default:\n  atol: [1, 2]\n"),
            "tol.yaml:2:9: default.atol: expected a number, found a sequence");
}

TEST(ToleranceFile, RuleWithoutPatternIsAnError) {
  EXPECT_EQ(error_of("datasets:\n  - atol: 1\n"),
            "tol.yaml:2:5: datasets[0]: missing key 'pattern'");
}

TEST(ToleranceFile, RelativePatternIsAnError) {
  EXPECT_EQ(error_of("datasets:\n  - pattern: estimate/*\n"),
            "tol.yaml:2:14: datasets[0].pattern: pattern 'estimate/*' must start with '/' "
            "(dataset paths are absolute, e.g. /estimate/*)");
}

TEST(ToleranceFile, RepeatedKeyIsAnError) {
  EXPECT_EQ(error_of("default:\n  atol: 1\n  atol: 2\n"),
            "tol.yaml:3:3: default: key 'atol' is given twice");
}

TEST(ToleranceFile, DatasetsMustBeASequence) {
  EXPECT_EQ(error_of("datasets:\n  pattern: /a\n"),
            "tol.yaml:2:3: datasets: expected a sequence of rules (- pattern: ...)");
}

TEST(ToleranceFile, TopLevelMustBeAMapping) {
  EXPECT_EQ(error_of("- 1\n- 2\n"),
            "tol.yaml:1:1: the tolerance file must be a mapping with the keys 'default' and "
            "'datasets'");
}

TEST(ToleranceFile, YamlSyntaxErrorNamesLineAndColumn) {
  const std::string message = error_of("default:\n  atol: [1\n");
  EXPECT_EQ(message.rfind("tol.yaml:", 0), 0u) << message;
  EXPECT_NE(message.find("invalid YAML"), std::string::npos) << message;
}

TEST(ToleranceFile, LoadingAMissingFileIsAnError) {
  testing::TempDir dir;
  const std::string path = dir.file("none.yaml").string();
  try {
    (void)load_tolerance_file(path);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot open the tolerance file");
  }
}

TEST(ToleranceFile, LoadingReportsTheFileName) {
  testing::TempDir dir;
  const auto path = dir.file("t.yaml");
  std::ofstream(path) << "default:\n  atol: 1\n  bogus: 2\n";
  try {
    (void)load_tolerance_file(path.string());
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), path.string() +
                                         ":3:3: default: unknown key 'bogus' (expected one of: "
                                         "atol, rtol, time_tolerance)");
  }
}

TEST(ToleranceRuleOption, ParsesPatternAtolRtolAndOptionalTime) {
  const ToleranceRule two = parse_tolerance_rule("/error/*=1e-3,0.01");
  EXPECT_EQ(two.pattern, "/error/*");
  EXPECT_DOUBLE_EQ(*two.values.absolute, 1e-3);
  EXPECT_DOUBLE_EQ(*two.values.relative, 0.01);
  EXPECT_FALSE(two.values.time.has_value());
  EXPECT_EQ(two.origin, "--tol");
  const ToleranceRule three = parse_tolerance_rule("/contact/force=0,0,5e-4");
  EXPECT_DOUBLE_EQ(*three.values.time, 5e-4);
}

TEST(ToleranceRuleOption, MalformedValuesAreErrors) {
  auto message = [](const std::string& text) -> std::string {
    try {
      (void)parse_tolerance_rule(text);
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_EQ(message("/error/*"), "--tol '/error/*': expected PATTERN=ATOL,RTOL[,TIME_TOL]");
  EXPECT_EQ(message("/error/*=1"),
            "--tol '/error/*=1': expected PATTERN=ATOL,RTOL[,TIME_TOL], got 1 value(s) after '='");
  EXPECT_EQ(message("/error/*=1,x"), "--tol '/error/*=1,x' RTOL: 'x' is not a finite number >= 0");
  EXPECT_EQ(message("error=1,1"),
            "--tol 'error=1,1': pattern 'error' must start with '/' (dataset paths are absolute, "
            "e.g. /estimate/*)");
  EXPECT_EQ(message("=1,1"), "--tol '=1,1': empty pattern");
}

TEST(ToleranceValueOption, RejectsNegativeAndNonNumbers) {
  EXPECT_DOUBLE_EQ(parse_tolerance_value("2.5e-3", "--atol"), 2.5e-3);
  EXPECT_THROW((void)parse_tolerance_value("-1", "--atol"), Error);
  EXPECT_THROW((void)parse_tolerance_value("nan", "--atol"), Error);
  EXPECT_THROW((void)parse_tolerance_value("", "--atol"), Error);
  EXPECT_THROW((void)parse_tolerance_value("1,2", "--atol"), Error);
}

}  // namespace
}  // namespace aic::compare
