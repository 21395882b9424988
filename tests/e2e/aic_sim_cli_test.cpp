// aic-sim's command line, its HDF5 file and its handling of bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <cstring>
#include <fstream>
#include <map>

#include "aic/io/scenario.hpp"
#include "e2e_support.hpp"

namespace {

using namespace e2e;

const char* kTest1 = "configs/paper/test1_unconstrained.yaml";

TEST(AicSimFile, HoldsEveryDatasetOfTheFormatWithItsShapeUnitsAndDescription) {
  const auto dir = temp_dir("layout");
  const auto out = (dir / "t1.h5").string();
  const auto r = run({config(kTest1), "-o", out, "--set", "simulation.duration=0.5", "-q"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");  // --quiet
  const aic::io::TraceFile f(out);
  // 0.5 s at h = 1e-4 with decimation 10: samples at t = 0, 1 ms, ..., 0.5 s.
  const std::size_t n = 501;
  const std::map<std::string, std::vector<std::size_t>> shapes = {
      {"/time", {n}},
      {"/joint/position", {n, 2}},
      {"/joint/velocity", {n, 2}},
      {"/joint/acceleration_estimate", {n, 2}},
      {"/task/position", {n, 2}},
      {"/task/desired", {n, 2}},
      {"/task/impedance_offset", {n, 2}},
      {"/error/impedance", {n, 2}},
      {"/error/tracking", {n, 2}},
      {"/estimate/kinematic", {n, 2}},
      {"/estimate/dynamic", {n, 5}},
      {"/contact/force", {n, 2}},
      {"/contact/inside", {n}},
      {"/control/torque_command", {n, 2}},
      {"/control/torque", {n, 2}},
      {"/lyapunov/V", {n}},
      {"/arm/joint_origins", {n, 4}},
  };
  for (const auto& [path, shape] : shapes) {
    ASSERT_TRUE(f.has_dataset(path)) << path;
    const auto d = f.read(path);
    EXPECT_EQ(d.shape, shape) << path;
    EXPECT_FALSE(d.units.empty()) << path;
    EXPECT_FALSE(d.description.empty()) << path;
  }
  const auto t = f.read("/time").values;
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_NEAR(t.back(), 0.5, 1e-12);
  EXPECT_EQ(f.attribute("format"), "aic-trace");
  EXPECT_EQ(f.integer_attributes().at("format_version"), 5);
  EXPECT_EQ(f.attribute("status"), "completed");
  EXPECT_EQ(f.attribute("status_message"), "");
  EXPECT_FALSE(f.attribute("software_version").empty());
  EXPECT_FALSE(f.attribute("source_revision").empty());
  EXPECT_NE(f.attribute("scenario").find("proportional_gain"), std::string::npos);
  for (const char* m :
       {"rms_impedance_error", "rms_impedance_error_last_quarter", "rms_tracking_error",
        "rms_tracking_error_last_quarter", "kinematic_estimate_error_norm", "max_contact_force",
        "min_contact_force", "contact_fraction", "saturation_fraction", "wall_time"}) {
    EXPECT_EQ(f.read(std::string("/summary/") + m).shape, std::vector<std::size_t>{}) << m;
  }
  EXPECT_EQ(f.read("/summary/final_kinematic_estimate").shape, std::vector<std::size_t>{2});
  EXPECT_EQ(f.read("/summary/final_dynamic_estimate").shape, std::vector<std::size_t>{5});
  // The logged estimate at the end is the summary's final estimate.
  const auto est = f.read("/estimate/kinematic").values;
  EXPECT_EQ(est[est.size() - 2], summary(f, "final_kinematic_estimate", 0));
  EXPECT_EQ(produced_files(dir), std::vector<std::string>{"t1.h5"});  // no temporary left
}

TEST(AicSimFile, StoredScenarioRerunsToTheSameTrace) {
  const auto dir = temp_dir("rerun");
  const auto a = (dir / "a.h5").string(), b = (dir / "b.h5").string();
  ASSERT_EQ(run({config(kTest1), "-o", a, "-q", "--set", "simulation.duration=0.2"}, dir).exit_code,
            0);
  { std::ofstream(dir / "stored.yaml") << aic::io::TraceFile(a).attribute("scenario"); }
  ASSERT_EQ(run({(dir / "stored.yaml").string(), "-o", b, "-q"}, dir).exit_code, 0);
  EXPECT_EQ(aic::io::TraceFile(a).read("/task/position").values,
            aic::io::TraceFile(b).read("/task/position").values);
}

// output.content: summary writes the root attributes and the same /summary as a full trace, and
// no time series; the default (traces) writes both.
TEST(AicSimFile, SummaryContentWritesTheSameSummaryAndNoTimeSeries) {
  const auto dir = temp_dir("summary-only");
  const auto full = (dir / "full.h5").string(), brief = (dir / "brief.h5").string();
  ASSERT_EQ(
      run({config(kTest1), "-o", full, "-q", "--set", "simulation.duration=0.2"}, dir).exit_code,
      0);
  const auto r = run({config(kTest1), "-o", brief, "-q", "--set", "simulation.duration=0.2",
                      "--set", "output.content=summary"},
                     dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const aic::io::TraceFile a(full), b(brief);
  EXPECT_TRUE(a.has_dataset("/time"));
  std::vector<std::string> summary_of_full;
  for (const auto& d : a.datasets())
    if (d.rfind("/summary/", 0) == 0) summary_of_full.push_back(d);
  EXPECT_EQ(b.datasets(), summary_of_full);  // nothing but /summary
  for (const auto& d : summary_of_full) {
    if (d == "/summary/wall_time" || d == "/summary/steps_per_second") continue;
    const auto x = a.read(d).values, y = b.read(d).values;  // bit for bit (NaN included)
    ASSERT_EQ(x.size(), y.size()) << d;
    EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(double)), 0) << d;
  }
  EXPECT_EQ(b.attribute("status"), "completed");
  EXPECT_EQ(b.attribute("format"), "aic-trace");
  EXPECT_NE(b.attribute("scenario").find("content: summary"), std::string::npos);
  EXPECT_NE(a.attribute("scenario").find("content: traces"), std::string::npos);
}

TEST(AicSimCli, PrintConfigShowsTheResolvedScenarioWithOverridesAndWritesNothing) {
  const auto dir = temp_dir("print");
  const auto r = run(
      {config(kTest1), "--print-config", "--set", "controller.proportional_gain=[123, 456]"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("proportional_gain: [123.0, 456.0]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("decimation"), std::string::npos);
  EXPECT_TRUE(produced_files(dir).empty());
}

// An arm in physical form: the resolved scenario records the physical values and the derived
// base parameters, and reads back as the same scenario; adding the base form is an error.
TEST(AicSimCli, PhysicalArmPrintsBothFormsAndRejectsTheBaseFormBesideIt) {
  const auto dir = temp_dir("print-physical");
  const auto r = run({config("configs/paper/test1_physical_arm.yaml"), "--print-config"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("  physical:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("    link_masses: [23.902, 3.88]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("      dynamic_parameters: [2.3515719820000003, 0.083808, 0.10193952, "
                       "38.46581442, 1.8270144]"),
            std::string::npos)
      << r.out;
  const auto resolved = dir / "resolved.yaml";
  std::ofstream(resolved) << r.out;
  const auto again = run({resolved.string(), "--print-config"}, dir);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out, r.out);
  const auto both = run({config("configs/paper/test1_physical_arm.yaml"), "--print-config", "--set",
                         "arm.kinematic_parameters=[0.45, 0.45]"},
                        dir);
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.err.find("--set arm.kinematic_parameters=[0.45, 0.45]: arm.kinematic_parameters: "
                          "not allowed together with arm.physical"),
            std::string::npos)
      << both.err;
}

// --print-schema prints the reference generated from the schema: the symbols and units that
// aic-plot sweep puts on its axes.
TEST(AicSimCli, PrintSchemaPrintsTheGeneratedReferenceAndWritesNothing) {
  const auto dir = temp_dir("schema");
  const auto r = run({"--print-schema"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, aic::io::scenario_reference_markdown());
  EXPECT_NE(r.out.find("| `controller.proportional_gain` | list of m numbers | required | N/m | "
                       "K_P |"),
            std::string::npos);
  EXPECT_TRUE(produced_files(dir).empty());
}

// --print-schema --format json prints the same reference as one JSON object (its keys and
// symbols are compared with the Markdown in tests/io and tests/scripts); --format alone, or
// with another name, is a usage error.
TEST(AicSimCli, PrintSchemaFormatJsonPrintsTheJsonReferenceAndFormatNeedsPrintSchema) {
  const auto dir = temp_dir("schema-json");
  const auto json = run({"--print-schema", "--format", "json"}, dir);
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_EQ(json.out, aic::io::scenario_reference_json());
  EXPECT_NE(
      json.out.find("\n    \"controller.proportional_gain\": {\"type\": \"list of m numbers\", "
                    "\"symbol\": \"K_P\", \"unit\": \"N/m\", \"presence\": \"required\", "
                    "\"default\": null, "),
      std::string::npos);
  const auto markdown = run({"--print-schema", "--format", "markdown"}, dir);
  ASSERT_EQ(markdown.exit_code, 0) << markdown.err;
  EXPECT_EQ(markdown.out, aic::io::scenario_reference_markdown());
  const auto alone = run({"--format", "json"}, dir);
  EXPECT_EQ(alone.exit_code, 2);
  EXPECT_EQ(alone.out, "");
  EXPECT_NE(alone.err.find("'--format' goes with '--print-schema'"), std::string::npos)
      << alone.err;
  const auto other = run({"--print-schema", "--format", "html"}, dir);
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_EQ(other.out, "");
  EXPECT_NE(other.err.find("--format takes markdown or json, got 'html'"), std::string::npos)
      << other.err;
  EXPECT_TRUE(produced_files(dir).empty());
}

// The summary says "no contact" in free space instead of a NaN force range, and gives the
// range once the end effector has touched the ring.
TEST(AicSimCli, SummarySaysNoContactInFreeSpaceAndTheForceRangeOnTheRing) {
  const auto dir = temp_dir("summary-contact");
  const auto free = run(
      {config(kTest1), "-o", (dir / "free.h5").string(), "--set", "simulation.duration=0.05"}, dir);
  ASSERT_EQ(free.exit_code, 0) << free.err;
  EXPECT_NE(free.out.find("no contact; torque saturated"), std::string::npos) << free.out;
  EXPECT_EQ(free.out.find("nan"), std::string::npos) << free.out;
  const auto ring = run({config("configs/paper/test2_ring_contact.yaml"), "-o",
                         (dir / "ring.h5").string(), "--set", "simulation.duration=0.5"},
                        dir);
  ASSERT_EQ(ring.exit_code, 0) << ring.err;
  EXPECT_NE(ring.out.find("contact force after first contact: "), std::string::npos) << ring.out;
  EXPECT_EQ(ring.out.find("no contact"), std::string::npos) << ring.out;
}

TEST(AicSimCli, VersionAndHelpExitZero) {
  const auto dir = temp_dir("version");
  const auto v = run({"--version"}, dir);
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_EQ(v.out.rfind("aic-sim ", 0), 0u) << v.out;
  const auto h = run({"--help"}, dir);
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("--set"), std::string::npos);
}

TEST(AicSimCli, AbbreviatedOptionNamesAreNotGuessed) {
  const auto dir = temp_dir("abbrev");
  const auto r = run({config(kTest1), "--out", (dir / "x.h5").string()}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("out"), std::string::npos) << r.err;
  EXPECT_TRUE(produced_files(dir).empty());
}

TEST(AicSimCli, MissingOutputOptionIsAUsageError) {
  const auto dir = temp_dir("noout");
  const auto r = run({config(kTest1)}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--output"), std::string::npos) << r.err;
}

// "--set KEY VALUE" (a space for the '='): said as such, with the word the user meant, not as
// two scenario files; the suggestion only when the next word is a value, not an option or the
// scenario; quoted when the shell needs it.
TEST(AicSimCli, SetGivenAsTwoWordsSaysKeyEqualsValueWithTheFix) {
  const auto dir = temp_dir("set-space");
  const std::string out = (dir / "x.h5").string(), scenario = config(kTest1);
  const std::string hint = "aic-sim: --set takes KEY=VALUE (got 'controller.sample_period'";
  struct Case {
    std::vector<std::string> args;
    std::string err;
  };
  const std::vector<Case> cases = {
      {{"--set", "controller.sample_period", "1e-3", scenario, "-o", out},
       hint + "; did you mean --set controller.sample_period=1e-3?) (see aic-sim --help)\n"},
      {{scenario, "--set=controller.sample_period", "1e-3", "-o", out},
       hint + "; did you mean --set controller.sample_period=1e-3?) (see aic-sim --help)\n"},
      {{"--set", "controller.sample_period", "-1e-3", scenario, "-o", out},
       hint + "; did you mean --set controller.sample_period=-1e-3?) (see aic-sim --help)\n"},
      {{"--set", "controller.proportional_gain", "[1, 2]", scenario, "-o", out},
       "aic-sim: --set takes KEY=VALUE (got 'controller.proportional_gain'; did you mean --set "
       "'controller.proportional_gain=[1, 2]'?) (see aic-sim --help)\n"},
      {{"--set", "controller.sample_period", scenario, "-o", out},
       hint + ") (see aic-sim --help)\n"},
      {{scenario, "--set", "controller.sample_period", "-o", out},
       hint + ") (see aic-sim --help)\n"},
      {{scenario, "-o", out, "--set", "-q"},
       "aic-sim: the required argument for option '--set' is missing (see aic-sim --help)\n"},
      {{scenario, "--set", "simulation.duration=0.1", "--set", "controller.sample_period", "1e-3",
        "-o", out},
       hint + "; did you mean --set controller.sample_period=1e-3?) (see aic-sim --help)\n"},
  };
  for (const auto& c : cases) {
    const auto r = run(c.args, dir);
    EXPECT_EQ(r.exit_code, 2) << c.args.front();
    EXPECT_EQ(r.err, c.err);
  }
  // One word KEY=VALUE, or a value that itself holds '=', is an override as before.
  const auto set = run({scenario, "--set", "controller.sample_period=1e-3", "--print-config"}, dir);
  EXPECT_EQ(set.exit_code, 0) << set.err;
  EXPECT_NE(set.out.find("sample_period: 0.001"), std::string::npos) << set.out;
  EXPECT_TRUE(produced_files(dir).empty());
}

struct BadCase {
  std::string name;                   // file under tests/e2e/bad, or a description
  std::vector<std::string> args;      // scenario and extra arguments (output added by the test)
  std::vector<std::string> expected;  // substrings of stderr
};

std::vector<BadCase> bad_cases() {
  const std::string bad = AIC_BAD_SCENARIOS;
  auto file = [&](const std::string& n) { return bad + "/" + n + ".yaml"; };
  return {
      {"typo_key",
       {file("typo_key")},
       {"typo_key.yaml:32:3: controller.derivitive_gain: unknown key (did you mean "
        "'derivative_gain'?)",
        "controller.derivative_gain: missing required key"}},
      {"unclosed_bracket",
       {file("unclosed_bracket")},
       {"aic-sim: invalid scenario:\n",
        "/unclosed_bracket.yaml:31:22: YAML syntax error: the '[' "
        "here is not closed: at 32:3 the parser expected ',' or ']'\n"}},
      {"duplicate_key",
       {file("duplicate_key")},
       {"duplicate_key.yaml:27:3: path.amplitude: duplicate key (first given at ",
        "duplicate_key.yaml:26:3)"}},
      {"wrong_type",
       {file("wrong_type")},
       {"wrong_type.yaml:47:13: simulation.duration: expected a number, got 'twenty'"}},
      {"wrong_length",
       {file("wrong_length")},
       {"wrong_length.yaml:31:22: controller.proportional_gain: expected a list of 2 numbers, got "
        "3 values"}},
      {"negative_gain",
       {file("negative_gain")},
       {"negative_gain.yaml:32:29: controller.derivative_gain[1]: must be > 0, got -2000"}},
      {"broken_condition_20",
       {file("broken_condition_20")},
       {"broken_condition_20.yaml:32:20: controller.derivative_gain: condition (20) min K_D > max "
        "M_d does not hold"}},
      {"broken_condition_12",
       {file("broken_condition_12")},
       {"controller.impedance.damping: condition (12)", "b_d[0] = 10 < sqrt(4 k_d[0] m_d[0])"}},
      {"unreachable_start",
       {file("unreachable_start")},
       {"unreachable_start.yaml: arm.initial.task_position: [0.9, -0.9] is out of reach of the "
        "arm"}},
      {"indefinite_initial_inertia_estimate",
       {file("indefinite_initial_inertia_estimate")},
       {"indefinite_initial_inertia_estimate.yaml:45:14: controller.initial_estimates.dynamic: "
        "M̂0 = M(q; θ̂d(0)) is not positive definite for every q: planar2r needs θd3 > 0 and "
        "θd1 θd3 − θd3² − θd2² > 0",
        "got θd3 = 0.1 and θd1 θd3 − θd3² − θd2² = -0.012499999999999997 for θ̂d(0)"}},
      {"sample_delay_too_long",
       {file("sample_delay_too_long")},
       {"sample_delay_too_long.yaml:49:17: controller.sample_delay: must be ≤ 1000000 samples",
        "got 1000000000"}},
      {"sample_period_longer_than_run",
       {file("sample_period_longer_than_run")},
       {"sample_period_longer_than_run.yaml:48:18: controller.sample_period: must be ≤ "
        "simulation.duration = 20",
        "got 1000"}},
      {"missing_file",
       {bad + "/no_such_scenario.yaml"},
       {"cannot open scenario file", "no_such_scenario.yaml"}},
      {"typo_in_override",
       {config(kTest1), "--set", "controller.proportional_gian=[1,2]"},
       {"--set controller.proportional_gian=[1,2]: controller.proportional_gian: unknown key (did "
        "you mean 'proportional_gain'?)"}},
      {"override_of_wrong_type",
       {config(kTest1), "--set", "simulation.time_step=fast"},
       {"--set simulation.time_step=fast: simulation.time_step: expected a number, got 'fast'"}},
      {"misspelt_jacobian_rate",
       {config(kTest1), "--set", "controller.jacobian_rate=totl"},
       {"--set controller.jacobian_rate=totl: controller.jacobian_rate: expected held or total, "
        "got 'totl' (did you mean 'total'?)"}},
      {"start_angle_of_a_lissajous_path",
       {config(kTest1), "--set", "path.start_angle=1"},
       {"--set path.start_angle=1: path.start_angle: unknown key"}},
  };
}

void PrintTo(const BadCase& c, std::ostream* os) {
  *os << c.name;
}

class BadScenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScenario, ExitsWithTwoNamesTheProblemAndCreatesNoFile) {
  const auto& c = GetParam();
  const auto dir = temp_dir("bad-" + c.name);
  auto args = c.args;
  args.insert(args.end(), {"-o", (dir / "out.h5").string()});
  const auto r = run(args, dir);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  for (const auto& e : c.expected)
    EXPECT_NE(r.err.find(e), std::string::npos) << "expected: " << e << "\nstderr:\n" << r.err;
  EXPECT_TRUE(produced_files(dir).empty());
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadScenario, ::testing::ValuesIn(bad_cases()),
                         [](const ::testing::TestParamInfo<BadCase>& p) { return p.param.name; });

// Out of memory (a scenario file that does not fit under a memory limit): one line, exit code 1,
// no file; --print-config says the same.
TEST(AicSimErrors, OutOfMemoryIsOneLineAndExitCodeOneAndCreatesNothing) {
  if (!kMemoryLimitsWork) GTEST_SKIP() << "no address-space limit under the sanitizers";
  const auto dir = temp_dir("out_of_memory");
  const auto big = big_scenario(dir);
  const auto out = dir / "out.h5";
  const auto r =
      run_with_memory_limit(AIC_SIM, {big.string(), "-o", out.string()}, dir, kSmallMemoryKib);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err, "aic-sim: out of memory\n");
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(out));
  const auto printed =
      run_with_memory_limit(AIC_SIM, {big.string(), "--print-config"}, dir, kSmallMemoryKib);
  EXPECT_EQ(printed.exit_code, 1) << printed.err;
  EXPECT_EQ(printed.err, "aic-sim: out of memory\n");
}

TEST(AicSimErrors, UnwritableOutputFolderExitsTwoAndCreatesNothing) {
  const auto dir = temp_dir("nofolder");
  const auto r = run({config(kTest1), "-o", (dir / "missing" / "out.h5").string()}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing"), std::string::npos) << r.err;
  EXPECT_TRUE(produced_files(dir).empty());
}

TEST(AicSimErrors, DivergingGainsExitOneAndLeaveAReadableTraceSayingDiverged) {
  const auto dir = temp_dir("diverge");
  const auto out = (dir / "out.h5").string();
  const auto r = run({std::string(AIC_BAD_SCENARIOS) + "/diverging_gains.yaml", "-o", out}, dir);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("diverged"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("non-finite"), std::string::npos) << r.err;
  EXPECT_EQ(produced_files(dir), std::vector<std::string>{"out.h5"});
  const aic::io::TraceFile f(out);
  EXPECT_EQ(f.attribute("status"), "diverged");
  EXPECT_NE(f.attribute("status_message").find("joint"), std::string::npos);
  const auto q = f.read("/joint/position");
  ASSERT_GE(q.shape.at(0), 1u);
  for (double v : q.values) EXPECT_TRUE(std::isfinite(v));
}

// The stretched arm (q2 = 0) makes Ĵ singular at t = 0: the run ends singular, exit 1, with a
// readable trace that says so and names the matrix, instead of running into a non-finite state.
TEST(AicSimErrors, SingularJacobianExitsOneAndLeavesATraceSayingSingular) {
  const auto dir = temp_dir("singular-jacobian");
  const auto out = (dir / "out.h5").string();
  const auto r = run({config(kTest1), "-o", out, "--set", "arm.initial.task_position=null", "--set",
                      "arm.initial.elbow=null", "--set", "arm.initial.joint_position=[0.3, 0.0]"},
                     dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("status: singular: the estimated Jacobian"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("aic-sim: run singular: the estimated Jacobian \u0134 = J(q; "
                       "\u03b8\u0302k) is singular at t = 0 s"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("partial trace written to"), std::string::npos) << r.err;
  EXPECT_EQ(produced_files(dir), std::vector<std::string>{"out.h5"});
  const aic::io::TraceFile f(out);
  EXPECT_EQ(f.attribute("status"), "singular");
  const std::string message = f.attribute("status_message");
  EXPECT_NE(message.find("], det = 0, relative determinant "), std::string::npos) << message;
  EXPECT_NE(message.find(" < 1e-06 (docs/model.md); the trace ends at t = 0 s"), std::string::npos)
      << message;
  const auto q = f.read("/joint/position");
  ASSERT_EQ(q.shape.at(0), 1u);  // the singular instant only
  for (double v : q.values) EXPECT_TRUE(std::isfinite(v));
}

// The exact-acceleration loop inverts M − M̂ + M̂0; a huge Γ_d1 drives θ̂d1 until it is singular.
TEST(AicSimErrors, SingularExactAccelerationLoopEndsTheRunSingularWithItsTime) {
  const auto dir = temp_dir("singular-loop");
  const auto out = (dir / "out.h5").string();
  const auto r = run({config("configs/paper/test1_ideal.yaml"), "-o", out, "--quiet", "--set",
                      "controller.adaptation.dynamic_gain=[1000000.0, 0.007, 0.8, 200.0, 1.5]",
                      "--set", "simulation.duration=2"},
                     dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("aic-sim: run singular: M \u2212 M\u0302 + M\u0302\u2080 of the "
                       "exact-acceleration loop is singular at t = 0.0029 s"),
            std::string::npos)
      << r.err;
  const aic::io::TraceFile f(out);
  EXPECT_EQ(f.attribute("status"), "singular");
  const auto t = f.read("/time");
  ASSERT_GE(t.shape.at(0), 2u);
  EXPECT_NEAR(t.values.back(), 0.0029, 1e-12);
  for (const char* name : {"/joint/position", "/joint/velocity", "/estimate/dynamic"})
    for (double v : f.read(name).values) EXPECT_TRUE(std::isfinite(v)) << name;
}

// With Γ_d1 = 2·10⁵ the arm swings through the stretched posture (det Ĵ from −1.4e-4 to +1.1e-4)
// in the step from t = 0.3608 s, with Ĵ regular at both ends: the run ends there, singular.
// Before the sign of det Ĵ was watched it stepped over such a passage and went on until
// M − M̂ + M̂0 became singular. The gain makes the run sensitive to round-off: with the C
// library's sine and cosine (before model::sincos) the passage came at t = 0.3331 s.
TEST(AicSimErrors, PassageThroughASingularJacobianWithinAStepEndsTheRunSingular) {
  const auto dir = temp_dir("singular-passage");
  const auto out = (dir / "out.h5").string();
  const auto r = run({config("configs/paper/test1_ideal.yaml"), "-o", out, "--quiet", "--set",
                      "controller.adaptation.dynamic_gain=[200000.0, 0.007, 0.8, 200.0, 1.5]",
                      "--set", "simulation.duration=2"},
                     dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("aic-sim: run singular: the estimated Jacobian \u0134 = J(q; "
                       "\u03b8\u0302k) passed through a singular matrix between t = 0.3608 s and "
                       "t = 0.3609 s (step 3608)"),
            std::string::npos)
      << r.err;
  const aic::io::TraceFile f(out);
  EXPECT_EQ(f.attribute("status"), "singular");
  const auto t = f.read("/time");
  EXPECT_NEAR(t.values.back(), 0.3608, 1e-12);
}

TEST(AicSimErrors, InterruptLeavesAReadableTraceSayingInterrupted) {
  const auto dir = temp_dir("interrupt");
  const auto out = dir / "out.h5";
  const std::string cmd = quote(AIC_SIM) + " " + quote(config(kTest1)) + " -o " +
                          quote(out.string()) +
                          " -q --set simulation.duration=100000 >/dev/null 2>" +
                          quote((dir / "stderr.txt").string()) + " & echo $!";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  int pid = 0;
  ASSERT_EQ(std::fscanf(p, "%d", &pid), 1);
  pclose(p);
  // Wait until the temporary file exists, i.e. the run has started.
  for (int i = 0; i < 200; ++i) {
    bool started = false;
    for (const auto& e : fs::directory_iterator(dir))
      started |= e.path().string().find(".tmp-") != std::string::npos;
    if (started) break;
    usleep(20000);
  }
  usleep(200000);
  ASSERT_EQ(kill(pid, SIGINT), 0);
  // The child is not ours (started by the shell): poll until it is gone.
  for (int i = 0; i < 500 && kill(pid, 0) == 0; ++i) usleep(20000);
  ASSERT_TRUE(fs::exists(out));
  const aic::io::TraceFile f(out);
  EXPECT_EQ(f.attribute("status"), "interrupted");
  EXPECT_GT(f.read("/time").shape.at(0), 1u);
}

}  // namespace
