#pragma once
// Many points in one process (aic-batch): a pool of threads, each point run as aic-sim runs one
// scenario, into its own folder with the files a sweep's run folder holds.

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "aic/io/scenario.hpp"
#include "aic/runner/verdict.hpp"
#include "aic/simulation/run.hpp"

namespace aic::runner {

// One point: the base scenario and its `--set` overrides (as aic-sim takes them), the folder it
// is run in and the hash the sweep's plan gives its resolved scenario (copied into result.json).
struct BatchPoint {
  std::filesystem::path folder;
  std::string hash;
  std::string base;
  std::vector<std::string> overrides;  // "dotted.key=VALUE"
};

// What became of one point, as result.json records it: status is completed, diverged,
// singular, interrupted, config_error or failed; exit_code is the one aic-sim would have returned.
struct BatchOutcome {
  std::string status;
  int exit_code = 0;
  std::string message;
  double elapsed = 0.0;    // s
  bool disk_full = false;  // the trace could not be written: no space left (ENOSPC, EDQUOT)
};

// Reads a points file: one point a line, fields separated by tabs:
// FOLDER, HASH, BASE, then any number of KEY=VALUE overrides. Empty lines and lines starting
// with '#' are skipped; a relative FOLDER or BASE is taken as it is (relative to the working
// folder). Throws std::runtime_error naming the file and line.
std::vector<BatchPoint> read_points(const std::filesystem::path& file);

// The points of a points file one at a time, read as they are asked for, so that a run of many
// points holds none but those running: checks the whole file first (throws as read_points does,
// before any point runs) and returns the number of points and the source. The source returns
// the next point, or nothing after the last; it is called by one thread at a time.
using PointSource = std::function<std::optional<BatchPoint>()>;
std::pair<std::size_t, PointSource> stream_points(const std::filesystem::path& file);

// What `aic-sim BASE --set OVERRIDES... --print-config` prints: exit code 0 and the resolved
// scenario YAML (its standard output), or exit code 2 and its error message (its standard
// error). aic-sim's --print-config and aic-batch --resolve both answer with it.
struct ResolvedPoint {
  int exit_code = 0;
  std::string text;
};
ResolvedPoint resolve_point(const std::string& base, const std::vector<std::string>& overrides);

// Resolves every point on `threads` threads and calls `done` (from the calling thread, in point
// order) with each answer. An exception in a thread stops them and is thrown again from the
// calling thread once all have ended.
void resolve_points(const std::vector<BatchPoint>& points, unsigned threads,
                    const std::function<void(std::size_t index, const ResolvedPoint&)>& done);

// A value of result.json's "summary": the shortest digits that read back as the same double,
// always with a '.' or an exponent so that a reader takes it for a float, as the trace's float64
// is; NaN (a metric without a value) is null, and ±∞ is ±1e999, which JSON readers (Python's
// json, JavaScript's JSON.parse) read as ±infinity.
std::string json_summary_number(double value);

// Runs one point in its folder: removes its old result.json and trace.h5, writes log.txt (the
// equivalent aic-sim command line, then what aic-sim would print on stderr with --quiet),
// trace.h5 and, last, result.json (status, exit_code, hash, status_message, started_utc,
// elapsed, source_revision and, when a trace was written, summary: the values of its /summary
// datasets by name). A point stopped by `stop` is recorded as interrupted. What the point meets
// is its outcome, not an exception: a folder or log.txt that cannot be made or written fails it
// before it integrates; a result.json that cannot be written fails it (message "cannot write
// FOLDER/result.json: REASON") and leaves none; running out of memory fails it as aic-sim ends
// ("out of memory"); disk_full is set when the reason is ENOSPC or EDQUOT.
BatchOutcome run_point(const BatchPoint& point, const std::atomic<bool>* stop);

// Runs the points on `threads` threads (each takes the next point not yet started). After
// `stop` is set no point starts; the running ones end as interrupted. After a point finds the
// disk full no point starts either; the running ones finish. `done` is called (from
// the worker threads, one at a time) after each point's result.json is written (or found
// unwritable). An exception in a worker (from `points`, `done`, or memory that ran out outside a
// point) stops the batch likewise and is thrown again from the calling thread once every thread
// has ended: never std::terminate. Returns the number of points run.
//
// With `lockstep`, a thread takes up to lockstep_lanes() points at a time and runs those of one
// family (same_lockstep_family) in lockstep (docs/lockstep.md): each point's files are the ones
// it has run alone, bit for bit, but for the times (its trace's wall_time, steps_per_second and
// created_utc, its result.json's elapsed and started_utc), which are its group's. Without it,
// one point at a time.
std::size_t run_batch(const std::vector<BatchPoint>& points, unsigned threads,
                      const std::atomic<bool>* stop,
                      const std::function<void(std::size_t index, const BatchOutcome&)>& done,
                      bool lockstep = true);
// The same for the points of a source (stream_points), numbered from 0 in its order;
// `expected_points`, when known, keeps a lockstep group to an even share of them per thread.
std::size_t run_batch(const PointSource& points, unsigned threads, const std::atomic<bool>* stop,
                      const std::function<void(std::size_t index, const BatchOutcome&)>& done,
                      bool lockstep = true, std::size_t expected_points = 0);

// Scenarios held in memory run on the same pool of threads (the Python module's run_batch): each
// through runner::run without traces, no file written. What became of one: `result` as the run
// gave it (status, message, summary metrics, steps, wall time), or, for a scenario that did not
// start, status config_error (it fails runner::run's validation or cannot be built; message the
// problems) or failed (another error, e.g. memory that ran out; message what).
struct ScenarioOutcome {
  std::string status;  // simulation::to_string of the run's status, config_error or failed
  std::string message;
  simulation::RunResult result;  // the run's, when it started (summary empty otherwise)
  VerdictResult verdict;         // the scenario's criteria judged on the run, when it started
  bool started = false;
};

// Runs the scenarios on `threads` threads (each takes the next scenarios not yet started: up to
// lockstep_lanes() of them, no more than an even share; consecutive ones of one lockstep family
// run in lockstep, each outcome the one it has alone but for the group's wall time). After
// `stop` is set no scenario starts and the running ones end as interrupted (their summaries up
// to where they stopped). `done` is called from the worker threads, one at a time, after each
// run. An exception from `done` stops the batch likewise and is thrown again from the calling
// thread once every thread has ended. Returns the number of scenarios run.
std::size_t run_scenarios(const std::vector<io::Scenario>& scenarios, unsigned threads,
                          const std::atomic<bool>* stop,
                          const std::function<void(std::size_t index, ScenarioOutcome&&)>& done);

// Keeps the memory freed after a point for the next one (glibc's malloc: no mmap of the large
// buffers of a trace, no trimming of the heap), instead of returning it to the system and
// faulting it in, zeroed, again for every point: that was a sixth of the cost of a short point
// with a trace. Called once by aic-batch before the points run.
void keep_freed_memory_for_reuse();

// The number of cores this process may run on (sched_getaffinity), at least 1.
unsigned available_cores();

}  // namespace aic::runner
