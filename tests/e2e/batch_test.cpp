// aic-batch: the points it runs give the traces aic-sim gives on the same scenarios, whatever the
// number of threads; it records each point's outcome as a sweep's run folder holds it; SIGTERM
// keeps the finished points and marks the running ones interrupted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <optional>
#include <regex>
#include <set>
#include <stdexcept>
#include <thread>

#include "aic/runner/batch.hpp"
#include "aic/runner/runner.hpp"
#include "e2e_support.hpp"

namespace {

using namespace e2e;

const char* kTest1 = "configs/paper/test1_unconstrained.yaml";

struct Point {
  std::string folder;
  std::vector<std::string> overrides;
};

fs::path write_points(const fs::path& dir, const std::string& base,
                      const std::vector<Point>& points) {
  const fs::path file = dir / "points.tsv";
  std::ofstream out(file);
  out << "# folder, hash, base, overrides\n";
  for (const auto& p : points) {
    out << (dir / p.folder).string() << "\thash-" << p.folder << "\t" << base;
    for (const auto& o : p.overrides) out << "\t" << o;
    out << "\n";
  }
  return file;
}

// `env`: NAME=VALUE settings added to aic-batch's environment.
Result run_batch(const std::vector<std::string>& args, const fs::path& dir,
                 const std::vector<std::string>& env = {}) {
  std::string cmd;
  for (const auto& e : env) cmd += quote(e) + " ";
  cmd = (env.empty() ? "" : "env " + cmd) + quote(AIC_BATCH);
  for (const auto& a : args) cmd += " " + quote(a);
  cmd += " >" + quote((dir / "stdout.txt").string()) + " 2>" +
         quote((dir / "stderr.txt").string()) + " </dev/null";
  const int status = std::system(cmd.c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(dir / "stdout.txt");
  r.err = slurp(dir / "stderr.txt");
  return r;
}

// The value of a top-level field of result.json: a string's text (escapes kept), or a number.
std::string json_field(const std::string& json, const std::string& key) {
  const std::string tag = "\"" + key + "\": ";
  const std::size_t at = json.find(tag);
  if (at == std::string::npos) return "<absent>";
  std::size_t i = at + tag.size();
  if (json[i] != '"') return json.substr(i, json.find_first_of(",\n", i) - i);
  std::string value;
  for (++i; i < json.size() && json[i] != '"'; ++i) {
    if (json[i] == '\\') value += json[i++];
    value += json[i];
  }
  return value;
}

// Every dataset bit for bit, every root attribute but the creation time; the wall-time
// metrics of the summary excepted.
void expect_same_trace(const fs::path& expected, const fs::path& actual) {
  const aic::io::TraceFile a(expected), b(actual);
  ASSERT_EQ(a.datasets(), b.datasets()) << actual;
  for (const auto& d : a.datasets()) {
    if (d == "/summary/wall_time" || d == "/summary/steps_per_second") continue;
    const auto x = a.read(d), y = b.read(d);
    ASSERT_EQ(x.shape, y.shape) << actual << " " << d;
    ASSERT_EQ(x.values.size(), y.values.size()) << actual << " " << d;
    EXPECT_EQ(std::memcmp(x.values.data(), y.values.data(), x.values.size() * sizeof(double)), 0)
        << actual << " " << d;
    EXPECT_EQ(x.units, y.units) << d;
  }
  auto strings = [](const aic::io::TraceFile& f) {
    auto s = f.string_attributes();
    s.erase("created_utc");
    return s;
  };
  EXPECT_EQ(strings(a), strings(b)) << actual;
  EXPECT_EQ(a.integer_attributes(), b.integer_attributes()) << actual;
}

// result.json's "summary" holds the values of the trace's /summary datasets: each read back
// from the JSON text (null for NaN) is the same double, bit for bit.
void expect_summary_of_trace(const std::string& result, const fs::path& trace) {
  const aic::io::TraceFile file(trace);
  const std::size_t summary = result.find("\"summary\": {");
  ASSERT_NE(summary, std::string::npos) << result;
  int metrics = 0;
  for (const auto& d : file.datasets()) {
    if (d.rfind("/summary/", 0) != 0) continue;
    ++metrics;
    const auto data = file.read(d);
    const std::string tag = "\"" + d.substr(9) + "\": ";
    const std::size_t at = result.find(tag, summary);
    ASSERT_NE(at, std::string::npos) << d;
    const char* text = result.c_str() + at + tag.size();
    const bool vector = *text == '[';
    EXPECT_EQ(vector, !data.shape.empty()) << d;
    if (vector) ++text;
    for (const double expected : data.values) {
      while (*text == ' ' || *text == ',') ++text;
      if (std::isnan(expected)) {
        EXPECT_EQ(std::string(text, 4), "null") << d;
        text += 4;
        continue;
      }
      char* end = nullptr;
      const double value = std::strtod(text, &end);
      EXPECT_EQ(std::memcmp(&value, &expected, sizeof value), 0) << d << ": " << value;
      text = end;
    }
  }
  EXPECT_GT(metrics, 20);
}

TEST(AicBatch, SummaryNumbersReadBackAsTheSameDoubles) {
  using aic::runner::json_summary_number;
  EXPECT_EQ(json_summary_number(0.0), "0.0");  // a float to a JSON reader, as in the trace
  EXPECT_EQ(json_summary_number(-0.0), "-0.0");
  EXPECT_EQ(json_summary_number(20000.0), "20000.0");
  EXPECT_EQ(json_summary_number(1e20), "1e+20");
  EXPECT_EQ(json_summary_number(0.1), "0.1");
  EXPECT_EQ(json_summary_number(std::nan("")), "null");
  EXPECT_EQ(json_summary_number(std::numeric_limits<double>::infinity()), "1e999");
  EXPECT_EQ(json_summary_number(-std::numeric_limits<double>::infinity()), "-1e999");
  EXPECT_TRUE(std::isinf(std::strtod("1e999", nullptr)));
  // Just inside the finite range and at its edges.
  for (const double v : {std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
                         std::numeric_limits<double>::min(),
                         std::numeric_limits<double>::denorm_min(), 1.0 / 3.0, -2.5e-300}) {
    const std::string text = json_summary_number(v);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
    EXPECT_NE(text.find_first_of(".e"), std::string::npos) << text;
  }
}

TEST(AicBatch, PointsGiveTheTracesOfAicSimWhateverTheThreads) {
  const auto dir = temp_dir("batch-same");
  std::vector<Point> points;
  for (int i = 0; i < 5; ++i) {
    points.push_back({"p" + std::to_string(i),
                      {"simulation.duration=0.15", "controller.proportional_gain=[" +
                                                       std::to_string(100 + 60 * i) + ", 300]"}});
  }
  points[3].overrides.push_back("output.content=summary");
  for (const auto& p : points) {
    std::vector<std::string> args = {config(kTest1), "-o", (dir / (p.folder + ".h5")).string(),
                                     "-q"};
    for (const auto& o : p.overrides) args.insert(args.end(), {"--set", o});
    ASSERT_EQ(run(args, dir).exit_code, 0);
  }
  for (const char* jobs : {"1", "3"}) {
    const auto sub = dir / ("j" + std::string(jobs));
    fs::create_directories(sub);
    const auto r = run_batch({write_points(sub, config(kTest1), points).string(), "-j", jobs}, sub);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    for (const auto& p : points) {
      const std::string result = slurp(sub / p.folder / "result.json");
      EXPECT_EQ(json_field(result, "status"), "completed") << result;
      EXPECT_EQ(json_field(result, "exit_code"), "0");
      EXPECT_EQ(json_field(result, "hash"), "hash-" + p.folder);
      EXPECT_NE(json_field(result, "source_revision"), "<absent>");
      // One timestamp form, ISO 8601 in UTC with Z: result.json's and the trace's.
      const std::regex utc(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)");
      EXPECT_TRUE(std::regex_match(json_field(result, "started_utc"), utc)) << result;
      EXPECT_TRUE(std::regex_match(
          aic::io::TraceFile(sub / p.folder / "trace.h5").attribute("created_utc"), utc));
      expect_same_trace(dir / (p.folder + ".h5"), sub / p.folder / "trace.h5");
      expect_summary_of_trace(result, sub / p.folder / "trace.h5");
      // Nothing but the three files: no temporary left.
      std::vector<std::string> files;
      for (const auto& e : fs::directory_iterator(sub / p.folder))
        files.push_back(e.path().filename().string());
      std::sort(files.begin(), files.end());
      EXPECT_EQ(files, (std::vector<std::string>{"log.txt", "result.json", "trace.h5"}));
    }
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 5) << r.out;
  }
}

// Each point ends as aic-sim would: a rejected scenario is a config_error (exit code 2) with
// aic-sim's message in log.txt and no trace; a diverged run keeps its partial trace (exit 1).
TEST(AicBatch, RejectedAndDivergedPointsAreRecordedAsAicSimEndsThem) {
  const auto dir = temp_dir("batch-outcomes");
  const auto points = write_points(dir, config(kTest1),
                                   {{"bad", {"simulation.duration=-1"}},
                                    {"diverged",
                                     {"simulation.duration=0.5", "arm.saturate_torque=false",
                                      "controller.proportional_gain=[1e12, 1e12]"}}});
  const auto r = run_batch({points.string(), "-j", "2"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string bad = slurp(dir / "bad" / "result.json");
  EXPECT_EQ(json_field(bad, "status"), "config_error");
  EXPECT_EQ(json_field(bad, "exit_code"), "2");
  EXPECT_EQ(json_field(bad, "status_message"),
            "--set simulation.duration=-1: simulation.duration: must be > 0, got -1");
  EXPECT_NE(slurp(dir / "bad" / "log.txt").find("aic-sim: invalid scenario:"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "bad" / "trace.h5"));
  const std::string diverged = slurp(dir / "diverged" / "result.json");
  EXPECT_EQ(json_field(diverged, "status"), "diverged") << diverged;
  EXPECT_EQ(json_field(diverged, "exit_code"), "1");
  EXPECT_EQ(aic::io::TraceFile(dir / "diverged" / "trace.h5").attribute("status"), "diverged");
}

// A point whose Ĵ is singular ends as aic-sim ends it: status singular, exit code 1, its trace.
TEST(AicBatch, SingularPointIsRecordedAsAicSimEndsIt) {
  const auto dir = temp_dir("batch-singular");
  const auto points = write_points(dir, config(kTest1),
                                   {{"singular",
                                     {"arm.initial.task_position=null", "arm.initial.elbow=null",
                                      "arm.initial.joint_position=[0.3, 0.0]"}}});
  const auto r = run_batch({points.string()}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string result = slurp(dir / "singular" / "result.json");
  EXPECT_EQ(json_field(result, "status"), "singular") << result;
  EXPECT_EQ(json_field(result, "exit_code"), "1");
  EXPECT_EQ(aic::io::TraceFile(dir / "singular" / "trace.h5").attribute("status"), "singular");
}

// The one-point-at-a-time schedule (--no-lockstep): each thread takes the next point when its own
// ends. The grouped schedule's promise is SigtermWhileLockstepGroupsRun... below.
TEST(AicBatch, SigtermKeepsFinishedPointsMarksRunningOnesInterruptedAndStartsNoMore) {
  const auto dir = temp_dir("batch-sigterm");
  const std::string longer = "simulation.duration=5000";  // minutes of work: stopped long before
  const auto points = write_points(dir, config(kTest1),
                                   {{"short", {"simulation.duration=0.05"}},
                                    {"long1", {longer, "output.content=summary"}},
                                    {"long2", {longer, "output.content=summary"}},
                                    {"never", {"simulation.duration=0.05"}}});
  const std::string cmd = quote(AIC_BATCH) + " " + quote(points.string()) +
                          " -j 2 --no-lockstep >" + quote((dir / "stdout.txt").string()) + " 2>" +
                          quote((dir / "stderr.txt").string()) + " </dev/null & echo $! >" +
                          quote((dir / "pid").string());
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(dir / "short" / "result.json") || !fs::exists(dir / "long2" / "log.txt") ||
         !fs::exists(dir / "pid")) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // long2 started when short ended; give it a moment to be inside its run.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const pid_t pid = std::stoi(slurp(dir / "pid"));
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  while (::kill(pid, 0) == 0 && !(fs::exists(dir / "long1" / "result.json") &&
                                  fs::exists(dir / "long2" / "result.json"))) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  while (::kill(pid, 0) == 0) {  // a zombie of the shell's child is reaped by init
    if (slurp("/proc/" + std::to_string(pid) + "/stat").find(") Z ") != std::string::npos) break;
    ASSERT_LT(std::chrono::steady_clock::now(), deadline);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(json_field(slurp(dir / "short" / "result.json"), "status"), "completed");
  for (const char* p : {"long1", "long2"}) {
    const std::string result = slurp(dir / p / "result.json");
    EXPECT_EQ(json_field(result, "status"), "interrupted") << p << ": " << result;
    EXPECT_EQ(json_field(result, "exit_code"), "1");
    EXPECT_EQ(aic::io::TraceFile(dir / p / "trace.h5").attribute("status"), "interrupted");
  }
  EXPECT_FALSE(fs::exists(dir / "never")) << "a point started after SIGTERM";
  EXPECT_NE(slurp(dir / "stderr.txt").find("aic-batch: stopped after 3 of 4 points"),
            std::string::npos)
      << slurp(dir / "stderr.txt");
}

// Points of one family with different derivative gains, `duration` seconds of Test 1 each with a
// summary-only trace: one lockstep family, its folders PREFIX0, PREFIX1, ...
std::vector<Point> family(const std::string& prefix, int count, const std::string& duration) {
  std::vector<Point> points;
  for (int i = 0; i < count; ++i) {
    const std::string gain = std::to_string(1500 + 100 * i);
    points.push_back({prefix + std::to_string(i),
                      {"simulation.duration=" + duration, "output.content=summary",
                       "controller.derivative_gain=[" + gain + ", " + gain + "]"}});
  }
  return points;
}

// Families of `size` points each, one after another.
std::vector<Point> families(const std::vector<std::pair<std::string, std::string>>& prefix_duration,
                            int size) {
  std::vector<Point> points;
  for (const auto& [prefix, duration] : prefix_duration) {
    const auto more = family(prefix, size, duration);
    points.insert(points.end(), more.begin(), more.end());
  }
  return points;
}

// The grouped schedule: four families of lockstep_lanes() points each on two threads go in groups
// of one family each: the short points finish, two groups of long ones run (one per thread), and
// the last group comes after. SIGTERM while the long groups run: every point of both groups ends
// interrupted at the same step as the others of its group, with its trace readable and
// interrupted; the finished ones are kept; the last group never starts.
TEST(AicBatch, SigtermWhileLockstepGroupsRunInterruptsEveryPointOfThemAndStartsNoMore) {
  const auto dir = temp_dir("batch-sigterm-lockstep");
  const int lanes = aic::runner::lockstep_lanes();
  // The long ones: minutes of work, stopped long before.
  const auto points =
      families({{"short", "0.05"}, {"a", "5000"}, {"b", "5000"}, {"never", "0.05"}}, lanes);
  const std::string cmd = quote(AIC_BATCH) + " " +
                          quote(write_points(dir, config(kTest1), points).string()) + " -j 2 >" +
                          quote((dir / "stdout.txt").string()) + " 2>" +
                          quote((dir / "stderr.txt").string()) + " </dev/null & echo $! >" +
                          quote((dir / "pid").string());
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  // The points of the group at `first` all have `file`.
  auto group_has = [&](int first, const char* file) {
    for (int i = first; i < first + lanes; ++i)
      if (!fs::exists(dir / points[i].folder / file)) return false;
    return true;
  };
  // A group's points get their log.txt as the group starts.
  while (!group_has(0, "result.json") || !group_has(lanes, "log.txt") ||
         !group_has(2 * lanes, "log.txt") || !fs::exists(dir / "pid")) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // inside their runs
  const pid_t pid = std::stoi(slurp(dir / "pid"));
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  while (::kill(pid, 0) == 0) {  // a zombie of the shell's child is reaped by init
    if (slurp("/proc/" + std::to_string(pid) + "/stat").find(") Z ") != std::string::npos) break;
    ASSERT_LT(std::chrono::steady_clock::now(), deadline);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (int i = 0; i < lanes; ++i) {
    EXPECT_EQ(json_field(slurp(dir / points[i].folder / "result.json"), "status"), "completed")
        << points[i].folder;
  }
  for (const int first : {lanes, 2 * lanes}) {
    std::set<std::string> stopped_at;  // "interrupted at t = ...": one step for the group
    for (int i = first; i < first + lanes; ++i) {
      const fs::path folder = dir / points[i].folder;
      const std::string result = slurp(folder / "result.json");
      EXPECT_EQ(json_field(result, "status"), "interrupted") << folder << ": " << result;
      EXPECT_EQ(json_field(result, "exit_code"), "1");
      const aic::io::TraceFile trace(folder / "trace.h5");
      EXPECT_EQ(trace.attribute("status"), "interrupted");
      EXPECT_EQ(trace.attribute("status_message"), json_field(result, "status_message"));
      stopped_at.insert(json_field(result, "status_message"));
    }
    EXPECT_EQ(stopped_at.size(), 1u) << "the points of the group at " << first << " stopped apart";
  }
  for (int i = 3 * lanes; i < 4 * lanes; ++i)
    EXPECT_FALSE(fs::exists(dir / points[i].folder)) << "a group started after SIGTERM";
  const std::string out = slurp(dir / "stdout.txt");
  EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 3 * lanes) << out;
  EXPECT_NE(slurp(dir / "stderr.txt")
                .find("aic-batch: stopped after " + std::to_string(3 * lanes) + " of " +
                      std::to_string(4 * lanes) + " points"),
            std::string::npos)
      << slurp(dir / "stderr.txt");
}

// The sweep that reads aic-batch's output is killed (or a pipe is closed): the first outcome
// it cannot print stops the batch as SIGTERM does, instead of a SIGPIPE that would end the
// process while another thread writes a point's result.json and leave its temporary file. Run one
// point at a time (--no-lockstep), so that which points start after the first outcome is known.
TEST(AicBatch, AClosedStandardOutputStopsTheBatchAsSigtermDoesAndLeavesNoTemporaryFile) {
  const auto dir = temp_dir("batch-closed-output");
  const std::string longer = "simulation.duration=5000";  // minutes of work: stopped long before
  const auto points = write_points(dir, config(kTest1),
                                   {{"short", {"simulation.duration=0.2"}},
                                    {"long", {longer, "output.content=summary"}},
                                    {"never1", {"simulation.duration=0.05"}},
                                    {"never2", {"simulation.duration=0.05"}}});
  // `true` has closed the pipe long before the first point (0.2 s of simulated time) ends.
  const std::string cmd = "{ " + quote(AIC_BATCH) + " " + quote(points.string()) +
                          " -j 2 --no-lockstep 2>" + quote((dir / "stderr.txt").string()) +
                          " </dev/null; echo $? >" + quote((dir / "code").string()) + "; } | true";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(slurp(dir / "code"), "1\n") << "141 is a death by SIGPIPE";
  EXPECT_EQ(json_field(slurp(dir / "short" / "result.json"), "status"), "completed");
  const std::string result = slurp(dir / "long" / "result.json");
  EXPECT_EQ(json_field(result, "status"), "interrupted") << result;
  for (const char* p : {"never1", "never2"})
    EXPECT_FALSE(fs::exists(dir / p)) << "a point started after the output closed";
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  EXPECT_NE(slurp(dir / "stderr.txt")
                .find("aic-batch: standard output closed; stopped after 2 of 4 points"),
            std::string::npos)
      << slurp(dir / "stderr.txt");
}

TEST(AicBatch, BadPointsFileIsAUsageErrorNamingTheLine) {
  const auto dir = temp_dir("batch-badfile");
  { std::ofstream(dir / "points.tsv") << "# comment\nonly-a-folder\n"; }
  const auto r = run_batch({(dir / "points.tsv").string()}, dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "aic-batch: " + (dir / "points.tsv").string() +
                       ":2: expected FOLDER, HASH, BASE and KEY=VALUE overrides separated by "
                       "tabs\n");
}

}  // namespace

// --resolve answers, for every point, what aic-sim --print-config prints: the resolved scenario
// byte for byte (exit code 0), or aic-sim's error (exit code 2), in point order, on -j threads.
TEST(AicBatch, ResolveAnswersWhatAicSimPrintConfigPrintsForEachPoint) {
  const auto dir = temp_dir("batch-resolve");
  const std::vector<Point> points = {
      {"a", {"simulation.duration=0.5"}},
      {"typo", {"controller.proportional_gian=[1, 1]"}},
      {"b", {"controller.proportional_gain=[123, 456]", "output.content=summary"}},
      {"unreachable", {"arm.initial.task_position=[2.0, 0.0]"}},
      {"plain", {}}};
  const auto r =
      run_batch({write_points(dir, config(kTest1), points).string(), "--resolve", "-j", "3"}, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  std::size_t at = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::vector<std::string> args = {config(kTest1), "--print-config"};
    for (const auto& o : points[i].overrides) args.insert(args.end(), {"--set", o});
    const auto sim = run(args, dir);
    const std::size_t end = r.out.find('\n', at);
    ASSERT_NE(end, std::string::npos) << "no answer for point " << i;
    const std::string header = r.out.substr(at, end - at);
    const std::string text = sim.exit_code == 0 ? sim.out : sim.err;
    EXPECT_EQ(header, std::to_string(i) + "\t" + std::to_string(sim.exit_code) + "\t" +
                          std::to_string(text.size()));
    EXPECT_EQ(r.out.substr(end + 1, text.size()), text) << points[i].folder;
    at = end + 1 + text.size();
  }
  EXPECT_EQ(at, r.out.size());
  EXPECT_FALSE(fs::exists(dir / "a")) << "--resolve runs nothing";
}

namespace {

using namespace e2e;

// aic-batch's stdout, INDEX<TAB>STATUS<TAB>MESSAGE a line, by index.
std::map<std::size_t, std::pair<std::string, std::string>> point_lines(const std::string& out) {
  std::map<std::size_t, std::pair<std::string, std::string>> lines;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    const std::size_t a = line.find('\t'), b = line.find('\t', a + 1);
    EXPECT_NE(b, std::string::npos) << line;
    if (b == std::string::npos) continue;
    EXPECT_TRUE(lines
                    .emplace(std::stoul(line.substr(0, a)),
                             std::pair{line.substr(a + 1, b - a - 1), line.substr(b + 1)})
                    .second)
        << "two lines for one point: " << line;
  }
  return lines;
}

bool has_temporary_file(const fs::path& folder) {
  for (const auto& e : fs::directory_iterator(folder))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) return true;
  return false;
}

// Short points, each 0.05 s of Test 1 with a summary-only trace.
std::vector<Point> short_points(const std::vector<std::string>& folders) {
  std::vector<Point> points;
  for (const auto& f : folders)
    points.push_back({f, {"simulation.duration=0.05", "output.content=summary"}});
  return points;
}

// The environment that makes every write to a file whose path holds `needle` fail with `error`
// (fail_writes.cpp preloaded).
std::vector<std::string> failing_writes(const std::string& needle, int error) {
  std::string asan = std::getenv("ASAN_OPTIONS") ? std::getenv("ASAN_OPTIONS") : "";
  asan += std::string(asan.empty() ? "" : ":") + "verify_asan_link_order=0";
  return {std::string("LD_PRELOAD=") + AIC_FAIL_WRITES, "ASAN_OPTIONS=" + asan,
          "AIC_FAIL_WRITES_PATH=" + needle, "AIC_FAIL_WRITES_AFTER=0",
          "AIC_FAIL_WRITES_ERRNO=" + std::to_string(error)};
}

// A full disk met while writing result.json, in whichever of the two threads: each point that
// met it is reported failed with the reason and keeps no result.json (a resume runs it again),
// no further point starts, aic-batch says it stopped and exits 1; no temporary file is left.
// Without the fault the same points file then runs every point. One point at a time
// (--no-lockstep); FullDiskWhileALockstepGroupWritesItsResults... below is the grouped schedule.
TEST(AicBatch, FullDiskWhileWritingAResultStopsTheBatchCleanlyOnTwoThreads) {
  const auto dir = temp_dir("batch-full-result");
  const std::vector<std::string> names = {"p0", "p1", "p2", "p3", "p4", "p5"};
  const auto points = write_points(dir, config(kTest1), short_points(names));
  const auto r = run_batch({points.string(), "-j", "2", "--no-lockstep"}, dir,
                           failing_writes("result.json.tmp-", ENOSPC));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto lines = point_lines(r.out);
  // Each thread stops after the point it was running: one or two points ran.
  EXPECT_GE(lines.size(), 1u) << r.out;
  EXPECT_LE(lines.size(), 2u) << r.out;
  for (const auto& [i, line] : lines) {
    const fs::path folder = dir / names.at(i);
    EXPECT_EQ(line.first, "failed");
    EXPECT_EQ(line.second,
              "cannot write " + (folder / "result.json").string() + ": no space left on device");
    EXPECT_FALSE(fs::exists(folder / "result.json"));
    EXPECT_FALSE(has_temporary_file(folder));
    EXPECT_EQ(aic::io::TraceFile(folder / "trace.h5").attribute("status"), "completed");
  }
  std::size_t started = 0;
  for (const auto& n : names) started += fs::exists(dir / n);
  EXPECT_EQ(started, lines.size()) << "a point started after the disk was found full";
  EXPECT_EQ(r.err, "aic-batch: stopped after " + std::to_string(lines.size()) + " of 6 points\n");

  const auto again = run_batch({points.string(), "-j", "2"}, dir);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  for (const auto& n : names)
    EXPECT_EQ(json_field(slurp(dir / n / "result.json"), "status"), "completed") << n;
}

// The grouped schedule: three families of lockstep_lanes() points each on two threads run as
// three lockstep groups. A full disk met while writing their result.json: every point of each
// group under way (the first, or the first two) is reported failed with the reason and keeps no
// result.json nor a temporary file; the third group never starts; aic-batch says it stopped and
// exits 1. Without the fault the same points file then runs every point.
TEST(AicBatch, FullDiskWhileALockstepGroupWritesItsResultsStopsTheBatchCleanlyOnTwoThreads) {
  const auto dir = temp_dir("batch-full-result-lockstep");
  const std::size_t lanes = static_cast<std::size_t>(aic::runner::lockstep_lanes());
  const auto points =
      families({{"a", "0.05"}, {"b", "0.05"}, {"c", "0.05"}}, static_cast<int>(lanes));
  const auto file = write_points(dir, config(kTest1), points);
  const auto r =
      run_batch({file.string(), "-j", "2"}, dir, failing_writes("result.json.tmp-", ENOSPC));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto lines = point_lines(r.out);
  // Each thread stops after the group it was running: the first group, or the first two.
  std::vector<std::size_t> indices;
  for (const auto& [i, line] : lines) indices.push_back(i);
  std::vector<std::size_t> one(lanes), two(2 * lanes);
  std::iota(one.begin(), one.end(), 0);
  std::iota(two.begin(), two.end(), 0);
  EXPECT_TRUE(indices == one || indices == two) << r.out;
  for (const auto& [i, line] : lines) {
    const fs::path folder = dir / points.at(i).folder;
    EXPECT_EQ(line.first, "failed");
    EXPECT_EQ(line.second,
              "cannot write " + (folder / "result.json").string() + ": no space left on device");
    EXPECT_FALSE(fs::exists(folder / "result.json"));
    EXPECT_FALSE(has_temporary_file(folder));
    EXPECT_EQ(aic::io::TraceFile(folder / "trace.h5").attribute("status"), "completed");
  }
  std::size_t started = 0;
  for (const auto& p : points) started += fs::exists(dir / p.folder);
  EXPECT_EQ(started, lines.size()) << "a group started after the disk was found full";
  EXPECT_EQ(r.err, "aic-batch: stopped after " + std::to_string(lines.size()) + " of " +
                       std::to_string(points.size()) + " points\n");

  const auto again = run_batch({file.string(), "-j", "2"}, dir);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  for (const auto& p : points)
    EXPECT_EQ(json_field(slurp(dir / p.folder / "result.json"), "status"), "completed") << p.folder;
}

// The grouped schedule, a full disk met while a lockstep group writes its traces (a tmpfs of
// 850 kB; a full trace of 1 s takes about 390 kB): the first group of two on one thread fills it.
// Each point of that group ends as a point alone would, its files agreeing: completed with its
// whole trace, or failed with the reason and no trace (never a trace of one outcome beside a
// result.json of another); the second group never starts; no temporary file is left; after
// space is freed the same points file completes every point.
TEST(AicBatch, FullDiskWhileALockstepGroupWritesItsTracesLeavesEachPointsFilesAgreeing) {
  const auto dir = temp_dir("batch-full-trace-lockstep");
  const auto disk = dir / "disk";
  Tmpfs tmpfs(disk, "size=850k");
  if (!tmpfs.mounted()) GTEST_SKIP() << tmpfs.why_not();
  const int lanes = aic::runner::lockstep_lanes();
  std::vector<Point> points;
  for (const auto& p : families({{"disk/a", "1"}, {"disk/b", "1"}}, lanes))
    points.push_back({p.folder, {p.overrides[0], p.overrides[2]}});  // full traces
  const auto file = write_points(dir, config(kTest1), points);
  const auto r = run_batch({file.string(), "-j", "1"}, dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const auto lines = point_lines(r.out);
  // The group's run fails as a whole at the first trace that cannot be written; its points then
  // run alone, each with its own outcome, until one finds the disk full: no point after it runs.
  ASSERT_GE(lines.size(), 1u) << r.out;
  ASSERT_LE(lines.size(), static_cast<std::size_t>(lanes)) << r.out;
  for (std::size_t i = 0; i < static_cast<std::size_t>(lanes); ++i) {
    if (!lines.count(i)) {
      EXPECT_FALSE(fs::exists(dir / points[i].folder / "result.json")) << points[i].folder;
      EXPECT_FALSE(fs::exists(dir / points[i].folder / "trace.h5")) << points[i].folder;
    }
  }
  int failed = 0;
  for (const auto& [i, line] : lines) {
    ASSERT_LT(i, static_cast<std::size_t>(lanes)) << r.out;
    const fs::path folder = dir / points.at(i).folder;
    const std::string result = slurp(folder / "result.json");
    EXPECT_EQ(json_field(result, "status"), line.first) << folder;
    if (line.first == "completed") {
      EXPECT_EQ(aic::io::TraceFile(folder / "trace.h5").attribute("status"), "completed");
      continue;
    }
    ++failed;
    EXPECT_EQ(line.first, "failed") << folder;
    EXPECT_EQ(line.second.rfind("cannot write trace 'trace.h5': no space left on device", 0), 0u)
        << line.second;
    EXPECT_FALSE(fs::exists(folder / "trace.h5"))
        << folder << ": a trace beside a failed result.json";
  }
  EXPECT_GE(failed, 1) << "the disk did not fill";
  for (int i = lanes; i < 2 * lanes; ++i)
    EXPECT_FALSE(fs::exists(dir / points[i].folder)) << "a group started after the disk was full";
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  EXPECT_EQ(r.err, "aic-batch: stopped after " + std::to_string(lines.size()) + " of " +
                       std::to_string(2 * lanes) + " points\n");

  tmpfs.remount("size=8m");
  const auto again = run_batch({file.string(), "-j", "1"}, dir);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  for (const auto& p : points) {
    EXPECT_EQ(json_field(slurp(dir / p.folder / "result.json"), "status"), "completed") << p.folder;
    EXPECT_EQ(aic::io::TraceFile(dir / p.folder / "trace.h5").attribute("status"), "completed");
  }
}

// A regular file where a point's folder goes fails that point only, with the reason; the file is
// left as it was and the other points run.
TEST(AicBatch, AFileWhereAPointsFolderGoesFailsThatPointOnlyOnTwoThreads) {
  const auto dir = temp_dir("batch-file-in-the-way");
  { std::ofstream(dir / "blocked") << "not a folder\n"; }
  const std::vector<std::string> names = {"a", "blocked", "b", "c"};
  const auto r =
      run_batch({write_points(dir, config(kTest1), short_points(names)).string(), "-j", "2"}, dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto lines = point_lines(r.out);
  ASSERT_EQ(lines.size(), 4u) << r.out;
  using Line = std::pair<std::string, std::string>;
  EXPECT_EQ(lines.at(1), Line("failed", "cannot create the folder " + (dir / "blocked").string() +
                                            ": not a directory"));
  EXPECT_EQ(slurp(dir / "blocked"), "not a folder\n");
  for (const std::size_t i : {0u, 2u, 3u}) {
    EXPECT_EQ(lines.at(i).first, "completed") << lines.at(i).second;
    EXPECT_EQ(json_field(slurp(dir / names[i] / "result.json"), "status"), "completed");
  }
}

// A sweep folder that cannot be written (a read-only file system; as root, permission bits do
// not stop writes, so a read-only tmpfs): a new point's folder cannot be created, and an earlier
// sweep's point folder cannot take its log; each point fails with the reason, before it
// integrates (each would take hours), nothing in the folder changes, and aic-batch ends as after
// any failed points.
TEST(AicBatch, AReadOnlySweepFolderFailsEachPointWithTheReasonOnTwoThreads) {
  const auto dir = temp_dir("batch-read-only");
  const auto sweep = dir / "sweep";
  std::optional<Tmpfs> tmpfs;
  if (::geteuid() == 0) {
    tmpfs.emplace(sweep, "size=64k");
    if (!tmpfs->mounted()) GTEST_SKIP() << tmpfs->why_not();
  }
  fs::create_directories(sweep / "old");
  { std::ofstream(sweep / "old" / "log.txt") << "an earlier run\n"; }
  if (tmpfs) {
    tmpfs->remount("size=64k", MS_RDONLY);
  } else {
    fs::permissions(sweep / "old", fs::perms::owner_read | fs::perms::owner_exec);
    fs::permissions(sweep, fs::perms::owner_read | fs::perms::owner_exec);
  }
  const std::string reason = tmpfs ? "read-only file system" : "permission denied";
  std::vector<Point> points;
  for (const char* name : {"sweep/new1", "sweep/old", "sweep/new2"})
    points.push_back({name, {"simulation.duration=1e5", "output.content=summary"}});
  const auto r = run_batch({write_points(dir, config(kTest1), points).string(), "-j", "2"}, dir);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  using Line = std::pair<std::string, std::string>;
  const auto lines = point_lines(r.out);
  ASSERT_EQ(lines.size(), 3u) << r.out;
  EXPECT_EQ(lines.at(0), Line("failed", "cannot create the folder " + (sweep / "new1").string() +
                                            ": " + reason));
  EXPECT_EQ(lines.at(1),
            Line("failed", "cannot write " + (sweep / "old" / "log.txt").string() + ": " + reason));
  EXPECT_EQ(lines.at(2), Line("failed", "cannot create the folder " + (sweep / "new2").string() +
                                            ": " + reason));
  std::vector<std::string> left;
  for (const auto& e : fs::recursive_directory_iterator(sweep))
    left.push_back(fs::relative(e.path(), sweep).string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"old", "old/log.txt"}));
  EXPECT_EQ(slurp(sweep / "old" / "log.txt"), "an earlier run\n");
  if (!tmpfs) {
    fs::permissions(sweep, fs::perms::owner_all);
    fs::permissions(sweep / "old", fs::perms::owner_all);
  }
}

// A point that runs out of memory (its scenario does not fit under a memory limit) fails alone,
// as aic-sim ends: result.json says failed with exit code 1, log.txt has aic-sim's line; the
// other points run. --resolve answers what aic-sim --print-config answers under the same limit.
TEST(AicBatch, APointOutOfMemoryFailsThatPointOnlyOnTwoThreads) {
  if (!kMemoryLimitsWork) GTEST_SKIP() << "no address-space limit under the sanitizers";
  const auto dir = temp_dir("batch-out-of-memory");
  const std::string big = big_scenario(dir).string();
  const std::string small = config(kTest1);
  const fs::path file = dir / "points.tsv";
  {
    std::ofstream out(file);
    for (const auto& [name, base] : std::vector<std::pair<std::string, std::string>>{
             {"big1", big}, {"small1", small}, {"big2", big}, {"small2", small}})
      out << (dir / name).string() << "\thash\t" << base
          << "\tsimulation.duration=0.05\toutput.content=summary\n";
  }
  const auto r = run_with_memory_limit(AIC_BATCH, {file.string(), "-j", "2"}, dir, kSmallMemoryKib);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const auto lines = point_lines(r.out);
  ASSERT_EQ(lines.size(), 4u) << r.out;
  for (const char* name : {"big1", "big2"}) {
    const std::string result = slurp(dir / name / "result.json");
    EXPECT_EQ(json_field(result, "status"), "failed") << result;
    EXPECT_EQ(json_field(result, "exit_code"), "1");
    EXPECT_EQ(json_field(result, "status_message"), "out of memory");
    const std::string log = slurp(dir / name / "log.txt");
    EXPECT_EQ(log.substr(log.rfind('\n', log.size() - 2) + 1), "aic-sim: out of memory\n");
  }
  EXPECT_EQ(lines.at(0).first, "failed");
  EXPECT_EQ(lines.at(0).second, "out of memory");
  EXPECT_EQ(lines.at(1).first, "completed");
  EXPECT_EQ(lines.at(3).first, "completed");

  const auto resolved = run_with_memory_limit(AIC_BATCH, {file.string(), "--resolve", "-j", "2"},
                                              dir, kSmallMemoryKib);
  EXPECT_EQ(resolved.exit_code, 0) << resolved.err;
  EXPECT_EQ(resolved.out.substr(0, resolved.out.find('\n') + 1), "0\t1\t23\n");
  EXPECT_EQ(resolved.out.substr(resolved.out.find('\n') + 1, 23), "aic-sim: out of memory\n");
  const auto sim = run_with_memory_limit(AIC_SIM, {big, "--print-config"}, dir, kSmallMemoryKib);
  EXPECT_EQ(sim.exit_code, 1);
  EXPECT_EQ(sim.err, "aic-sim: out of memory\n");
}

// An exception that is no point's own (here from the source of points, as a points file changed
// under the batch would throw) stops the batch: the points already taken finish and are
// reported, none starts after it, and run_batch throws it from the calling thread once both
// threads have ended. One point at a time (lockstep off): each thread asks the source for one
// point; ...InLockstep below is the grouped schedule, where one thread asks for several.
TEST(AicBatch, AnExceptionOutsideAPointStopsTheBatchAndIsThrownFromTheCallingThread) {
  const auto dir = temp_dir("batch-source-throws");
  std::mutex mutex;
  int asked = 0;
  const aic::runner::PointSource source = [&]() -> std::optional<aic::runner::BatchPoint> {
    // Called by one thread at a time (run_batch's contract), so `asked` needs no lock.
    if (++asked > 2) throw std::runtime_error("the points file changed");
    return aic::runner::BatchPoint{dir / ("p" + std::to_string(asked)),
                                   "hash",
                                   config(kTest1),
                                   {"simulation.duration=0.05", "output.content=summary"}};
  };
  std::vector<std::size_t> reported;
  try {
    aic::runner::run_batch(
        source, 2, nullptr,
        [&](std::size_t i, const aic::runner::BatchOutcome& o) {
          const std::lock_guard<std::mutex> lock(mutex);
          EXPECT_EQ(o.status, "completed") << o.message;
          reported.push_back(i);
        },
        false);
    ADD_FAILURE() << "run_batch returned";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "the points file changed");
  }
  std::sort(reported.begin(), reported.end());
  EXPECT_EQ(reported, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(asked, 3) << "the source was asked again after it threw";
  for (const char* p : {"p1", "p2"})
    EXPECT_EQ(json_field(slurp(dir / p / "result.json"), "status"), "completed") << p;
}

// The grouped schedule: one thread asks the source for a group of points and it throws on the
// third. The two points it gave run (in lockstep) and are reported; the source is not asked
// again; and the exception, no point's own, is still thrown from the calling thread once both
// threads have ended, as with one point at a time.
TEST(AicBatch,
     AnExceptionOutsideAPointInLockstepRunsThePointsTakenAndIsThrownFromTheCallingThread) {
  ASSERT_GE(aic::runner::lockstep_lanes(), 3) << "a group of three points is asked for";
  const auto dir = temp_dir("batch-source-throws-lockstep");
  std::mutex mutex;
  int asked = 0;
  const aic::runner::PointSource source = [&]() -> std::optional<aic::runner::BatchPoint> {
    if (++asked > 2) throw std::runtime_error("the points file changed");
    return aic::runner::BatchPoint{dir / ("p" + std::to_string(asked)), "hash", config(kTest1),
                                   family("p", 2, "0.05").at(asked - 1).overrides};
  };
  std::vector<std::size_t> reported;
  try {
    aic::runner::run_batch(source, 2, nullptr,
                           [&](std::size_t i, const aic::runner::BatchOutcome& o) {
                             const std::lock_guard<std::mutex> lock(mutex);
                             EXPECT_EQ(o.status, "completed") << o.message;
                             reported.push_back(i);
                           });
    ADD_FAILURE() << "run_batch returned: the source's exception was lost";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "the points file changed");
  }
  std::sort(reported.begin(), reported.end());
  EXPECT_EQ(reported, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(asked, 3) << "the source was asked again after it threw";
  for (const char* p : {"p1", "p2"})
    EXPECT_EQ(json_field(slurp(dir / p / "result.json"), "status"), "completed") << p;
}

}  // namespace
