// aic-sim: run one scenario YAML and write its traces to HDF5.
// Exit codes: 0 completed; 1 the run failed (diverged, singular or interrupted), its trace could
// not be written, or the machine failed it (out of memory): one line on stderr; 2 usage or
// config error (including an output path that cannot be used).
#include <unistd.h>

#include <atomic>
#include <boost/program_options.hpp>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "aic/io/scenario.hpp"
#include "aic/io/trace.hpp"
#include "aic/program/errors.hpp"
#include "aic/program/key_value_option.hpp"
#include "aic/runner/batch.hpp"
#include "aic/runner/runner.hpp"

namespace po = boost::program_options;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) {
  g_stop.store(true);
}

constexpr int kCompleted = 0, kRunFailed = 1, kUsage = 2;

void draw_progress(double t, double duration) {
  const double f = duration > 0 ? std::min(1.0, t / duration) : 1.0;
  const int width = 40, filled = static_cast<int>(f * width);
  std::fprintf(stderr, "\r[%.*s%*s] %5.1f%%  t = %.3f s", filled,
               "########################################", width - filled, "", 100.0 * f, t);
  std::fflush(stderr);
}

// A write that failed: exit 1 with the one-line reason. If HDF5 could not release the file it
// failed to close, the library would crash on it at exit; end without running its exit handlers.
int write_failed(const aic::io::WriteError& e) {
  std::cerr << "aic-sim: " << e.what() << "\n";
  if (aic::io::hdf5_left_damaged()) {
    std::cout.flush();
    std::cerr.flush();
    std::_Exit(kRunFailed);
  }
  return kRunFailed;
}

int run(int argc, char** argv) {
  po::options_description visible(
      "Usage: aic-sim SCENARIO.yaml -o OUT.h5 [options]\n"
      "Runs the adaptive impedance control scenario and writes its traces to OUT.h5.\n"
      "Exit codes: 0 completed, 1 run failed (diverged, singular or interrupted, the trace "
      "could not be written, or out of memory), 2 usage or config error.\n\n"
      "Options");
  visible.add_options()("output,o", po::value<std::string>(), "HDF5 trace file to write")(
      "set", po::value<std::vector<std::string>>()->composing(),
      "override a scenario key: --set dotted.key=VALUE (VALUE is YAML; repeatable)")(
      "print-config", "print the fully resolved scenario as YAML and exit")(
      "print-schema",
      "print the scenario reference (every key with type, unit, symbol, check) as Markdown "
      "and exit")("format", po::value<std::string>(),
                  "with --print-schema: markdown (the default) or json (one object keyed by "
                  "dotted key)")("quiet,q", "print nothing but errors")("help,h", "show this help")(
      "version", "show the version");
  po::options_description hidden;
  hidden.add_options()("scenario", po::value<std::vector<std::string>>(), "scenario file");
  po::options_description all;
  all.add(visible).add(hidden);
  po::positional_options_description positional;
  positional.add("scenario", -1);

  // "--set KEY VALUE" would otherwise be reported as two scenario files (or, with a negative
  // VALUE, as an unknown option).
  if (const auto mistake = aic::program::key_value_mistake(argc, argv, "--set", "KEY=VALUE")) {
    std::cerr << "aic-sim: " << *mistake << " (see aic-sim --help)\n";
    return kUsage;
  }
  po::variables_map vm;
  try {
    const int style =
        po::command_line_style::default_style & ~po::command_line_style::allow_guessing;
    po::store(
        po::command_line_parser(argc, argv).options(all).positional(positional).style(style).run(),
        vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "aic-sim: " << e.what() << " (see aic-sim --help)\n";
    return kUsage;
  }
  if (vm.count("help")) {
    std::cout << visible << "\n";
    return kCompleted;
  }
  if (vm.count("format") && !vm.count("print-schema")) {
    std::cerr << "aic-sim: the option '--format' goes with '--print-schema' (see aic-sim --help)\n";
    return kUsage;
  }
  if (vm.count("print-schema")) {
    const std::string format =
        vm.count("format") ? vm["format"].as<std::string>() : std::string("markdown");
    if (format == "markdown") {
      std::cout << aic::io::scenario_reference_markdown();
    } else if (format == "json") {
      std::cout << aic::io::scenario_reference_json();
    } else {
      std::cerr << "aic-sim: --format takes markdown or json, got '" << format
                << "' (see aic-sim --help)\n";
      return kUsage;
    }
    return kCompleted;
  }
  if (vm.count("version")) {
    std::cout << "aic-sim " << aic::runner::software_version() << " ("
              << aic::runner::source_revision() << ")\n";
    return kCompleted;
  }
  const auto scenarios = vm.count("scenario") ? vm["scenario"].as<std::vector<std::string>>()
                                              : std::vector<std::string>{};
  if (scenarios.size() != 1) {
    std::cerr << "aic-sim: expected exactly one scenario file, got " << scenarios.size()
              << " (see aic-sim --help)\n";
    return kUsage;
  }
  const bool print_config = vm.count("print-config") > 0;
  if (!print_config && !vm.count("output")) {
    std::cerr << "aic-sim: the option '--output' (-o OUT.h5) is required (see aic-sim --help)\n";
    return kUsage;
  }
  const bool quiet = vm.count("quiet") > 0;
  const auto overrides =
      vm.count("set") ? vm["set"].as<std::vector<std::string>>() : std::vector<std::string>{};

  if (print_config) {  // the answer aic-batch --resolve gives for the same point
    const auto resolved = aic::runner::resolve_point(scenarios.front(), overrides);
    (resolved.exit_code == 0 ? std::cout : std::cerr) << resolved.text;
    return resolved.exit_code;
  }
  try {
    const aic::io::Scenario scenario = aic::io::load_scenario(scenarios.front(), overrides);
    // What only the physics can reject (reachability of x(0)) is found when the closed loop is
    // built, before any file is created; its messages carry no line, so name the file.
    auto naming_the_file = [&scenarios](auto&& physics) {
      try {
        return physics();
      } catch (const aic::io::ConfigError& e) {
        std::vector<std::string> problems;
        for (const auto& p : e.problems()) problems.push_back(scenarios.front() + ": " + p);
        throw aic::io::ConfigError(problems);
      }
    };
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    const bool bar = !quiet && isatty(STDERR_FILENO);
    const auto report = naming_the_file([&] {
      // The trace is written on a second core when the process may use one.
      return aic::runner::run_scenario(scenario, vm["output"].as<std::string>(), &g_stop,
                                       bar ? aic::runner::ProgressCallback(draw_progress) : nullptr,
                                       aic::runner::available_cores() > 1);
    });
    if (bar) std::fprintf(stderr, "\n");
    if (!quiet) std::cout << aic::runner::format_summary(report);
    if (report.result.status != aic::simulation::RunStatus::kCompleted) {
      std::cerr << "aic-sim: run " << aic::simulation::to_string(report.result.status) << ": "
                << report.result.message << "; partial trace written to " << report.output.string()
                << "\n";
      return kRunFailed;
    }
    return kCompleted;
  } catch (const aic::io::ConfigError& e) {
    std::cerr << "aic-sim: invalid scenario:\n" << e.what() << "\n";
    return kUsage;
  } catch (const aic::io::WriteError& e) {
    return write_failed(e);
  } catch (const aic::io::IoError& e) {
    std::cerr << "aic-sim: " << e.what() << "\n";
    return kUsage;
  }
}

}  // namespace

int main(int argc, char** argv) {
  aic::io::silence_hdf5_errors();
  // Under a file-size limit (ulimit -f) a write then fails with EFBIG, reported like any failed
  // write, instead of the signal killing the process with a core dump and a temporary file left.
  std::signal(SIGXFSZ, SIG_IGN);
  // Whatever else escapes (out of memory) is one line and exit code 1.
  const int code = aic::program::run_main("aic-sim", kRunFailed, [&] { return run(argc, argv); });
  if (aic::io::hdf5_left_damaged()) {  // see write_failed
    std::cout.flush();
    std::cerr.flush();
    std::_Exit(code == kCompleted ? kRunFailed : code);
  }
  return code;
}
