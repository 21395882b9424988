#include "aic/runner/batch.hpp"

#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <exception>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <vector>

#include "aic/io/scenario.hpp"
#include "aic/io/temporary_file.hpp"
#include "aic/io/text.hpp"
#include "aic/io/trace.hpp"
#include "aic/program/errors.hpp"
#include "aic/runner/runner.hpp"

namespace aic::runner {
namespace {

// One form of each for every file aic writes (aic/io/text.hpp, aic/io/temporary_file.hpp).
using io::json_string;
using io::os_reason;
using io::utc_now;
using io::write_atomically;

}  // namespace

std::string json_summary_number(double value) {
  if (std::isnan(value)) return "null";
  if (std::isinf(value)) return value > 0 ? "1e999" : "-1e999";
  char buffer[32];
  const auto written = std::to_chars(buffer, buffer + sizeof buffer, value);
  std::string text(buffer, written.ptr);
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

namespace {

// The "summary" member of result.json: the values of the trace's /summary datasets, by name in
// the order HDF5 lists them (byte order), a vector-valued metric as an array.
std::string json_summary(std::vector<simulation::Metric> metrics) {
  std::sort(metrics.begin(), metrics.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  std::string out = "{";
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    const simulation::Metric& m = metrics[i];
    out += (i ? ",\n  " : "\n  ") + json_string(m.name) + ": ";
    if (m.scalar && m.values.size() == 1) {
      out += json_summary_number(m.values[0]);
      continue;
    }
    out += "[";
    for (std::size_t j = 0; j < m.values.size(); ++j)
      out += (j ? ", " : "") + json_summary_number(m.values[j]);
    out += "]";
  }
  return out + (metrics.empty() ? "}" : "\n }");
}

// The "verdict" and "criteria" members of result.json: "pass", "fail" or "no criteria", and
// each criterion's metric, bound, relation, value and outcome.
std::string json_verdict(const VerdictResult& verdict) {
  std::string out = ",\n \"verdict\": " + json_string(to_string(verdict)) + ",\n \"criteria\": {";
  for (std::size_t i = 0; i < verdict.criteria.size(); ++i) {
    const CriterionResult& c = verdict.criteria[i];
    out += (i ? ",\n  " : "\n  ") + json_string(c.name) +
           ": {\"metric\": " + json_string(c.metric) +
           ", \"relation\": " + json_string(c.at_most ? "<=" : ">=") +
           ", \"bound\": " + json_summary_number(c.bound) +
           ", \"value\": " + json_summary_number(c.value) +
           ", \"pass\": " + (c.pass ? "true" : "false") + "}";
  }
  return out + (verdict.criteria.empty() ? "}" : "\n }");
}

// Words of a command line as a shell would need them (as the sweep's log quotes them).
std::string quoted(const std::string& word) {
  bool plain = !word.empty();
  for (const char c : word)
    if (!(std::isalnum(static_cast<unsigned char>(c)) ||
          std::string("-_./=,:+[]").find(c) != std::string::npos))
      plain = false;
  if (plain) return word;
  std::string out = "'";
  for (const char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

bool is_disk_full(int error) {
  return error == ENOSPC || error == EDQUOT;
}

// A point whose own files cannot be written: failed with the reason (exit code 1, as aic-sim's
// for a trace it cannot write); a full disk stops the batch.
BatchOutcome files_failed(const std::string& what, int error) {
  return {"failed", 1, what + ": " + os_reason(error), 0.0, is_disk_full(error)};
}

// aic-sim runs in the point's folder with -o trace.h5 and its messages say 'trace.h5'; the
// threads of one process share a working folder, so they write FOLDER/trace.h5 and say the same.
std::string as_in_the_folder(std::string text, const std::filesystem::path& trace) {
  const std::string full = trace.string();
  for (std::size_t at; (at = text.find(full)) != std::string::npos;)
    text.replace(at, full.size(), "trace.h5");
  return text;
}

std::string last_line(const std::string& text) {
  std::istringstream lines(text);
  std::string last;
  for (std::string line; std::getline(lines, line);)
    if (line.find_first_not_of(" \t") != std::string::npos) last = line;
  return last;
}

}  // namespace

namespace {

// Runs `work` on `threads` threads, the calling one among them. The first exception that
// escapes one of them sets stopped() (the others' work checks it and ends) and is thrown again
// by run_on once every thread has ended, from the calling thread: never std::terminate.
class StopOnError {
 public:
  static constexpr const char* kThreadName = "aic-batch";
  bool stopped() const { return stopped_.load(); }
  template <class Work>
  void run_on(unsigned threads, Work& work) {
    auto guarded = [this, &work] {
      try {
        work();
      } catch (...) {
        const std::lock_guard<std::mutex> lock(mutex_);
        if (!first_) first_ = std::current_exception();
        stopped_.store(true);
      }
    };
    std::vector<std::thread> pool;
    try {
      for (unsigned t = 1; t < std::max(1u, threads); ++t) {
        pool.emplace_back([&guarded] {
          // Named, so that a host (a Python process) can tell the engine's threads from its own.
          ::pthread_setname_np(::pthread_self(), kThreadName);
          guarded();
        });
      }
    } catch (const std::system_error&) {  // no more threads: the ones started do the work
    }
    guarded();
    for (auto& t : pool) t.join();
    if (first_) std::rethrow_exception(first_);
  }

 private:
  std::atomic<bool> stopped_{false};
  std::mutex mutex_;
  std::exception_ptr first_;
};

// One line of a points file: nothing for a blank or comment line. Throws naming the line.
std::optional<BatchPoint> parse_point(const std::filesystem::path& file, int number,
                                      const std::string& line) {
  if (line.empty() || line.front() == '#') return std::nullopt;
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (std::size_t tab; (tab = line.find('\t', start)) != std::string::npos; start = tab + 1)
    fields.push_back(line.substr(start, tab - start));
  fields.push_back(line.substr(start));
  if (fields.size() < 3 || fields[0].empty() || fields[2].empty()) {
    throw std::runtime_error(file.string() + ":" + std::to_string(number) +
                             ": expected FOLDER, HASH, BASE and KEY=VALUE overrides separated "
                             "by tabs");
  }
  BatchPoint p{fields[0], fields[1], fields[2], {fields.begin() + 3, fields.end()}};
  for (const auto& o : p.overrides) {
    if (o.find('=') == std::string::npos) {
      throw std::runtime_error(file.string() + ":" + std::to_string(number) + ": override '" + o +
                               "' is not KEY=VALUE");
    }
  }
  return p;
}

}  // namespace

std::vector<BatchPoint> read_points(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read the points file " + file.string());
  std::vector<BatchPoint> points;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    if (auto p = parse_point(file, ++number, line)) points.push_back(std::move(*p));
  }
  return points;
}

std::pair<std::size_t, PointSource> stream_points(const std::filesystem::path& file) {
  std::size_t count = 0;
  {
    std::ifstream in(file);
    if (!in) throw std::runtime_error("cannot read the points file " + file.string());
    int number = 0;
    for (std::string line; std::getline(in, line);)
      if (parse_point(file, ++number, line)) ++count;
  }
  auto in = std::make_shared<std::ifstream>(file);
  if (!*in) throw std::runtime_error("cannot read the points file " + file.string());
  auto number = std::make_shared<int>(0);
  PointSource source = [file, in, number]() -> std::optional<BatchPoint> {
    for (std::string line; std::getline(*in, line);) {
      if (auto p = parse_point(file, ++*number, line)) return p;
    }
    return std::nullopt;
  };
  return {count, std::move(source)};
}

ResolvedPoint resolve_point(const std::string& base, const std::vector<std::string>& overrides) {
  try {
    const io::Scenario scenario = io::load_scenario(base, overrides);
    try {
      check_scenario(scenario);
    } catch (const io::ConfigError& e) {  // only the physics rejects it: name the file
      std::vector<std::string> problems;
      for (const auto& p : e.problems()) problems.push_back(base + ": " + p);
      throw io::ConfigError(problems);
    }
    return {0, io::to_yaml(scenario)};
  } catch (const io::ConfigError& e) {
    return {2, std::string("aic-sim: invalid scenario:\n") + e.what() + "\n"};
  } catch (const io::IoError& e) {
    return {2, std::string("aic-sim: ") + e.what() + "\n"};
  } catch (const std::exception& e) {  // out of memory: what aic-sim's main says of it
    return {1, "aic-sim: " + program::describe(e) + "\n"};
  }
}

void resolve_points(const std::vector<BatchPoint>& points, unsigned threads,
                    const std::function<void(std::size_t, const ResolvedPoint&)>& done) {
  // Resolved in blocks, each block on the threads, then reported in order: memory stays that of
  // one block whatever the number of points.
  const std::size_t block = 256;
  std::vector<ResolvedPoint> answers(block);
  for (std::size_t first = 0; first < points.size(); first += block) {
    const std::size_t count = std::min(block, points.size() - first);
    std::atomic<std::size_t> next{0};
    StopOnError error;
    auto work = [&] {
      for (std::size_t i; !error.stopped() && (i = next.fetch_add(1)) < count;)
        answers[i] = resolve_point(points[first + i].base, points[first + i].overrides);
    };
    error.run_on(std::min<unsigned>(threads, static_cast<unsigned>(count)), work);
    for (std::size_t i = 0; i < count; ++i) {
      done(first + i, answers[i]);
      answers[i] = {};
    }
  }
}

namespace {

// A point made ready to run: its folder made, its old result.json and trace.h5 removed, the
// header of its log written; or the outcome that ended it before (a folder or a log that cannot
// be made or written: there would be nowhere to keep what it gives).
struct PreparedPoint {
  const BatchPoint* point = nullptr;
  std::chrono::steady_clock::time_point started;
  std::string started_utc;
  std::filesystem::path trace, log_file;
  std::string log;
  std::optional<BatchOutcome> ended;
  double seconds_since_start() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }
};

PreparedPoint prepare_point(const BatchPoint& point) {
  PreparedPoint p;
  p.point = &point;
  p.started = std::chrono::steady_clock::now();
  p.started_utc = utc_now();
  std::error_code made;
  std::filesystem::create_directories(point.folder, made);
  if (made) {
    p.ended = files_failed("cannot create the folder " + point.folder.string(), made.value());
    p.ended->elapsed = p.seconds_since_start();
    return p;
  }
  for (const char* stale : {"result.json", "trace.h5"}) {
    std::error_code ec;
    std::filesystem::remove(point.folder / stale, ec);
  }
  p.trace = point.folder / "trace.h5";
  std::string command = "aic-sim " + quoted(point.base);
  for (const auto& o : point.overrides) command += " --set " + quoted(o);
  command += " -o trace.h5 --quiet";
  char host[256] = "localhost";
  ::gethostname(host, sizeof host - 1);
  p.log = "# " + command + "\n# run by aic-batch (" + source_revision() + "), started " +
          p.started_utc + " on " + host + "\n";
  // The header first (a point under way shows in its folder), the whole log when it ends.
  p.log_file = point.folder / "log.txt";
  if (const int error = write_atomically(p.log_file, p.log)) {
    p.ended = files_failed("cannot write " + p.log_file.string(), error);
    p.ended->elapsed = p.seconds_since_start();
  }
  return p;
}

// The point's scenario and its run (`run`, given the loaded scenario), with what aic-sim would
// have printed and exited with; then its log completed and its result.json written.
BatchOutcome complete_point(const PreparedPoint& p,
                            const std::function<RunReport(const io::Scenario&)>& run,
                            const io::Scenario* loaded = nullptr) {
  if (p.ended) return *p.ended;
  const BatchPoint& point = *p.point;
  BatchOutcome outcome;
  std::optional<std::string> summary;  // of the trace written, when one was
  std::string verdict;                 // its verdict members, when a trace was written
  std::string errors;                  // what aic-sim would print on stderr
  try {
    const io::Scenario scenario =
        loaded != nullptr ? *loaded : io::load_scenario(point.base, point.overrides);
    RunReport report;
    try {
      report = run(scenario);
    } catch (const io::ConfigError& e) {  // only the physics rejects it: name the file
      std::vector<std::string> problems;
      for (const auto& problem : e.problems()) problems.push_back(point.base + ": " + problem);
      throw io::ConfigError(problems);
    }
    outcome.status = simulation::to_string(report.result.status);
    outcome.message = report.result.message;
    summary = json_summary(report.result.summary);
    verdict = json_verdict(report.verdict);
    if (report.result.status == simulation::RunStatus::kCompleted) {
      outcome.exit_code = 0;
    } else {
      outcome.exit_code = 1;
      errors = "aic-sim: run " + outcome.status + ": " + report.result.message +
               "; partial trace written to " + report.output.string() + "\n";
    }
  } catch (const io::ConfigError& e) {
    errors = std::string("aic-sim: invalid scenario:\n") + e.what() + "\n";
    outcome = {"config_error", 2, last_line(errors), 0.0};
  } catch (const io::WriteError& e) {
    errors = std::string("aic-sim: ") + e.what() + "\n";
    outcome = {"failed", 1, e.what(), 0.0, is_disk_full(e.error_number())};
  } catch (const io::IoError& e) {
    errors = std::string("aic-sim: ") + e.what() + "\n";
    outcome = {"config_error", 2, last_line(errors), 0.0};
  } catch (const std::exception& e) {  // out of memory: what aic-sim's main says of it
    outcome = {"failed", 1, program::describe(e), 0.0};
    errors = "aic-sim: " + outcome.message + "\n";
  }
  errors = as_in_the_folder(errors, p.trace);
  outcome.message = as_in_the_folder(outcome.message, p.trace);
  // A log that cannot be completed fails the point, recorded in its result.json if that can
  // be written (a resume runs it again).
  if (const int error = write_atomically(p.log_file, p.log + errors)) {
    const bool disk_full = outcome.disk_full;
    outcome = files_failed("cannot write " + p.log_file.string(), error);
    outcome.disk_full = outcome.disk_full || disk_full;
  }
  outcome.elapsed = p.seconds_since_start();
  char elapsed[32];
  std::snprintf(elapsed, sizeof elapsed, "%.6f", outcome.elapsed);
  const std::filesystem::path result = point.folder / "result.json";
  const int error = write_atomically(
      result, "{\n \"status\": " + json_string(outcome.status) + ",\n \"exit_code\": " +
                  std::to_string(outcome.exit_code) + ",\n \"hash\": " + json_string(point.hash) +
                  ",\n \"status_message\": " + json_string(outcome.message) + verdict +
                  ",\n \"started_utc\": " + json_string(p.started_utc) + ",\n \"elapsed\": " +
                  elapsed + ",\n \"source_revision\": " + json_string(source_revision()) +
                  (summary ? ",\n \"summary\": " + *summary : std::string()) + "\n}\n");
  // Without its result.json the point has no result (a resume runs it again): say why.
  if (error != 0) {
    const bool disk_full = outcome.disk_full;
    const double took = outcome.elapsed;
    outcome = files_failed("cannot write " + result.string(), error);
    outcome.disk_full = outcome.disk_full || disk_full;
    outcome.elapsed = took;
  }
  return outcome;
}

BatchOutcome run_alone(const PreparedPoint& p, const std::atomic<bool>* stop) {
  return complete_point(p, [&](const io::Scenario& scenario) {
    return run_scenario(scenario, p.trace, stop, nullptr);
  });
}

// Points taken together: those of one lockstep family (same_lockstep_family) run in lockstep,
// the others alone, one after another. A point is made ready (its folder, its log) only when it
// starts, and none starts once `stop` or `disk_full` is set: its outcome is then none (not run).
// A group whose run fails as a whole (a scenario that only the physics rejects, an output that
// cannot be written) loses the traces it wrote and runs again point by point, so that each
// point's outcome and files are its own. Returns the outcomes in the points' order.
std::vector<std::optional<BatchOutcome>> run_together(const std::vector<BatchPoint>& points,
                                                      const std::atomic<bool>* stop,
                                                      const std::atomic<bool>& disk_full) {
  bool full = false;  // a point of these found the disk full
  auto halted = [&] { return full || (stop != nullptr && stop->load()) || disk_full.load(); };
  const std::size_t n = points.size();
  std::vector<std::optional<io::Scenario>> scenarios(n);
  for (std::size_t i = 0; i < n; ++i) {
    try {
      io::Scenario s = io::load_scenario(points[i].base, points[i].overrides);
      validate_scenario(s);
      if (lockstep_capable(s)) scenarios[i] = std::move(s);
    } catch (const std::exception&) {  // run alone, which records what is wrong
    }
  }
  std::vector<std::optional<PreparedPoint>> prepared(n);
  std::vector<std::optional<BatchOutcome>> outcomes(n);
  std::vector<bool> alone(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    if (outcomes[i] || alone[i] || !scenarios[i]) continue;
    std::vector<std::size_t> group{i};
    for (std::size_t j = i + 1; j < n; ++j) {
      if (!outcomes[j] && !alone[j] && scenarios[j] &&
          same_lockstep_family(*scenarios[i], *scenarios[j]))
        group.push_back(j);
    }
    if (group.size() < 2) continue;
    if (halted()) break;
    std::vector<std::size_t> members;
    for (const std::size_t j : group) {
      prepared[j] = prepare_point(points[j]);
      if (prepared[j]->ended) {
        outcomes[j] = *prepared[j]->ended;
      } else {
        members.push_back(j);
      }
    }
    std::vector<io::Scenario> scenarios_of;
    std::vector<RunRequest> requests;
    for (const std::size_t j : members) {
      scenarios_of.push_back(*scenarios[j]);
      RunRequest request;
      request.output = prepared[j]->trace;
      request.keep_traces = false;
      request.stop = stop;
      requests.push_back(std::move(request));
    }
    std::vector<RunOutput> outputs;
    try {
      outputs = run_lockstep(scenarios_of, requests);
    } catch (const std::exception&) {
      // Each point alone, below; none keeps a trace of the failed group.
      for (const std::size_t j : members) {
        std::error_code ec;
        std::filesystem::remove(prepared[j]->trace, ec);
        alone[j] = true;
      }
      continue;
    }
    for (std::size_t g = 0; g < members.size(); ++g) {
      RunOutput& out = outputs[g];
      RunReport report{std::move(out.result), std::move(out.output), std::move(out.verdict)};
      outcomes[members[g]] = complete_point(
          *prepared[members[g]], [&](const io::Scenario&) { return report; }, &scenarios_of[g]);
      full = full || outcomes[members[g]]->disk_full;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (outcomes[i]) continue;
    if (halted()) break;
    if (!prepared[i]) prepared[i] = prepare_point(points[i]);
    outcomes[i] = run_alone(*prepared[i], stop);
    full = full || outcomes[i]->disk_full;
  }
  return outcomes;
}

}  // namespace

BatchOutcome run_point(const BatchPoint& point, const std::atomic<bool>* stop) {
  return run_alone(prepare_point(point), stop);
}

std::size_t run_batch(const std::vector<BatchPoint>& points, unsigned threads,
                      const std::atomic<bool>* stop,
                      const std::function<void(std::size_t, const BatchOutcome&)>& done,
                      bool lockstep) {
  std::size_t next = 0;
  const PointSource source = [&points, &next]() -> std::optional<BatchPoint> {
    if (next >= points.size()) return std::nullopt;
    return points[next++];
  };
  return run_batch(source, std::min<std::size_t>(threads, std::max<std::size_t>(1, points.size())),
                   stop, done, lockstep, points.size());
}

std::size_t run_batch(const PointSource& points, unsigned threads, const std::atomic<bool>* stop,
                      const std::function<void(std::size_t, const BatchOutcome&)>& done,
                      bool lockstep, std::size_t expected_points) {
  std::atomic<std::size_t> ran{0};
  std::atomic<bool> disk_full{false};  // every later point would fail the same way: start none
  std::mutex take, report;
  std::size_t taken = 0;
  bool exhausted = false;
  // Anything else that escapes a worker (out of memory, a points file changed under it) stops
  // the batch: no point starts, the running ones finish, and the calling thread throws it.
  StopOnError error;
  // Each thread takes up to `group` points at a time, which run in lockstep where they are of one
  // family (run_together).
  // With the number of points known, no more than an even share of them per thread, so that
  // every thread has points: 4 points on 2 threads run as two pairs, not one group of 4.
  std::size_t group = lockstep ? static_cast<std::size_t>(lockstep_lanes()) : 1;
  if (expected_points > 0) {
    const std::size_t share = (expected_points + threads - 1) / std::max(1u, threads);
    group = std::clamp<std::size_t>(share, 1, group);
  }
  auto work = [&] {
    for (;;) {
      if ((stop != nullptr && stop->load()) || disk_full.load() || error.stopped()) return;
      std::vector<BatchPoint> taken_points;
      std::size_t first = 0;
      // A source that throws after some points were taken: they run, then it is thrown.
      std::exception_ptr source_failed;
      {
        const std::lock_guard<std::mutex> lock(take);
        if (exhausted) return;
        first = taken;
        while (taken_points.size() < group && !exhausted) {
          std::optional<BatchPoint> point;
          try {
            point = points();
          } catch (...) {  // a source that failed is not asked again
            exhausted = true;
            if (taken_points.empty()) throw;
            source_failed = std::current_exception();
            break;
          }
          if (!point) {
            exhausted = true;
            break;
          }
          taken_points.push_back(std::move(*point));
          ++taken;
        }
      }
      if (taken_points.empty()) return;
      std::vector<std::optional<BatchOutcome>> outcomes;
      if (taken_points.size() == 1) {
        outcomes.emplace_back(run_point(taken_points.front(), stop));
      } else {
        outcomes = run_together(taken_points, stop, disk_full);
      }
      for (std::size_t k = 0; k < outcomes.size(); ++k) {
        if (!outcomes[k]) continue;  // not started: stopped, or the disk was full
        if (outcomes[k]->disk_full) disk_full.store(true);
        ran.fetch_add(1);
        if (done) {
          const std::lock_guard<std::mutex> lock(report);
          done(first + k, *outcomes[k]);
        }
      }
      if (source_failed) std::rethrow_exception(source_failed);
    }
  };
  error.run_on(threads, work);
  return ran.load();
}

std::size_t run_scenarios(const std::vector<io::Scenario>& scenarios, unsigned threads,
                          const std::atomic<bool>* stop,
                          const std::function<void(std::size_t, ScenarioOutcome&&)>& done) {
  std::atomic<std::size_t> next{0}, ran{0};
  std::mutex report;
  StopOnError error;
  const std::size_t count = std::max<std::size_t>(1, scenarios.size());
  const unsigned used = static_cast<unsigned>(std::min<std::size_t>(std::max(1u, threads), count));
  // Runs of one lockstep family, consecutive in the list, run together (run_lockstep), at most an
  // even share of the list per thread; a group that fails as a whole runs point by point.
  const std::size_t group = std::clamp<std::size_t>((scenarios.size() + used - 1) / used, 1,
                                                    static_cast<std::size_t>(lockstep_lanes()));
  auto outcome_of = [](RunOutput&& out) {
    ScenarioOutcome outcome;
    outcome.result = std::move(out.result);
    outcome.verdict = std::move(out.verdict);
    outcome.started = true;
    outcome.status = simulation::to_string(outcome.result.status);
    outcome.message = outcome.result.message;
    return outcome;
  };
  auto alone = [&](std::size_t i) {
    ScenarioOutcome outcome;
    try {
      RunRequest request;
      request.keep_traces = false;
      request.stop = stop;
      outcome = outcome_of(run(scenarios[i], request));
    } catch (const io::ConfigError& e) {
      outcome.status = "config_error";
      outcome.message = e.what();
    } catch (const std::exception& e) {  // out of memory: what aic-sim's main says of it
      outcome.status = "failed";
      outcome.message = program::describe(e);
    }
    return outcome;
  };
  auto report_one = [&](std::size_t i, ScenarioOutcome&& outcome) {
    ran.fetch_add(1);
    if (done) {
      const std::lock_guard<std::mutex> lock(report);
      done(i, std::move(outcome));
    }
  };
  auto capable = [&](std::size_t i) {
    try {
      validate_scenario(scenarios[i]);
      return lockstep_capable(scenarios[i]);
    } catch (const std::exception&) {
      return false;  // alone, which says what is wrong
    }
  };
  auto work = [&] {
    for (std::size_t i; !error.stopped() && !(stop != nullptr && stop->load()) &&
                        (i = next.fetch_add(group)) < scenarios.size();) {
      const std::size_t end = std::min(scenarios.size(), i + group);
      std::size_t k = i;
      while (k < end) {
        if (stop != nullptr && stop->load()) return;
        std::size_t last = k + 1;
        if (capable(k)) {
          while (last < end && capable(last) && same_lockstep_family(scenarios[k], scenarios[last]))
            ++last;
        }
        if (last - k >= 2) {
          const std::vector<RunRequest> requests(last - k, [&] {
            RunRequest request;
            request.keep_traces = false;
            request.stop = stop;
            return request;
          }());
          std::vector<RunOutput> outputs;
          bool together = true;
          try {
            outputs = run_lockstep(std::span(scenarios).subspan(k, last - k), requests);
          } catch (const std::exception&) {
            together = false;
          }
          for (std::size_t m = k; m < last; ++m)
            report_one(m, together ? outcome_of(std::move(outputs[m - k])) : alone(m));
        } else {
          report_one(k, alone(k));
        }
        k = last;
      }
    }
  };
  error.run_on(used, work);
  return ran.load();
}

void keep_freed_memory_for_reuse() {
  // Fixed thresholds also turn off glibc's dynamic adjustment of them.
  ::mallopt(M_MMAP_THRESHOLD, 32 << 20);
  ::mallopt(M_TRIM_THRESHOLD, 128 << 20);
}

unsigned available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace aic::runner
