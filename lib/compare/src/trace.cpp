// aic-compare's view of a trace: io::TraceFile (the one reader of trace files) read whole, with
// the checks an aic-trace must pass to be compared.
#include "aic/compare/trace.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "aic/compare/error.hpp"
#include "aic/io/trace.hpp"
#include "aic/simulation/trace_format.hpp"

namespace aic::compare {

const TraceDataset* TraceFile::find(const std::string& path) const {
  const auto it = std::lower_bound(
      datasets.begin(), datasets.end(), path,
      [](const TraceDataset& dataset, const std::string& key) { return dataset.path < key; });
  return it != datasets.end() && it->path == path ? &*it : nullptr;
}

namespace {

std::string format_time(double t) {
  std::ostringstream out;
  out.precision(17);
  out << t;
  return out.str();
}

std::optional<std::string> string_attribute(const io::TraceFile& h5, const std::string& file,
                                            const std::string& name) {
  if (!h5.has_attribute(name)) return std::nullopt;
  const auto it = h5.string_attributes().find(name);
  if (it == h5.string_attributes().end()) {
    throw Error(file + ": root attribute '" + name + "' is not a string");
  }
  return it->second;
}

TraceAttributes read_attributes(const io::TraceFile& h5, const std::string& file) {
  using simulation::kOldestTraceFormatVersion, simulation::kTraceFormatVersion;
  TraceAttributes attributes;
  const auto format = string_attribute(h5, file, "format");
  if (!format) {
    throw Error(file + ": not an aic-trace file (the root attribute 'format' is missing)");
  }
  if (*format != "aic-trace") {
    throw Error(file + ": not an aic-trace file (format is '" + *format +
                "', expected 'aic-trace')");
  }
  attributes.format = *format;
  if (!h5.has_attribute("format_version")) {
    throw Error(file + ": the root attribute 'format_version' is missing");
  }
  const auto version = h5.integer_attributes().find("format_version");
  if (version == h5.integer_attributes().end()) {
    throw Error(file + ": the root attribute 'format_version' is not an integer");
  }
  if (version->second < kOldestTraceFormatVersion || version->second > kTraceFormatVersion) {
    throw Error(file + ": unsupported format_version " + std::to_string(version->second) +
                " (this aic-compare reads versions " + std::to_string(kOldestTraceFormatVersion) +
                " to " + std::to_string(kTraceFormatVersion) + ")");
  }
  attributes.format_version = version->second;
  attributes.software_version = string_attribute(h5, file, "software_version");
  attributes.source_revision = string_attribute(h5, file, "source_revision");
  attributes.scenario = string_attribute(h5, file, "scenario");
  attributes.status = string_attribute(h5, file, "status");
  attributes.status_message = string_attribute(h5, file, "status_message");
  attributes.created_utc = string_attribute(h5, file, "created_utc");
  return attributes;
}

// A trace dataset: numeric, N or N x k.
TraceDataset read_dataset(const io::TraceFile& h5, const std::string& path,
                          const std::string& file) {
  const io::DatasetLayout layout = h5.layout(path);
  if (!layout.numeric) throw Error(file + ": dataset " + path + " is not numeric");
  const std::size_t rank = layout.shape.size();
  if (rank != 1 && rank != 2) {
    throw Error(file + ": dataset " + path + " has rank " + std::to_string(rank) +
                " (a trace is N or N x k, time along the first axis)");
  }
  io::DatasetData data = h5.read(path);
  TraceDataset result;
  result.path = path;
  result.rows = data.shape[0];
  result.columns = rank == 2 ? data.shape[1] : 1;
  result.values = std::move(data.values);
  return result;
}

bool starts_with(const std::string& text, const std::string& prefix) {
  return text.compare(0, prefix.size(), prefix) == 0;
}

void check_time(const TraceDataset& time, const std::string& file) {
  if (time.columns != 1) {
    throw Error(file + ": /time has " + std::to_string(time.columns) +
                " columns, expected a vector");
  }
  if (time.rows == 0) throw Error(file + ": /time has no samples");
  for (std::size_t i = 0; i < time.rows; ++i) {
    const double t = time.values[i];
    if (!std::isfinite(t)) {
      throw Error(file + ": /time is not finite at row " + std::to_string(i));
    }
    if (i > 0 && !(t > time.values[i - 1])) {
      throw Error(file + ": /time is not strictly increasing at row " + std::to_string(i) +
                  " (t = " + format_time(t) + " after " + format_time(time.values[i - 1]) + ")");
    }
  }
}

TraceFile read_checked(const std::string& file) {
  const io::TraceFile h5(file);
  TraceFile trace;
  trace.file = file;
  trace.attributes = read_attributes(h5, file);
  if (!h5.has_dataset("/time")) throw Error(file + ": the dataset /time is missing");
  const std::string summary = "/summary/";
  for (const std::string& path : h5.datasets()) {  // sorted by path
    if (!starts_with(path, summary)) {
      trace.datasets.push_back(read_dataset(h5, path, file));
      continue;
    }
    // The /summary group's numeric datasets of rank 0 or 1; anything else there is skipped.
    const std::string name = path.substr(summary.size());
    if (name.find('/') != std::string::npos) continue;
    const io::DatasetLayout layout = h5.layout(path);
    if (!layout.numeric || layout.shape.size() > 1) continue;
    io::DatasetData data = h5.read(path);
    trace.summary.push_back({name, std::move(data.values), std::move(data.units)});
  }
  const auto time = std::find_if(trace.datasets.begin(), trace.datasets.end(),
                                 [](const TraceDataset& d) { return d.path == "/time"; });
  check_time(*time, file);
  trace.time = std::move(time->values);
  trace.datasets.erase(time);
  for (const TraceDataset& dataset : trace.datasets) {
    if (dataset.rows != trace.time.size()) {
      throw Error(file + ": dataset " + dataset.path + " has " + std::to_string(dataset.rows) +
                  " rows but /time has " + std::to_string(trace.time.size()));
    }
  }
  return trace;
}

}  // namespace

TraceFile read_trace(const std::string& file) {
  try {
    return read_checked(file);
  } catch (const io::IoError& e) {
    throw Error(e.what());
  }
}

}  // namespace aic::compare
