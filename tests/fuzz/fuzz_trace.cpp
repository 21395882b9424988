// Fuzz target: the trace readers (fuzz_trace_readers.hpp) on well-formed HDF5 files whose
// content the input decides: the root attributes (present or not, strings of either kind,
// integers, arrays, other values), datasets anywhere (names near and far from the format's,
// float, integer or string types, rank 0 to 3, shapes that agree with /time or not, up to
// 2^62 rows left unwritten, chunked and compressed or not, NaN and infinite values), their
// attributes (units, dimension scales) and links (soft, dangling, hard, external). Raw bytes
// reach HDF5's own parser instead, whose bugs are not the readers' (fuzz_trace_bytes.cpp).
#include <hdf5.h>

#include <fuzzer/FuzzedDataProvider.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "fuzz_trace_readers.hpp"

namespace {

constexpr std::array kPaths = {
    "/time",           "/joint/position",  "/joint/velocity",
    "/error/tracking", "/error/impedance", "/estimate/dynamic",
    "/task/position",  "/lyapunov/V",      "/sensor/position",
    "/summary/rms",    "/summary/final",   "/joint/time",
    "/labels",         "/summary",         "/joint",
    "/a/b/c",
};
constexpr std::array kRootAttributes = {"format",          "format_version", "status",
                                        "status_message",  "scenario",       "software_version",
                                        "source_revision", "created_utc"};

void write_string_attribute(hid_t object, const char* name, const std::string& value,
                            bool variable_length) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, variable_length ? H5T_VARIABLE : std::max<std::size_t>(1, value.size()));
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attribute = H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  if (attribute >= 0) {
    if (variable_length) {
      const char* text = value.c_str();
      H5Awrite(attribute, type, &text);
    } else {
      std::string padded = value;
      padded.resize(std::max<std::size_t>(1, value.size()), '\0');
      H5Awrite(attribute, type, padded.data());
    }
    H5Aclose(attribute);
  }
  H5Sclose(space);
  H5Tclose(type);
}

void write_numeric_attribute(hid_t object, const char* name, hid_t type, hsize_t count,
                             const std::vector<double>& values) {
  const hid_t space = count == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr);
  const hid_t attribute = H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  if (attribute >= 0) {
    std::vector<double> buffer(std::max<hsize_t>(1, count), 0.0);
    std::copy_n(values.begin(), std::min(values.size(), buffer.size()), buffer.begin());
    H5Awrite(attribute, H5T_NATIVE_DOUBLE, buffer.data());
    H5Aclose(attribute);
  }
  H5Sclose(space);
}

// An attribute of any of the kinds a reader may meet.
void write_attribute(FuzzedDataProvider& in, hid_t object, const char* name,
                     const std::string& usual) {
  switch (in.ConsumeIntegralInRange(0, 6)) {
    case 0:
      return;  // absent
    case 1:
      write_string_attribute(object, name, usual, in.ConsumeBool());
      return;
    case 2:
      write_string_attribute(object, name, in.ConsumeRandomLengthString(64), in.ConsumeBool());
      return;
    case 3:
      write_numeric_attribute(object, name, H5T_STD_I64LE, 0, {in.ConsumeFloatingPoint<double>()});
      return;
    case 4:
      write_numeric_attribute(object, name, H5T_STD_I32LE, in.ConsumeIntegralInRange<hsize_t>(0, 3),
                              {1.0, 2.0, 3.0});
      return;
    case 5:
      write_numeric_attribute(object, name, H5T_IEEE_F64LE, 0, {in.ConsumeFloatingPoint<double>()});
      return;
    default:
      write_string_attribute(object, name, usual, true);
      return;
  }
}

double value(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange(0, 7)) {
    case 0:
      return std::numeric_limits<double>::quiet_NaN();
    case 1:
      return std::numeric_limits<double>::infinity();
    case 2:
      return -std::numeric_limits<double>::infinity();
    case 3:
      return in.ConsumeFloatingPoint<double>();
    default:
      return in.ConsumeFloatingPointInRange<double>(-10.0, 10.0);
  }
}

hsize_t extent(FuzzedDataProvider& in, hsize_t rows) {
  switch (in.ConsumeIntegralInRange(0, 9)) {
    case 0:
      return 0;
    case 1:
      return rows + 1;
    case 2:
      return rows > 0 ? rows - 1 : 0;
    case 3:
      return in.ConsumeIntegralInRange<hsize_t>(0, 6);
    case 4:
      return hsize_t{1} << in.ConsumeIntegralInRange(20, 62);  // left unwritten
    default:
      return rows;
  }
}

void write_dataset(FuzzedDataProvider& in, hid_t file, const std::string& path, hsize_t rows,
                   bool is_time) {
  const int rank = in.ConsumeProbability<double>() < 0.8 ? (in.ConsumeBool() ? 1 : 2)
                                                         : in.ConsumeIntegralInRange(0, 3);
  std::array<hsize_t, 3> dims{extent(in, rows), in.ConsumeIntegralInRange<hsize_t>(0, 4), 2};
  if (in.ConsumeProbability<double>() < 0.05)
    dims[1] = hsize_t{1} << in.ConsumeIntegralInRange(20, 62);
  double total = 1.0;
  for (int i = 0; i < rank; ++i) total *= static_cast<double>(dims[static_cast<std::size_t>(i)]);
  const bool write = total <= 4096.0;

  hid_t type = H5T_IEEE_F64LE;
  hid_t string_type = -1;
  switch (in.ConsumeIntegralInRange(0, 9)) {
    case 0:
      type = H5T_IEEE_F32LE;
      break;
    case 1:
      type = H5T_STD_I32LE;
      break;
    case 2:
      type = H5T_STD_U8LE;
      break;
    case 3:
      string_type = H5Tcopy(H5T_C_S1);
      H5Tset_size(string_type, 8);
      type = string_type;
      break;
    default:
      break;
  }
  const hid_t space =
      rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(rank, dims.data(), nullptr);
  const hid_t create = H5Pcreate(H5P_DATASET_CREATE);
  if (rank > 0 && (!write || in.ConsumeBool())) {
    std::array<hsize_t, 3> chunk{};
    for (int i = 0; i < rank; ++i) {
      chunk[static_cast<std::size_t>(i)] =
          std::clamp<hsize_t>(dims[static_cast<std::size_t>(i)], 1, 64);
    }
    H5Pset_chunk(create, rank, chunk.data());
    if (in.ConsumeBool()) H5Pset_deflate(create, 1);
  }
  const hid_t links = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(links, 1);
  const hid_t dataset = H5Dcreate2(file, path.c_str(), type, space, links, create, H5P_DEFAULT);
  if (dataset >= 0) {
    if (write && string_type < 0) {
      std::vector<double> values(static_cast<std::size_t>(total));
      double t = 0.0;
      for (double& v : values) {
        if (is_time && in.ConsumeProbability<double>() < 0.9) {
          t += in.ConsumeFloatingPointInRange<double>(0.0, 0.01);
          v = t;
        } else {
          v = value(in);
        }
      }
      if (!values.empty())
        H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    }
    if (in.ConsumeBool()) write_attribute(in, dataset, "units", "m");
    if (in.ConsumeProbability<double>() < 0.2)
      write_attribute(in, dataset, "CLASS", "DIMENSION_SCALE");
    if (in.ConsumeProbability<double>() < 0.1) write_attribute(in, dataset, "description", "d");
    H5Dclose(dataset);
  }
  H5Pclose(links);
  H5Pclose(create);
  H5Sclose(space);
  if (string_type >= 0) H5Tclose(string_type);
}

std::string path_name(FuzzedDataProvider& in) {
  if (in.ConsumeProbability<double>() < 0.8)
    return kPaths[in.ConsumeIntegralInRange<std::size_t>(0, kPaths.size() - 1)];
  std::string name = "/" + in.ConsumeRandomLengthString(12);
  return name;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  aic::io::silence_hdf5_errors();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  const auto& path = aic::fuzz::scratch_file(nullptr, 0, ".h5");
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) return 0;
  for (const char* name : kRootAttributes) {
    const std::string usual = std::string(name) == "format"           ? "aic-trace"
                              : std::string(name) == "format_version" ? "2"
                                                                      : "completed";
    if (std::string(name) == "format_version" && in.ConsumeProbability<double>() < 0.7) {
      const hsize_t one = 0;
      write_numeric_attribute(file, name, H5T_STD_I64LE, one,
                              {static_cast<double>(in.ConsumeIntegralInRange(-1, 3))});
    } else if (std::string(name) == "format" && in.ConsumeProbability<double>() < 0.7) {
      write_string_attribute(file, name, usual, in.ConsumeBool());
    } else {
      write_attribute(in, file, name, usual);
    }
  }
  const hsize_t rows = in.ConsumeIntegralInRange<hsize_t>(0, 40);
  if (in.ConsumeProbability<double>() < 0.9) write_dataset(in, file, "/time", rows, true);
  const int count = in.ConsumeIntegralInRange(0, 6);
  std::vector<std::string> made{"/time"};
  for (int i = 0; i < count; ++i) {
    const std::string name = path_name(in);
    write_dataset(in, file, name, rows, name == "/time");
    made.push_back(name);
  }
  const int links = in.ConsumeIntegralInRange(0, 2);
  for (int i = 0; i < links; ++i) {
    const std::string name = path_name(in);
    const std::string& target = made[in.ConsumeIntegralInRange<std::size_t>(0, made.size() - 1)];
    switch (in.ConsumeIntegralInRange(0, 3)) {
      case 0:
        H5Lcreate_soft(target.c_str(), file, name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
        break;
      case 1:
        H5Lcreate_soft("/nowhere", file, name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
        break;
      case 2:
        H5Lcreate_hard(file, target.c_str(), file, name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
        break;
      default:
        H5Lcreate_external("missing.h5", "/time", file, name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
        break;
    }
  }
  H5Fclose(file);
  aic::fuzz::read_with_both_readers(path);
  return 0;
}
