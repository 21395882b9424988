// aic-batch: run many points of a sweep in one process, on a pool of threads. Each point is run
// as aic-sim runs one scenario, into its own folder (log.txt, trace.h5, result.json).
// Exit codes: 0 every point ran (whatever its status, a point whose files could not be written
// included); 1 stopped before all points ran (SIGINT/SIGTERM, a closed standard output, a full
// disk, or an error that is no point's own, such as running out of memory: one line on stderr), or
// the HDF5 library was left damaged; 2 usage error or unreadable points file.
#include <sys/prctl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <boost/program_options.hpp>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <vector>

#include "aic/io/trace.hpp"
#include "aic/program/errors.hpp"
#include "aic/runner/batch.hpp"
#include "aic/runner/runner.hpp"

namespace po = boost::program_options;

namespace {

std::atomic<bool> g_stop{false};
std::atomic<bool> g_output_closed{false};
extern "C" void on_signal(int) {
  g_stop.store(true);
}

int run(int argc, char** argv) {
  po::options_description visible(
      "Usage: aic-batch POINTS.tsv [-j N]\n"
      "Runs every point of POINTS.tsv (one a line: FOLDER<TAB>HASH<TAB>BASE<TAB>KEY=VALUE...) "
      "as aic-sim BASE --set KEY=VALUE... -o FOLDER/trace.h5 would, writing FOLDER/log.txt, "
      "FOLDER/trace.h5 and FOLDER/result.json. Prints one line per finished point: "
      "INDEX<TAB>STATUS<TAB>MESSAGE.\n\nOptions");
  visible.add_options()("jobs,j", po::value<unsigned>(),
                        "threads (default: the cores this process may use)")(
      "stop-with-parent", "stop as on SIGTERM when the parent process ends (aic-sweep)")(
      "no-lockstep",
      "run every point alone; by default the points of one family (the same scenario but for its "
      "numbers) run in lockstep, several per core, each with the files it has alone "
      "(docs/lockstep.md)")(
      "resolve",
      "run nothing: print what aic-sim BASE --set KEY=VALUE... --print-config would print for "
      "each point (FOLDER and HASH are not used), as INDEX<TAB>EXIT_CODE<TAB>BYTES<NEWLINE> "
      "followed by BYTES bytes: the resolved scenario (exit code 0) or the error (2)")(
      "help,h", "show this help")("version", "show the version");
  po::options_description hidden;
  hidden.add_options()("points", po::value<std::vector<std::string>>(), "points file");
  po::options_description all;
  all.add(visible).add(hidden);
  po::positional_options_description positional;
  positional.add("points", -1);
  po::variables_map vm;
  try {
    const int style =
        po::command_line_style::default_style & ~po::command_line_style::allow_guessing;
    po::store(
        po::command_line_parser(argc, argv).options(all).positional(positional).style(style).run(),
        vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "aic-batch: " << e.what() << " (see aic-batch --help)\n";
    return 2;
  }
  if (vm.count("help")) {
    std::cout << visible << "\n";
    return 0;
  }
  if (vm.count("version")) {
    std::cout << "aic-batch " << aic::runner::software_version() << " ("
              << aic::runner::source_revision() << ")\n";
    return 0;
  }
  const auto files =
      vm.count("points") ? vm["points"].as<std::vector<std::string>>() : std::vector<std::string>{};
  if (files.size() != 1) {
    std::cerr << "aic-batch: expected exactly one points file, got " << files.size()
              << " (see aic-batch --help)\n";
    return 2;
  }
  const unsigned jobs =
      vm.count("jobs") ? vm["jobs"].as<unsigned>() : aic::runner::available_cores();
  if (jobs == 0) {
    std::cerr << "aic-batch: -j must be at least 1\n";
    return 2;
  }
  aic::runner::keep_freed_memory_for_reuse();
  // Points are read as they start (the file is checked whole first): memory stays flat
  // whatever their number.
  // A points file that cannot be read or has a bad line is a usage error (read_points and
  // stream_points throw std::runtime_error naming the line); anything else is run_main's.
  if (vm.count("resolve")) {
    std::vector<aic::runner::BatchPoint> listed;
    try {
      listed = aic::runner::read_points(files.front());
    } catch (const std::runtime_error& e) {
      std::cerr << "aic-batch: " << e.what() << "\n";
      return 2;
    }
    aic::runner::resolve_points(listed, jobs,
                                [](std::size_t i, const aic::runner::ResolvedPoint& r) {
                                  std::printf("%zu\t%d\t%zu\n", i, r.exit_code, r.text.size());
                                  std::fwrite(r.text.data(), 1, r.text.size(), stdout);
                                });
    return std::fflush(stdout) == 0 ? 0 : 2;
  }
  std::pair<std::size_t, aic::runner::PointSource> points;
  try {
    points = aic::runner::stream_points(files.front());
  } catch (const std::runtime_error& e) {
    std::cerr << "aic-batch: " << e.what() << "\n";
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // A sweep killed with SIGKILL must not leave its engine running points it will run again.
  if (vm.count("stop-with-parent")) {
    const pid_t parent = ::getppid();
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) g_stop.store(true);
  }
  const std::size_t ran = aic::runner::run_batch(
      points.second,
      static_cast<unsigned>(std::min<std::size_t>(jobs, std::max<std::size_t>(1, points.first))),
      &g_stop,
      [](std::size_t i, const aic::runner::BatchOutcome& o) {
        std::string message = o.message;
        for (char& c : message)
          if (c == '\n' || c == '\t') c = ' ';
        std::printf("%zu\t%s\t%s\n", i, o.status.c_str(), message.c_str());
        // Nobody reads the outcomes any more (the sweep that started this batch was killed, or
        // the pipe was closed): stop as on SIGTERM; the points' own files are whole.
        if (std::fflush(stdout) != 0) {
          g_output_closed.store(true);
          g_stop.store(true);
        }
      },
      vm.count("no-lockstep") == 0, points.first);
  const bool stopped = g_stop.load() || ran < points.first;
  if (stopped)
    std::cerr << "aic-batch: " << (g_output_closed.load() ? "standard output closed; " : "")
              << "stopped after " << ran << " of " << points.first << " points\n";
  return stopped ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  aic::io::silence_hdf5_errors();
  std::signal(SIGXFSZ, SIG_IGN);
  // A closed standard output is an error of the write (handled where it is written), never a
  // SIGPIPE that would end the process while another thread writes a point's files.
  std::signal(SIGPIPE, SIG_IGN);
  const int code = aic::program::run_main("aic-batch", 1, [&] { return run(argc, argv); });
  // If HDF5 could not release a file it failed to close, the library would crash on it at exit:
  // end without running its exit handlers.
  if (aic::io::hdf5_left_damaged()) {
    std::fflush(stdout);
    std::cerr.flush();
    std::_Exit(code == 0 ? 1 : code);
  }
  return code;
}
