// End-to-end checks of the aic-compare executable: exit status and messages.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "trace_writer.hpp"

namespace aic::compare {
namespace {

using testing::make_trace;
using testing::TraceSpec;

struct Outcome {
  int status = -1;
  std::string out;
  std::string err;
};

std::string quoted(const std::string& text) {
  std::string q = "'";
  for (const char ch : text) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    reference_ = dir_.file("reference.h5").string();
    testing::write_trace(reference_, make_trace());
  }

  std::string write(const TraceSpec& spec, const std::string& name) {
    const auto file = dir_.file(name);
    testing::write_trace(file, spec);
    return file.string();
  }

  // `prefix`: shell words run first (a limit: "ulimit -v 81920 && exec").
  Outcome run(const std::vector<std::string>& args, const std::string& prefix = "") {
    std::string command = prefix.empty() ? std::string() : prefix + " ";
    command += quoted(AIC_COMPARE_EXE);
    for (const std::string& arg : args) {
      command += ' ';  // two appends: GCC 12 warns falsely (-Wrestrict) on " " + std::string
      command += quoted(arg);
    }
    const auto out = dir_.file("stdout.txt");
    const auto err = dir_.file("stderr.txt");
    command += " >" + quoted(out.string()) + " 2>" + quoted(err.string());
    const int raw = std::system(command.c_str());
    Outcome outcome;
    outcome.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    outcome.out = slurp(out);
    outcome.err = slurp(err);
    return outcome;
  }

  std::string perturbed() {
    TraceSpec spec = make_trace();
    spec.dataset("/error/tracking").values[2 * 42] += 0.5;
    return write(spec, "perturbed.h5");
  }

  testing::TempDir dir_;
  std::string reference_;
};

TEST_F(CliTest, IdenticalFilesExitZeroAndSayPass) {
  const Outcome o = run({reference_, reference_});
  EXPECT_EQ(o.status, 0) << o.err;
  EXPECT_NE(o.out.find("\nPASS: 0 of 3 datasets outside tolerance\n"), std::string::npos) << o.out;
  EXPECT_EQ(o.err, "");
}

TEST_F(CliTest, PerturbedCandidateExitsOneNamingDatasetAndTime) {
  const Outcome o = run({reference_, perturbed()});
  EXPECT_EQ(o.status, 1) << o.err;
  std::istringstream lines(o.out);
  std::string line, row;
  while (std::getline(lines, line)) {
    if (line.rfind("/error/tracking ", 0) == 0) row = line;
  }
  EXPECT_NE(row.find("FAIL"), std::string::npos) << o.out;
  EXPECT_NE(row.find("1/101"), std::string::npos) << row;
  EXPECT_NE(row.find("0.42"), std::string::npos) << row;
  EXPECT_NE(row.find(" 0.42      x1   "), std::string::npos) << row;  // the column by name
  EXPECT_NE(o.out.find("\nFAIL: 1 of 3 datasets outside tolerance\n"), std::string::npos);
}

// The sampled controller's /sensor/* columns are named as the trace's scales name them: q1.. for
// the joint readings, x1.. for the force sensor's (not the index).
TEST_F(CliTest, SensorColumnsAreNamedAsTheirScales) {
  TraceSpec spec = make_trace();
  const std::size_t n = spec.time.size();
  for (const char* path :
       {"/sensor/joint_position", "/sensor/joint_velocity", "/sensor/contact_force"}) {
    spec.datasets.push_back({path, 2, std::vector<double>(2 * n, 0.25), false});
  }
  const std::string reference = write(spec, "sensor_reference.h5");
  for (const char* path :
       {"/sensor/joint_position", "/sensor/joint_velocity", "/sensor/contact_force"}) {
    spec.dataset(path).values[2 * 42 + 1] += 0.5;
  }
  const Outcome o = run({reference, write(spec, "sensor_candidate.h5")});
  EXPECT_EQ(o.status, 1) << o.err;
  std::map<std::string, std::string> rows;
  std::istringstream lines(o.out);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("/sensor/", 0) == 0) rows[line.substr(0, line.find(' '))] = line;
  ASSERT_EQ(rows.size(), 3u) << o.out;
  EXPECT_NE(rows["/sensor/joint_position"].find(" 0.42      q2   "), std::string::npos) << o.out;
  EXPECT_NE(rows["/sensor/joint_velocity"].find(" 0.42      q2   "), std::string::npos) << o.out;
  EXPECT_NE(rows["/sensor/contact_force"].find(" 0.42      x2   "), std::string::npos) << o.out;
}

// Out of memory (a 16 MB tolerance file under an 80 MB address-space limit) is one line and
// exit status 2 like any error; the sanitizers reserve terabytes of address space, so no
// limit can be set under them.
TEST_F(CliTest, OutOfMemoryIsOneLineAndExitsTwo) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "no address-space limit under the sanitizers";
#endif
  const auto tolerances = dir_.file("big.yaml");
  std::ofstream(tolerances) << "default: {atol: 1e-9, rtol: 0}\nnote: \""
                            << std::string(16u << 20, 'x') << "\"\n";
  const Outcome o =
      run({reference_, reference_, "--tolerances", tolerances.string()}, "ulimit -v 81920 && exec");
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_EQ(o.err, "aic-compare: error: out of memory\n");
  EXPECT_EQ(o.out, "");
}

TEST_F(CliTest, LooseToleranceOnTheCommandLinePasses) {
  EXPECT_EQ(run({reference_, perturbed(), "--atol", "0.6"}).status, 0);
  EXPECT_EQ(run({reference_, perturbed(), "--tol", "/error/*=0.6,0"}).status, 0);
  // The first matching --tol wins.
  EXPECT_EQ(
      run({reference_, perturbed(), "--tol", "/error/tracking=0,0", "--tol", "/error/*=0.6,0"})
          .status,
      1);
}

TEST_F(CliTest, ToleranceFileRulesApply) {
  const auto tolerances = dir_.file("tol.yaml");
  std::ofstream(tolerances) << "datasets:\n  - pattern: /error/*\n    atol: 0.6\n";
  EXPECT_EQ(run({reference_, perturbed(), "--tolerances", tolerances.string()}).status, 0);
  // A --tol rule comes before the file's rules.
  EXPECT_EQ(run({reference_, perturbed(), "--tolerances", tolerances.string(), "--tol",
                 "/error/tracking=1e-9,0"})
                .status,
            1);
}

TEST_F(CliTest, QuietPrintsNothing) {
  const Outcome fail = run({reference_, perturbed(), "--quiet"});
  EXPECT_EQ(fail.status, 1);
  EXPECT_EQ(fail.out, "");
  EXPECT_EQ(fail.err, "");
  const Outcome pass = run({reference_, reference_, "-q"});
  EXPECT_EQ(pass.status, 0);
  EXPECT_EQ(pass.out, "");
}

TEST_F(CliTest, JsonReportIsValidJson) {
  const Outcome o = run({reference_, perturbed(), "--json"});
  EXPECT_EQ(o.status, 1);
  const auto json = dir_.file("report.json");
  std::ofstream(json) << o.out;
  const std::string check =
      "/usr/bin/python3 -c \"import json,sys; d=json.load(open(sys.argv[1])); "
      "f=[x for x in d['datasets'] if not x['passed']]; "
      "assert d['passed'] is False and len(f)==1 and f[0]['path']=='/error/tracking' "
      "and abs(f[0]['first_failure_time']-0.42)<1e-12, d\" " +
      quoted(json.string());
  EXPECT_EQ(std::system(check.c_str()), 0) << o.out;
}

TEST_F(CliTest, ShorterCandidateExitsOne) {
  const Outcome o = run({reference_, write(make_trace(60), "short.h5")});
  EXPECT_EQ(o.status, 1);
  EXPECT_NE(o.out.find("does not cover the reference span"), std::string::npos) << o.out;
}

TEST_F(CliTest, DivergedCandidateExitsOne) {
  TraceSpec spec = make_trace();
  spec.status = "diverged";
  const Outcome o = run({reference_, write(spec, "diverged.h5")});
  EXPECT_EQ(o.status, 1);
  EXPECT_NE(o.out.find("status is 'diverged'"), std::string::npos) << o.out;
}

TEST_F(CliTest, MissingFileExitsTwoNamingIt) {
  const std::string missing = dir_.file("nope.h5").string();
  const Outcome o = run({reference_, missing});
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err, "aic-compare: error: " + missing + ": no such file\n");
  EXPECT_EQ(o.out, "");
}

TEST_F(CliTest, NonHdf5FileExitsTwo) {
  const auto text = dir_.file("text.h5");
  std::ofstream(text) << "hello\n";
  const Outcome o = run({text.string(), reference_});
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err, "aic-compare: error: " + text.string() + ": not an HDF5 file\n");
}

TEST_F(CliTest, TruncatedTraceExitsTwoWithOneLineAndNoHdf5ErrorStack) {
  const auto truncated = dir_.file("truncated.h5");
  std::filesystem::copy_file(reference_, truncated);
  std::filesystem::resize_file(truncated, std::filesystem::file_size(truncated) / 2);
  const Outcome o = run({reference_, truncated.string()});
  EXPECT_EQ(o.status, 2);
  const std::string prefix = "aic-compare: error: " + truncated.string() + ": ";
  EXPECT_EQ(o.err.substr(0, prefix.size()), prefix) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
  EXPECT_EQ(o.err.find("HDF5-DIAG"), std::string::npos) << o.err;
  EXPECT_EQ(o.err.find("#000"), std::string::npos) << o.err;
}

TEST_F(CliTest, Hdf5FileThatIsNotATraceExitsTwo) {
  TraceSpec spec = make_trace();
  spec.format.reset();
  const std::string file = write(spec, "plain.h5");
  const Outcome o = run({reference_, file});
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find(file + ": not an aic-trace file"), std::string::npos) << o.err;
}

TEST_F(CliTest, BadToleranceFileExitsTwoWithLineAndColumn) {
  const auto tolerances = dir_.file("bad.yaml");
  std::ofstream(tolerances) << "default:\n  atol: 1e-6\n  rtoll: 1e-3\n";
  const Outcome o = run({reference_, reference_, "--tolerances", tolerances.string()});
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err, "aic-compare: error: " + tolerances.string() +
                       ":3:3: default: unknown key 'rtoll' (expected one of: atol, rtol, "
                       "time_tolerance)\n");
}

TEST_F(CliTest, MissingToleranceFileExitsTwoNamingIt) {
  const std::string missing = dir_.file("absent.yaml").string();
  const Outcome o = run({reference_, reference_, "--tolerances", missing});
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err, "aic-compare: error: " + missing + ": cannot open the tolerance file\n");
}

TEST_F(CliTest, JsonAndQuietTogetherExitTwo) {
  const Outcome o = run({reference_, reference_, "--json", "--quiet"});
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err, "aic-compare: error: --json and --quiet cannot be combined\n");
}

TEST_F(CliTest, BadOptionValuesExitTwo) {
  EXPECT_EQ(run({reference_, reference_, "--atol", "-1"}).status, 2);
  EXPECT_EQ(run({reference_, reference_, "--rtol", "abc"}).status, 2);
  EXPECT_EQ(run({reference_, reference_, "--tol", "/x"}).status, 2);
  const Outcome o = run({reference_, reference_, "--time-tol", "1s"});
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err, "aic-compare: error: --time-tol: '1s' is not a finite number >= 0\n");
}

// "--tol PATTERN ATOL,RTOL" is said as such, with the word meant, not as three files.
TEST_F(CliTest, TolGivenAsTwoWordsSaysPatternEqualsToleranceWithTheFix) {
  const Outcome o = run({"--tol", "/joint/*", "1e-3,0", reference_, reference_});
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.err,
            "aic-compare: error: --tol takes PATTERN=ATOL,RTOL[,DT] (got '/joint/*'; did you mean "
            "--tol '/joint/*=1e-3,0'?)\n");
  const Outcome last = run({reference_, reference_, "--tol", "/joint/*"});
  EXPECT_EQ(last.status, 2);
  EXPECT_EQ(last.err, "aic-compare: error: --tol takes PATTERN=ATOL,RTOL[,DT] (got '/joint/*')\n");
  EXPECT_EQ(run({reference_, reference_, "--tol", "/joint/*=1e-3,0"}).status, 0);
}

TEST_F(CliTest, AbbreviatedOptionsAreNotGuessed) {
  const Outcome o = run({reference_, reference_, "--qui"});
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("unrecognised option '--qui'"), std::string::npos) << o.err;
}

TEST_F(CliTest, WrongNumberOfFilesExitsTwo) {
  const Outcome o = run({reference_});
  EXPECT_EQ(o.status, 2);
  EXPECT_NE(o.err.find("expected two files"), std::string::npos) << o.err;
  EXPECT_EQ(run({reference_, reference_, reference_}).status, 2);
}

TEST_F(CliTest, HelpNamesTheDefaultsAndExitsZero) {
  const Outcome o = run({"--help"});
  EXPECT_EQ(o.status, 0);
  EXPECT_NE(o.out.find("built-in: 1e-9"), std::string::npos);
  EXPECT_NE(o.out.find("built-in: 1e-6"), std::string::npos);
  EXPECT_NE(o.out.find("Exit status: 0 within tolerance, 1 outside tolerance"), std::string::npos);
}

// --from judges the samples from T on: the perturbation at t = 0.42 s fails from 0.42 on and
// is not judged from 0.43 on.
TEST_F(CliTest, FromLeavesEarlierSamplesUnjudged) {
  const std::string candidate = perturbed();
  const Outcome at = run({reference_, candidate, "--from", "0.42"});
  EXPECT_EQ(at.status, 1) << at.out;
  const Outcome after = run({reference_, candidate, "--from", "0.43"});
  EXPECT_EQ(after.status, 0) << after.out;
  EXPECT_NE(after.out.find("\njudged from t = 0.43 s: earlier reference samples are not "
                           "compared\n"),
            std::string::npos)
      << after.out;
  EXPECT_EQ(run({reference_, candidate}).out.find("judged from"), std::string::npos);
  EXPECT_NE(
      run({reference_, candidate, "--from", "0.43", "--json"}).out.find("\"judged_from\": 0.4"),
      std::string::npos);
  EXPECT_NE(run({reference_, candidate, "--json"}).out.find("\"judged_from\": null,"),
            std::string::npos);
  EXPECT_EQ(run({reference_, candidate, "--from", "-1"}).status, 2);
}

// --summary lists both runs' metrics with the change; vector columns are named; lines fit 100.
TEST_F(CliTest, SummaryListsBothRunsMetricsSideBySide) {
  TraceSpec spec = make_trace();
  spec.summary = {{"/summary/rms_tracking_error", 1, {0.00127}, false},
                  {"/summary/final_dynamic_estimate", 1, {2.0, -1450.0}, false}};
  const std::string candidate = write(spec, "candidate.h5");
  const Outcome o = run({reference_, candidate, "--summary"});
  EXPECT_EQ(o.status, 0) << o.err;
  const std::string expected =
      "summary metrics (not judged by the tolerances):\n"
      "metric [units]                                   reference     candidate      change  "
      "relative\n"
      "final_dynamic_estimate \u03b8d1                               -             2           -   "
      "      -\n"
      "final_dynamic_estimate \u03b8d2                               -         -1450           -   "
      "      -\n"
      "rms_tracking_error                                     0.5       0.00127     -0.4987    "
      "-99.7%\n";
  EXPECT_NE(o.out.find(expected), std::string::npos) << o.out;
  std::istringstream lines(o.out.substr(0, o.out.find("\n\n")));  // the summary, first
  for (std::string line; std::getline(lines, line);) {
    std::size_t width = 0;
    for (const char ch : line) width += (static_cast<unsigned char>(ch) & 0xC0) != 0x80;
    EXPECT_LE(width, 100u) << line;
  }
  EXPECT_EQ(run({reference_, candidate}).out.find("summary metrics"), std::string::npos);
}

// The summary asked for comes first, above the table and its verdict, and --quiet does not hide
// it: with --quiet it is all that is written; --quiet alone writes nothing; the JSON report has
// no summary, so --summary with --json is an error, not ignored.
TEST_F(CliTest, SummaryComesFirstAndQuietLeavesItAlone) {
  TraceSpec spec = make_trace();
  spec.summary = {{"/summary/rms_tracking_error", 1, {0.00127}, false}};
  spec.dataset("/error/tracking").values[2 * 42] += 0.5;
  const std::string candidate = write(spec, "candidate.h5");
  const std::string summary =
      "summary metrics (not judged by the tolerances):\n"
      "metric [units]                                   reference     candidate      change  "
      "relative\n"
      "rms_tracking_error                                     0.5       0.00127     -0.4987    "
      "-99.7%\n";
  const Outcome both = run({reference_, candidate, "--summary"});
  EXPECT_EQ(both.status, 1) << both.err;
  EXPECT_EQ(both.out.rfind(summary + "\n", 0), 0u) << both.out;  // first, then a blank line
  EXPECT_NE(both.out.find("\nFAIL: 1 of 3 datasets outside tolerance\n"), std::string::npos);
  const Outcome alone = run({reference_, candidate, "--summary", "--quiet"});
  EXPECT_EQ(alone.status, 1) << alone.err;
  EXPECT_EQ(alone.out, summary);
  const Outcome quiet = run({reference_, candidate, "-q"});
  EXPECT_EQ(quiet.status, 1);
  EXPECT_EQ(quiet.out, "");
  const Outcome json = run({reference_, candidate, "--summary", "--json"});
  EXPECT_EQ(json.status, 2);
  EXPECT_EQ(json.out, "");
  EXPECT_EQ(json.err,
            "aic-compare: error: --summary and --json cannot be combined (the JSON report holds "
            "no summary metrics)\n");
}

// Traces of different arms are refused as aic-plot compare refuses them (exit 2, one line
// naming both), not compared dataset by dataset; a dataset of the arm that one trace lacks is a
// different arm too; the same dimensions under another model's name are compared.
TEST_F(CliTest, TracesOfDifferentArmsAreRefusedNamingBoth) {
  TraceSpec spec = make_trace();
  const std::size_t n = spec.time.size();
  spec.dataset("/joint/position") = {"/joint/position", 3, std::vector<double>(3 * n, 0.1), false};
  spec.scenario = "arm:\n  model: serial\n" + spec.scenario;
  const std::string three = write(spec, "three_joints.h5");
  const Outcome o = run({reference_, three});
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.out, "");
  EXPECT_EQ(o.err, "aic-compare: error: " + three + " is of another arm than " + reference_ +
                       " (arm.model serial, n = 3, m = absent, p = absent, r = absent against "
                       "arm.model planar2r, n = 2, m = absent, p = absent, r = absent): compare "
                       "traces of one arm\n");
  TraceSpec lacking = make_trace();
  lacking.datasets.erase(lacking.datasets.begin());  // /joint/position
  ASSERT_EQ(lacking.dataset("/error/tracking").path, "/error/tracking");
  const Outcome missing = run({reference_, write(lacking, "no_joints.h5")});
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("n = absent, m = absent, p = absent, r = absent against "
                             "arm.model planar2r, n = 2"),
            std::string::npos)
      << missing.err;
  TraceSpec renamed = make_trace();
  renamed.scenario = "arm:\n  model: serial\n" + renamed.scenario;
  const Outcome same = run({reference_, write(renamed, "serial_two_joints.h5")});
  EXPECT_EQ(same.status, 0) << same.err;
}

// The default dataset table fits 100 columns: the worst sample's values, the first failing
// time and the tolerances are lines below it; --wide gives the one table of every column.
TEST_F(CliTest, DefaultTableFitsOneHundredColumnsAndWideHasEveryColumn) {
  TraceSpec spec = make_trace();
  const std::size_t n = spec.time.size();
  for (const char* path : {"/joint/acceleration_estimate", "/sensor/contact_force",
                           "/estimate/dynamic", "/control/torque_command"}) {
    spec.datasets.push_back({path, 2, std::vector<double>(2 * n, 1234.5678), false});
  }
  const std::string reference = write(spec, "wide_reference.h5");
  spec.dataset("/joint/acceleration_estimate").values[2 * 99 + 1] = -98765.4321;
  spec.dataset("/error/tracking").values[2 * 42] += 0.5;
  const std::string candidate = write(spec, "wide_candidate.h5");
  const Outcome o = run({reference, candidate, "--tol", "/joint/*=1e-3,1e-4,2e-3"});
  EXPECT_EQ(o.status, 1) << o.err;
  const std::string table = o.out.substr(o.out.find("\ndataset ") + 1);
  std::istringstream lines(table.substr(0, table.find("\n\ntolerances")));
  std::size_t counted = 0;
  for (std::string line; std::getline(lines, line); ++counted) {
    std::size_t width = 0;
    for (const char ch : line) width += (static_cast<unsigned char>(ch) & 0xC0) != 0x80;
    EXPECT_LE(width, 100u) << line;
  }
  EXPECT_GE(counted, 8u) << o.out;
  EXPECT_EQ(table.rfind("dataset                       result  failing  max |c-r|  at t [s]  col  "
                        "tol\n",
                        0),
            0u)
      << table;
  EXPECT_NE(o.out.find("\ntolerances:\n  [1] atol 1e-09, rtol 1e-06, dt 0 s (default)\n"),
            std::string::npos)
      << o.out;
  EXPECT_NE(o.out.find("  [2] atol 0.001, rtol 0.0001, dt 0.002 s (/joint/* (--tol))\n"),
            std::string::npos)
      << o.out;
  EXPECT_NE(o.out.find("\n  /error/tracking: worst excess 0.5 at t = 0.42 s, x1\n      "
                       "reference "),
            std::string::npos)
      << o.out;
  EXPECT_NE(o.out.find("; first fails at t = 0.42 s\n"), std::string::npos) << o.out;
  // Every line of the report under 100 characters but those naming the files.
  std::istringstream all(o.out);
  for (std::string line; std::getline(all, line);) {
    if (line.find(reference) != std::string::npos || line.find(candidate) != std::string::npos)
      continue;
    std::size_t width = 0;
    for (const char ch : line) width += (static_cast<unsigned char>(ch) & 0xC0) != 0x80;
    EXPECT_LE(width, 100u) << line;
  }
  EXPECT_NE(o.out.find("\n  /joint/acceleration_estimate: worst excess "), std::string::npos)
      << o.out;
  const Outcome wide = run({reference, candidate, "--wide"});
  EXPECT_EQ(wide.status, 1) << wide.err;
  EXPECT_NE(wide.out.find("\ndataset  "), std::string::npos) << wide.out;
  for (const char* column : {"worst excess", "reference", "candidate", "first fail [s]", "atol",
                             "rtol", "dt [s]", "tolerance from", "note"}) {
    EXPECT_NE(wide.out.find(column), std::string::npos) << column;
  }
  EXPECT_EQ(wide.out.find("\ntolerances:\n"), std::string::npos) << wide.out;
  EXPECT_NE(wide.out.find("\nFAIL: 2 of 7 datasets outside tolerance\n"), std::string::npos)
      << wide.out;
}

}  // namespace
}  // namespace aic::compare
