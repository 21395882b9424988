// Fuzz target: aic-batch's points file, read whole (read_points) and streamed (stream_points,
// what aic-batch runs). Every input is read or rejected with a std::runtime_error, and both
// readers agree on the points.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <vector>

#include "aic/runner/batch.hpp"
#include "fuzz_support.hpp"

namespace {

bool same(const aic::runner::BatchPoint& a, const aic::runner::BatchPoint& b) {
  return a.folder == b.folder && a.hash == b.hash && a.base == b.base && a.overrides == b.overrides;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& file = aic::fuzz::scratch_file(data, size, ".tsv");
  std::vector<aic::runner::BatchPoint> points;
  try {
    points = aic::runner::read_points(file);
  } catch (const std::runtime_error&) {
    try {
      (void)aic::runner::stream_points(file);
    } catch (const std::runtime_error&) {
      return 0;
    }
    std::fprintf(stderr, "read_points rejects the file, stream_points accepts it\n");
    std::abort();
  }
  auto [count, source] = aic::runner::stream_points(file);
  if (count != points.size()) {
    std::fprintf(stderr, "stream_points counts %zu points, read_points reads %zu\n", count,
                 points.size());
    std::abort();
  }
  for (const auto& expected : points) {
    const std::optional<aic::runner::BatchPoint> p = source();
    if (!p || !same(*p, expected)) {
      std::fprintf(stderr, "stream_points and read_points differ\n");
      std::abort();
    }
  }
  if (source()) {
    std::fprintf(stderr, "stream_points returns more points than it counted\n");
    std::abort();
  }
  return 0;
}
