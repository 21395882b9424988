// Writes small aic-trace files into the folder given as the only argument: seeds of fuzz_trace
// beside the golden traces, a few rows each so that the fuzzer's mutations reach the structure
// rather than the bulk of the data.
#include <cstdio>
#include <exception>
#include <filesystem>

#include "trace_writer.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_trace_seeds FOLDER\n");
    return 2;
  }
  namespace t = aic::compare::testing;
  const std::filesystem::path folder = argv[1];
  try {
    std::filesystem::create_directories(folder);
    t::write_trace(folder / "rows4.h5", t::make_trace(4, 0.01));
    t::TraceSpec v2 = t::make_trace(3, 0.001);
    v2.format_version = 2;
    v2.status = "diverged";
    v2.status_message = "diverged at t = 0.002 s";
    v2.datasets.push_back({"/sensor/position", 2, {0.0, 0.1, 0.2, 0.3, 0.4, 0.5}, false});
    t::write_trace(folder / "format2.h5", v2);
    t::TraceSpec matrix = t::make_trace(2, 0.5);
    matrix.dataset("/lyapunov/V").as_matrix = true;
    t::write_trace(folder / "matrix.h5", matrix);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_trace_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
