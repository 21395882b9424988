// Rows per second of TraceWriter for a 40-column row (the size aic-sim logs), with deflate level
// 4 and 1 (written through HDF5's chunk cache) and 0 (aic-sim's default: whole chunks written
// straight to the file with H5Dwrite_chunk). One row is written every `decimation` RK4 steps, so
// the cost per step is this time divided by the decimation.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "aic/io/trace.hpp"

namespace {

// /time plus channels of 2 and 5 columns: 1 + 17 × 2 + 5 = 40 columns.
std::vector<aic::io::ChannelSpec> forty_columns() {
  std::vector<aic::io::ChannelSpec> channels{{"/time", 1, false, "s", "time"}};
  for (int i = 0; i < 17; ++i) {
    channels.push_back({"/group" + std::to_string(i / 4) + "/channel" + std::to_string(i), 2, true,
                        "m", "benchmark channel"});
  }
  channels.push_back({"/estimate/dynamic", 5, true, "(mixed)", "benchmark channel"});
  return channels;
}

void BM_TraceWriterRows(benchmark::State& state) {
  const int level = static_cast<int>(state.range(0));
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("aic_bench_io_" + std::to_string(::getpid()) + ".h5");
  aic::io::TraceWriter writer(file, forty_columns(), aic::io::WriterOptions{1024, level});
  // Smooth signals, as traces are, so that compression has realistic work; computed before the
  // timed loop so that it measures the writer only.
  constexpr std::size_t kTableRows = 4096;
  const std::size_t width = writer.row_size();
  std::vector<double> table(kTableRows * width);
  for (std::size_t r = 0; r < kTableRows; ++r) {
    const double t = static_cast<double>(r) * 1e-3;
    table[r * width] = t;
    for (std::size_t c = 1; c < width; ++c) {
      table[r * width + c] = std::sin(t * static_cast<double>(c));
    }
  }
  state.SetLabel(level == 0 ? "direct chunk writes" : "through the chunk cache");
  std::size_t i = 0;
  for (auto _ : state) {
    std::span<double> row = writer.next_row();
    const double* source = table.data() + (i % kTableRows) * width;
    std::copy(source, source + width, row.begin());
    benchmark::DoNotOptimize(row.data());
    ++i;
  }
  writer.close("completed", "");
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
  state.counters["bytes_per_row"] = benchmark::Counter(
      static_cast<double>(std::filesystem::file_size(file)) / static_cast<double>(i));
  std::filesystem::remove(file);
}
BENCHMARK(BM_TraceWriterRows)->Arg(4)->Arg(1)->Arg(0)->ArgName("compression")->MinTime(1.0);

}  // namespace
