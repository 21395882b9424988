#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace aic::compare {

/// One trace dataset of an aic-trace file (see docs/hdf5-format.md): `rows` samples along time,
/// `columns` values per sample (1 for an N-vector), stored row-major.
struct TraceDataset {
  std::string path;  ///< absolute HDF5 path, e.g. "/joint/position"
  std::size_t rows = 0;
  std::size_t columns = 0;
  std::vector<double> values;  ///< rows * columns, value (i, j) at values[i * columns + j]

  [[nodiscard]] double at(std::size_t row, std::size_t column) const {
    return values[row * columns + column];
  }
};

/// The root attributes of an aic-trace file; the optional ones are nullopt when absent.
struct TraceAttributes {
  std::string format;  ///< always "aic-trace"
  long long format_version = 0;
  std::optional<std::string> software_version;
  std::optional<std::string> source_revision;
  std::optional<std::string> scenario;  ///< resolved scenario as YAML text
  std::optional<std::string> status;    ///< completed, diverged, singular or interrupted
  std::optional<std::string> status_message;
  std::optional<std::string> created_utc;
};

/// One dataset of the /summary group: a scalar (one value) or a vector metric.
struct SummaryMetric {
  std::string name;  ///< e.g. "rms_tracking_error"
  std::vector<double> values;
  std::string units;  ///< the `units` attribute, empty if absent
};

/// An aic-trace file in memory: its attributes, the time grid and every trace dataset (all
/// datasets except /time and those under /summary), sorted by path.
struct TraceFile {
  std::string file;  ///< the name it was read from, for messages
  TraceAttributes attributes;
  std::vector<double> time;  ///< /time, s, finite and strictly increasing
  std::vector<TraceDataset> datasets;
  std::vector<SummaryMetric> summary;  ///< the /summary group, sorted by name (not compared)

  /// The dataset at `path`, or nullptr.
  [[nodiscard]] const TraceDataset* find(const std::string& path) const;
};

/// Reads an aic-trace file through io::TraceFile, the one reader of trace files. Throws Error,
/// naming the file and the reason, when the file is missing or unreadable, is not HDF5, has no
/// `format` attribute equal to "aic-trace", has a format_version other than
/// simulation::kOldestTraceFormatVersion to simulation::kTraceFormatVersion
/// (aic/simulation/trace_format.hpp, the version the runner writes), has no /time or a /time that
/// is empty, not finite or not strictly increasing, or has a trace dataset that is not numeric,
/// not 1-D or 2-D, or whose row count is not the length of /time, or a dataset (/summary's too)
/// that declares more values than the file stores (more than 1032 bytes of values per stored
/// byte, deflate's limit). HDF5's own printing of errors is turned off
/// (io::silence_hdf5_errors).
[[nodiscard]] TraceFile read_trace(const std::string& file);

}  // namespace aic::compare
