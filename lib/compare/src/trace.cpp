#include "aic/compare/trace.hpp"

#include <H5Cpp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "aic/compare/error.hpp"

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

std::optional<std::string> string_attribute(const H5::H5File& h5, const std::string& file,
                                            const char* name) {
  if (!h5.attrExists(name)) return std::nullopt;
  const H5::Attribute attribute = h5.openAttribute(name);
  if (attribute.getTypeClass() != H5T_STRING) {
    throw Error(file + ": root attribute '" + name + "' is not a string");
  }
  std::string value;
  attribute.read(attribute.getStrType(), value);
  // Fixed-length strings may carry trailing NULs.
  while (!value.empty() && value.back() == '\0') value.pop_back();
  return value;
}

TraceAttributes read_attributes(const H5::H5File& h5, const std::string& file) {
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
  if (!h5.attrExists("format_version")) {
    throw Error(file + ": the root attribute 'format_version' is missing");
  }
  const H5::Attribute version = h5.openAttribute("format_version");
  if (version.getTypeClass() != H5T_INTEGER || version.getSpace().getSimpleExtentNpoints() != 1) {
    throw Error(file + ": the root attribute 'format_version' is not an integer");
  }
  long long version_value = 0;
  version.read(H5::PredType::NATIVE_LLONG, &version_value);
  if (version_value < kOldestFormatVersion || version_value > kSupportedFormatVersion) {
    throw Error(file + ": unsupported format_version " + std::to_string(version_value) +
                " (this aic-compare reads versions " + std::to_string(kOldestFormatVersion) +
                " to " + std::to_string(kSupportedFormatVersion) + ")");
  }
  attributes.format_version = version_value;
  attributes.software_version = string_attribute(h5, file, "software_version");
  attributes.source_revision = string_attribute(h5, file, "source_revision");
  attributes.scenario = string_attribute(h5, file, "scenario");
  attributes.status = string_attribute(h5, file, "status");
  attributes.status_message = string_attribute(h5, file, "status_message");
  attributes.created_utc = string_attribute(h5, file, "created_utc");
  return attributes;
}

// The values a dataset declares must be stored in the file: one whose chunks were never written
// reads as its fill value, so that a few bytes of a damaged file could declare terabytes to be
// read into memory. Deflate packs at most 1032 bytes into one, the most the filters of an aic
// trace achieve; rows * columns must not overflow either.
void check_stored(const H5::DataSet& dataset, const std::string& path, const std::string& file,
                  hsize_t rows, hsize_t columns) {
  constexpr hsize_t kLargestDeflateRatio = 1032;
  const hsize_t largest = std::numeric_limits<hsize_t>::max();
  const hsize_t value_size = std::max<hsize_t>(1, dataset.getDataType().getSize());
  if (columns != 0 && rows > largest / columns / value_size) {
    throw Error(file + ": dataset " + path + " declares more values than can be addressed");
  }
  const hsize_t bytes = rows * columns * value_size;
  const hsize_t stored = dataset.getStorageSize();
  if (bytes / kLargestDeflateRatio > stored) {
    throw Error(file + ": dataset " + path + " declares " + std::to_string(rows * columns) +
                " values but the file stores " + std::to_string(stored) +
                " bytes of them (a damaged file)");
  }
}

TraceDataset read_dataset(const H5::DataSet& dataset, const std::string& path,
                          const std::string& file) {
  const H5T_class_t type_class = dataset.getTypeClass();
  if (type_class != H5T_FLOAT && type_class != H5T_INTEGER) {
    throw Error(file + ": dataset " + path + " is not numeric");
  }
  const H5::DataSpace space = dataset.getSpace();
  const int rank = space.getSimpleExtentNdims();
  if (rank != 1 && rank != 2) {
    throw Error(file + ": dataset " + path + " has rank " + std::to_string(rank) +
                " (a trace is N or N x k, time along the first axis)");
  }
  hsize_t dims[2] = {0, 1};
  space.getSimpleExtentDims(dims);
  check_stored(dataset, path, file, dims[0], dims[1]);
  TraceDataset result;
  result.path = path;
  result.rows = static_cast<std::size_t>(dims[0]);
  result.columns = static_cast<std::size_t>(dims[1]);
  result.values.resize(result.rows * result.columns);
  if (!result.values.empty()) dataset.read(result.values.data(), H5::PredType::NATIVE_DOUBLE);
  return result;
}

// An HDF5 dimension scale (CLASS = "DIMENSION_SCALE"): the column labels of a trace and the
// links of /time in its groups (docs/hdf5-format.md), which are coordinates, not traces.
bool is_dimension_scale(const H5::DataSet& dataset) {
  if (!dataset.attrExists("CLASS")) return false;
  const H5::Attribute attribute = dataset.openAttribute("CLASS");
  if (attribute.getTypeClass() != H5T_STRING) return false;
  std::string value;
  attribute.read(attribute.getStrType(), value);
  while (!value.empty() && value.back() == '\0') value.pop_back();
  return value == "DIMENSION_SCALE";
}

// Collects every dataset below `group` except those under /summary and the dimension scales
// other than /time, depth first.
void collect(const H5::Group& group, const std::string& prefix, const std::string& file,
             std::vector<TraceDataset>& out) {
  const hsize_t count = group.getNumObjs();
  for (hsize_t i = 0; i < count; ++i) {
    const std::string name = group.getObjnameByIdx(i);
    const std::string path = prefix + "/" + name;
    const H5O_type_t type = group.childObjType(name);
    if (type == H5O_TYPE_GROUP) {
      if (path == "/summary") continue;
      collect(group.openGroup(name), path, file, out);
    } else if (type == H5O_TYPE_DATASET) {
      const H5::DataSet dataset = group.openDataSet(name);
      if (path != "/time" && is_dimension_scale(dataset)) continue;
      out.push_back(read_dataset(dataset, path, file));
    }
  }
}

// The /summary group's numeric datasets of rank 0 or 1; anything else there is skipped.
std::vector<SummaryMetric> read_summary(const H5::H5File& h5, const std::string& file) {
  std::vector<SummaryMetric> out;
  if (!h5.nameExists("summary") || h5.childObjType("summary") != H5O_TYPE_GROUP) return out;
  const H5::Group group = h5.openGroup("summary");
  for (hsize_t i = 0; i < group.getNumObjs(); ++i) {
    const std::string name = group.getObjnameByIdx(i);
    if (group.childObjType(name) != H5O_TYPE_DATASET) continue;
    const H5::DataSet dataset = group.openDataSet(name);
    const H5T_class_t type_class = dataset.getTypeClass();
    if (type_class != H5T_FLOAT && type_class != H5T_INTEGER) continue;
    const H5::DataSpace space = dataset.getSpace();
    const int rank = space.getSimpleExtentNdims();
    if (rank > 1) continue;
    hsize_t size = 1;
    if (rank == 1) space.getSimpleExtentDims(&size);
    check_stored(dataset, "/summary/" + name, file, size, 1);
    SummaryMetric metric;
    metric.name = name;
    metric.values.resize(static_cast<std::size_t>(size));
    if (size > 0) dataset.read(metric.values.data(), H5::PredType::NATIVE_DOUBLE);
    if (dataset.attrExists("units")) {
      const H5::Attribute attribute = dataset.openAttribute("units");
      if (attribute.getTypeClass() == H5T_STRING) {
        attribute.read(attribute.getStrType(), metric.units);
        while (!metric.units.empty() && metric.units.back() == '\0') metric.units.pop_back();
      }
    }
    out.push_back(std::move(metric));
  }
  std::sort(out.begin(), out.end(),
            [](const SummaryMetric& a, const SummaryMetric& b) { return a.name < b.name; });
  return out;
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

}  // namespace

void silence_hdf5_errors() noexcept {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  H5::Exception::dontPrint();
}

namespace {

// HDF5's exceptions name only the failing call; the innermost entry of its error stack says why
// (e.g. "truncated file: eof = 1024, ..."). Clears the stack.
herr_t innermost_entry(unsigned, const H5E_error2_t* entry, void* data) {
  auto* text = static_cast<std::string*>(data);
  if (text->empty() && entry->desc != nullptr) *text = entry->desc;
  return 0;
}

std::string hdf5_reason(const H5::Exception& e) {
  std::string innermost;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost_entry, &innermost);
  H5Eclear2(H5E_DEFAULT);
  std::string reason = e.getDetailMsg();
  if (!innermost.empty() && innermost != reason) reason += ": " + innermost;
  for (char& c : reason)
    if (c == '\n') c = ' ';
  return reason;
}

}  // namespace

TraceFile read_trace(const std::string& file) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (!fs::exists(status)) throw Error(file + ": no such file");
  if (fs::is_directory(status)) throw Error(file + ": is a directory, not a trace file");
  if (!std::ifstream(file, std::ios::binary)) throw Error(file + ": cannot open for reading");

  silence_hdf5_errors();
  bool is_hdf5 = false;
  try {
    is_hdf5 = H5::H5File::isHdf5(file);
  } catch (const H5::Exception&) {
    is_hdf5 = false;
  }
  if (!is_hdf5) throw Error(file + ": not an HDF5 file");

  TraceFile trace;
  trace.file = file;
  try {
    const H5::H5File h5(file, H5F_ACC_RDONLY);
    trace.attributes = read_attributes(h5, file);
    if (!h5.nameExists("time") || h5.childObjType("time") != H5O_TYPE_DATASET) {
      throw Error(file + ": the dataset /time is missing");
    }
    std::vector<TraceDataset> datasets;
    collect(h5, "", file, datasets);
    const auto time = std::find_if(datasets.begin(), datasets.end(),
                                   [](const TraceDataset& d) { return d.path == "/time"; });
    check_time(*time, file);
    trace.time = std::move(time->values);
    datasets.erase(time);
    for (const TraceDataset& dataset : datasets) {
      if (dataset.rows != trace.time.size()) {
        throw Error(file + ": dataset " + dataset.path + " has " + std::to_string(dataset.rows) +
                    " rows but /time has " + std::to_string(trace.time.size()));
      }
    }
    std::sort(datasets.begin(), datasets.end(),
              [](const TraceDataset& a, const TraceDataset& b) { return a.path < b.path; });
    trace.datasets = std::move(datasets);
    trace.summary = read_summary(h5, file);
  } catch (const H5::Exception& e) {
    throw Error(file + ": cannot read the HDF5 file: " + hdf5_reason(e));
  }
  return trace;
}

}  // namespace aic::compare
