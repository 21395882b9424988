#include "trace_writer.hpp"

#include <H5Cpp.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <stdexcept>

namespace aic::compare::testing {

DatasetSpec& TraceSpec::dataset(const std::string& path) {
  for (DatasetSpec& d : datasets) {
    if (d.path == path) return d;
  }
  throw std::invalid_argument("no dataset " + path + " in the test trace");
}

TraceSpec make_trace(std::size_t n, double dt, double start) {
  TraceSpec spec;
  DatasetSpec position{"/joint/position", 2, {}, false};
  DatasetSpec error{"/error/tracking", 2, {}, false};
  DatasetSpec lyapunov{"/lyapunov/V", 1, {}, false};
  for (std::size_t i = 0; i < n; ++i) {
    const double t = start + static_cast<double>(i) * dt;
    spec.time.push_back(t);
    position.values.insert(position.values.end(), {std::sin(t), std::cos(t)});
    error.values.insert(error.values.end(), {1e-3 * t, -2e-3 * t});
    lyapunov.values.push_back(10.0 * std::exp(-t));
  }
  spec.datasets = {position, error, lyapunov};
  spec.summary = {{"/summary/rms_tracking_error", 1, {0.5}, false}};
  return spec;
}

namespace {

void string_attribute(H5::H5File& file, const char* name, const std::string& value) {
  const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  H5::Attribute attribute = file.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  attribute.write(type, value);
}

H5::Group ensure_groups(H5::H5File& file, const std::string& path) {
  H5::Group group = file.openGroup("/");
  std::size_t begin = 1;
  while (true) {
    const auto slash = path.find('/', begin);
    if (slash == std::string::npos) return group;
    const std::string name = path.substr(begin, slash - begin);
    group = group.nameExists(name) ? group.openGroup(name) : group.createGroup(name);
    begin = slash + 1;
  }
}

void write_dataset(H5::H5File& file, const DatasetSpec& spec, bool scalar = false) {
  H5::Group group = ensure_groups(file, spec.path);
  const std::string name = spec.path.substr(spec.path.rfind('/') + 1);
  const hsize_t rows = spec.values.size() / spec.columns;
  const bool matrix = spec.columns > 1 || spec.as_matrix;
  H5::DataSet dataset;
  if (scalar) {
    dataset = group.createDataSet(name, H5::PredType::IEEE_F64LE, H5::DataSpace(H5S_SCALAR));
  } else {
    const hsize_t dims[2] = {rows, spec.columns};
    const hsize_t max_dims[2] = {H5S_UNLIMITED, spec.columns};
    const hsize_t chunk[2] = {64, spec.columns};
    H5::DSetCreatPropList properties;
    properties.setChunk(matrix ? 2 : 1, chunk);
    properties.setDeflate(1);
    dataset = group.createDataSet(name, H5::PredType::IEEE_F64LE,
                                  H5::DataSpace(matrix ? 2 : 1, dims, max_dims), properties);
  }
  if (!spec.values.empty()) dataset.write(spec.values.data(), H5::PredType::NATIVE_DOUBLE);
  const H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  dataset.createAttribute("units", type, H5::DataSpace(H5S_SCALAR)).write(type, std::string("1"));
  dataset.createAttribute("description", type, H5::DataSpace(H5S_SCALAR))
      .write(type, std::string("test data"));
}

}  // namespace

void write_trace(const std::filesystem::path& file, const TraceSpec& spec) {
  H5::H5File h5(file.string(), H5F_ACC_TRUNC);
  if (spec.format) string_attribute(h5, "format", *spec.format);
  const long long version = spec.format_version;
  h5.createAttribute("format_version", H5::PredType::STD_I64LE, H5::DataSpace(H5S_SCALAR))
      .write(H5::PredType::NATIVE_LLONG, &version);
  string_attribute(h5, "software_version", spec.software_version);
  string_attribute(h5, "source_revision", spec.source_revision);
  string_attribute(h5, "scenario", spec.scenario);
  if (spec.status) string_attribute(h5, "status", *spec.status);
  string_attribute(h5, "status_message", spec.status_message);
  string_attribute(h5, "created_utc", "2026-01-01T00:00:00Z");
  write_dataset(h5, DatasetSpec{"/time", 1, spec.time, false});
  for (const DatasetSpec& d : spec.datasets) write_dataset(h5, d);
  for (const DatasetSpec& d : spec.summary) write_dataset(h5, d, d.values.size() == 1);
}

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  path_ = std::filesystem::temp_directory_path() /
          ("aic-compare-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

}  // namespace aic::compare::testing
