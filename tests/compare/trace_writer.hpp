#pragma once

// Writes small aic-trace files (docs/hdf5-format.md) for the tests, with the HDF5 C++ API.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace aic::compare::testing {

struct DatasetSpec {
  std::string path;            ///< e.g. "/joint/position"
  std::size_t columns = 1;     ///< 1 writes an N-vector unless as_matrix
  std::vector<double> values;  ///< row-major, rows = values.size() / columns
  bool as_matrix = false;      ///< write a single column as N x 1 instead of N
};

struct TraceSpec {
  std::optional<std::string> format = "aic-trace";
  long long format_version = 1;
  std::optional<std::string> status = "completed";
  std::string status_message;
  std::string software_version = "0.1.0";
  std::string source_revision = "abc123";
  std::string scenario = "simulation:\n  duration: 1.0\n  time_step: 1.0e-4\n";
  std::vector<double> time;
  std::vector<DatasetSpec> datasets;
  std::vector<DatasetSpec> summary;  ///< written under /summary

  DatasetSpec& dataset(const std::string& path);
};

/// A trace with time 0, dt, ..., (n-1) dt and the datasets /joint/position (N x 2, sin and cos),
/// /error/tracking (N x 2) and /lyapunov/V (N), plus one /summary metric.
TraceSpec make_trace(std::size_t n = 101, double dt = 0.01, double start = 0.0);

void write_trace(const std::filesystem::path& file, const TraceSpec& spec);

/// A fresh, empty folder removed when the object goes out of scope.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] std::filesystem::path file(const std::string& name) const { return path_ / name; }
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace aic::compare::testing
