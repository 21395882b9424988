// aic-compare: compares an aic-trace file with a reference, dataset by dataset, on the
// reference's time grid. Exit status: 0 within tolerance, 1 outside tolerance, 2 error.

// GCC 12 reports a potential null dereference inside Boost's typed_value::notify (an any_cast
// that cannot fail there); keep -Werror for this file's own code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <boost/program_options.hpp>
#pragma GCC diagnostic pop

#include <exception>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "aic/compare/compare.hpp"
#include "aic/compare/error.hpp"
#include "aic/compare/report.hpp"
#include "aic/compare/tolerance.hpp"
#include "aic/compare/trace.hpp"
#include "aic/io/trace.hpp"
#include "aic/program/errors.hpp"
#include "aic/program/key_value_option.hpp"

namespace po = boost::program_options;
namespace cmp = aic::compare;

namespace {

constexpr int kExitPass = 0;
constexpr int kExitFail = 1;
constexpr int kExitError = 2;

po::options_description visible_options() {
  po::options_description options("Options", 100, 50);
  // clang-format off
  options.add_options()
    ("help,h", "print this help and exit")
    ("version", "print the version and exit")
    ("tolerances", po::value<std::string>()->value_name("FILE"),
     "YAML tolerance file: a 'default' and ordered 'datasets' rules (docs/compare.md)")
    ("atol", po::value<std::string>()->value_name("X"),
     "default absolute tolerance (built-in: 1e-9; overrides the file's default)")
    ("rtol", po::value<std::string>()->value_name("Y"),
     "default relative tolerance (built-in: 1e-6; overrides the file's default)")
    ("time-tol", po::value<std::string>()->value_name("SECONDS"),
     "default half-width of the tolerance tube in time (built-in: 0, values only)")
    ("tol", po::value<std::vector<std::string>>()->value_name("PATTERN=ATOL,RTOL[,DT]"),
     "tolerance for the datasets matching a glob, repeatable; the first matching --tol wins, "
     "before the file's rules")
    ("summary", "list both runs' /summary metrics side by side with their change, before the "
     "report (with --quiet, alone)")
    ("from", po::value<std::string>()->value_name("T"),
     "judge only the reference samples at t >= T s (the transient apart)")
    ("wide", "one dataset table of every column (worst excess, reference, candidate, first "
     "fail, atol, rtol, dt, tolerance from, note) instead of the narrow one and its lines")
    ("json", "write the report as JSON to stdout")
    ("quiet,q", "write no report (only the --summary asked for); the exit status says the "
     "result (errors still go to stderr)");
  // clang-format on
  return options;
}

void print_help(std::ostream& out, const po::options_description& options) {
  out << "Usage: aic-compare REFERENCE.h5 CANDIDATE.h5 [options]\n\n"
         "Compares every trace dataset of REFERENCE (all but /time and /summary) with CANDIDATE\n"
         "on the reference's time grid, interpolating the candidate linearly. A sample r passes\n"
         "when some candidate value c within [t - dt, t + dt] has |c - r| <= atol + rtol |r|.\n"
         "Tolerance precedence: --tol rules, then the file's rules (first match wins), then the\n"
         "default (--atol/--rtol/--time-tol over the file's default over the built-in one).\n"
         "Patterns: '*' matches within one path level, '**' across levels, '?' one character.\n\n"
      << options
      << "\nExit status: 0 within tolerance, 1 outside tolerance (or a run that did not complete,\n"
         "a missing dataset, a shorter time span, NaN), 2 error (missing or unreadable file, not\n"
         "an aic-trace file, bad tolerance file or option).\n";
}

int run(int argc, char** argv) {
  const po::options_description options = visible_options();
  po::options_description all = options;
  all.add_options()("file", po::value<std::vector<std::string>>(), "input files");
  po::positional_options_description positional;
  positional.add("file", -1);

  // "--tol PATTERN ATOL,RTOL" would otherwise be reported as three files.
  if (const auto mistake =
          aic::program::key_value_mistake(argc, argv, "--tol", "PATTERN=ATOL,RTOL[,DT]")) {
    throw cmp::Error(*mistake);
  }
  po::variables_map vm;
  const int style = po::command_line_style::default_style & ~po::command_line_style::allow_guessing;
  po::store(
      po::command_line_parser(argc, argv).options(all).positional(positional).style(style).run(),
      vm);
  po::notify(vm);

  if (vm.count("help")) {
    print_help(std::cout, options);
    return kExitPass;
  }
  if (vm.count("version")) {
    std::cout << "aic-compare " << AIC_VERSION << '\n';
    return kExitPass;
  }
  const auto files =
      vm.count("file") ? vm["file"].as<std::vector<std::string>>() : std::vector<std::string>{};
  if (files.size() != 2) {
    throw cmp::Error("expected two files, REFERENCE.h5 and CANDIDATE.h5, got " +
                     std::to_string(files.size()));
  }
  const bool json = vm.count("json") > 0;
  const bool quiet = vm.count("quiet") > 0;
  const bool summary = vm.count("summary") > 0;
  if (json && quiet) throw cmp::Error("--json and --quiet cannot be combined");
  if (json && summary) {
    throw cmp::Error(
        "--summary and --json cannot be combined (the JSON report holds no summary "
        "metrics)");
  }

  std::optional<cmp::ToleranceFile> tolerance_file;
  if (vm.count("tolerances")) {
    tolerance_file = cmp::load_tolerance_file(vm["tolerances"].as<std::string>());
  }
  cmp::TolerancePatch option_default;
  if (vm.count("atol")) {
    option_default.absolute = cmp::parse_tolerance_value(vm["atol"].as<std::string>(), "--atol");
  }
  if (vm.count("rtol")) {
    option_default.relative = cmp::parse_tolerance_value(vm["rtol"].as<std::string>(), "--rtol");
  }
  if (vm.count("time-tol")) {
    option_default.time =
        cmp::parse_tolerance_value(vm["time-tol"].as<std::string>(), "--time-tol");
  }
  std::vector<cmp::ToleranceRule> option_rules;
  if (vm.count("tol")) {
    for (const std::string& text : vm["tol"].as<std::vector<std::string>>()) {
      option_rules.push_back(cmp::parse_tolerance_rule(text));
    }
  }
  const cmp::ToleranceSet tolerances = cmp::combine_tolerances(
      tolerance_file ? &*tolerance_file : nullptr, option_default, option_rules);

  const cmp::TraceFile reference = cmp::read_trace(files[0]);
  const cmp::TraceFile candidate = cmp::read_trace(files[1]);
  // Traces of different arms have nothing to compare sample by sample: refused, as aic-plot
  // compare refuses them, instead of a table of every dataset failing.
  if (const auto difference = cmp::arm_difference(reference, candidate)) {
    throw cmp::Error(files[1] + " is of another arm than " + files[0] + " (" + *difference +
                     "): compare traces of one arm");
  }
  double from = -std::numeric_limits<double>::infinity();
  if (vm.count("from")) {
    from = cmp::parse_tolerance_value(vm["from"].as<std::string>(), "--from");
  }
  const cmp::Report report = cmp::compare(reference, candidate, tolerances, from);
  // The summary, asked for, comes first: above a long table, and whatever it says; --quiet
  // leaves it alone.
  if (summary) {
    cmp::write_summary_text(std::cout, cmp::summary_rows(reference, candidate));
    if (!quiet) std::cout << '\n';
  }
  if (json) {
    cmp::write_json(std::cout, report);
  } else if (!quiet) {
    cmp::write_text(std::cout, report, vm.count("wide") > 0);
  }
  std::cout.flush();
  if (!std::cout) throw cmp::Error("cannot write the report to stdout");
  return report.passed ? kExitPass : kExitFail;
}

}  // namespace

int main(int argc, char** argv) {
  aic::io::silence_hdf5_errors();
  // Errors are one line, "aic-compare: error: WHAT" (out of memory included), and exit status 2;
  // a bad option adds where to look.
  return aic::program::run_main("aic-compare: error", kExitError, [&] {
    try {
      return run(argc, argv);
    } catch (const po::error& e) {
      std::cerr << "aic-compare: error: " << e.what() << "\nTry 'aic-compare --help'.\n";
      return kExitError;
    }
  });
}
