// The one reader of trace files: io::TraceFile. aic-compare's read_trace (lib/compare) checks
// an aic-trace's format and time grid on top of it.
#include <H5Cpp.h>
#include <H5DSpublic.h>

#include <algorithm>
#include <fstream>
#include <limits>

#include "aic/io/trace.hpp"
#include "hdf5_util.hpp"

namespace aic::io {

struct TraceFile::Hdf5 {
  H5::H5File file;
};

namespace {

// Every path (link) that names a dataset: a dataset linked twice is listed twice.
herr_t collect_dataset(hid_t group, const char* name, const H5L_info_t* link, void* data) {
  if (link->type != H5L_TYPE_HARD) return 0;
  H5O_info_t info;
  if (H5Oget_info_by_name(group, name, &info, H5P_DEFAULT) < 0) return -1;
  if (info.type == H5O_TYPE_DATASET) {
    std::string path(1, '/');
    path.append(name);
    static_cast<std::vector<std::string>*>(data)->push_back(std::move(path));
  }
  return 0;
}

// Fixed-length strings may carry trailing NULs.
std::string without_trailing_nuls(std::string text) {
  while (!text.empty() && text.back() == '\0') text.pop_back();
  return text;
}

// A string attribute of an object, empty if it is absent or not a string.
std::string optional_string_attribute(const H5::H5Object& object, const char* name) {
  if (!object.attrExists(name)) return {};
  const H5::Attribute attribute = object.openAttribute(name);
  if (attribute.getTypeClass() != H5T_STRING) return {};
  std::string value;
  attribute.read(attribute.getStrType(), value);
  return without_trailing_nuls(std::move(value));
}

}  // namespace

TraceFile::TraceFile(const std::filesystem::path& path) : path_(path) {
  const std::string name = path_.string();
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path_, ec);
  if (!std::filesystem::exists(status)) throw IoError(name + ": no such file");
  if (std::filesystem::is_directory(status)) {
    throw IoError(name + ": is a directory, not a trace file");
  }
  if (!std::ifstream(path_, std::ios::binary)) throw IoError(name + ": cannot open for reading");
  const hdf5::QuietErrors quiet;
  bool is_hdf5 = false;
  try {
    is_hdf5 = H5::H5File::isHdf5(name);
  } catch (const H5::Exception&) {
    is_hdf5 = false;
  }
  if (!is_hdf5) throw IoError(name + ": not an HDF5 file");
  hdf5_ = std::make_unique<Hdf5>();
  try {
    hdf5_->file.openFile(name, H5F_ACC_RDONLY);
    const int count = hdf5_->file.getNumAttrs();
    for (int i = 0; i < count; ++i) {
      H5::Attribute attribute = hdf5_->file.openAttribute(static_cast<unsigned>(i));
      const std::string current = attribute.getName();
      const H5T_class_t type = attribute.getTypeClass();
      if (type == H5T_STRING) {
        std::string value;
        attribute.read(attribute.getStrType(), value);
        strings_[current] = without_trailing_nuls(std::move(value));
      } else if (type == H5T_INTEGER && attribute.getSpace().getSimpleExtentNpoints() == 1) {
        std::int64_t value = 0;
        attribute.read(H5::PredType::NATIVE_INT64, &value);
        integers_[current] = value;
      }
    }
  } catch (const H5::Exception& e) {
    throw IoError(name + ": cannot read the HDF5 file: " + hdf5::message(e));
  }
}

TraceFile::TraceFile(TraceFile&&) noexcept = default;
TraceFile& TraceFile::operator=(TraceFile&&) noexcept = default;
TraceFile::~TraceFile() = default;

std::string TraceFile::attribute(const std::string& name) const {
  auto it = strings_.find(name);
  if (it == strings_.end()) {
    throw IoError(path_.string() + ": no string root attribute '" + name + "'");
  }
  return it->second;
}

bool TraceFile::has_attribute(const std::string& name) const {
  const hdf5::QuietErrors quiet;
  const htri_t exists = H5Aexists(hdf5_->file.getId(), name.c_str());
  if (exists < 0) H5Eclear2(H5E_DEFAULT);
  return exists > 0;
}

bool TraceFile::has_dataset(const std::string& path) const {
  const hdf5::QuietErrors quiet;
  if (path.empty() || path.front() != '/' || !hdf5::link_exists(hdf5_->file.getId(), path))
    return false;
  H5O_info_t info;
  if (H5Oget_info_by_name(hdf5_->file.getId(), path.c_str(), &info, H5P_DEFAULT) < 0) {
    H5Eclear2(H5E_DEFAULT);
    return false;
  }
  return info.type == H5O_TYPE_DATASET;
}

std::vector<std::string> TraceFile::datasets() const {
  const hdf5::QuietErrors quiet;
  std::vector<std::string> names;
  if (H5Lvisit(hdf5_->file.getId(), H5_INDEX_NAME, H5_ITER_INC, collect_dataset, &names) < 0) {
    H5Eclear2(H5E_DEFAULT);
    throw IoError(path_.string() + ": cannot list the datasets");
  }
  // The dimension scales other than /time are coordinates, not traces (docs/hdf5-format.md).
  std::vector<std::string> traces;
  try {
    for (const std::string& name : names) {
      if (name != "/time") {
        const H5::DataSet dataset = hdf5_->file.openDataSet(name);
        const htri_t scale = H5DSis_scale(dataset.getId());
        if (scale < 0) H5Eclear2(H5E_DEFAULT);
        if (scale > 0) continue;
      }
      traces.push_back(name);
    }
  } catch (const H5::Exception& e) {
    throw IoError(path_.string() + ": cannot list the datasets: " + hdf5::message(e));
  }
  std::sort(traces.begin(), traces.end());
  return traces;
}

DatasetLayout TraceFile::layout(const std::string& path) const {
  const hdf5::QuietErrors quiet;
  if (!has_dataset(path)) throw IoError(path_.string() + ": no dataset " + path);
  try {
    const H5::DataSet dataset = hdf5_->file.openDataSet(path);
    const H5T_class_t type = dataset.getTypeClass();
    const H5::DataSpace space = dataset.getSpace();
    const int rank = space.getSimpleExtentNdims();
    std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
    if (rank > 0) space.getSimpleExtentDims(dims.data());
    DatasetLayout layout;
    layout.shape.assign(dims.begin(), dims.end());
    layout.numeric = type == H5T_FLOAT || type == H5T_INTEGER;
    return layout;
  } catch (const H5::Exception& e) {
    throw IoError(path_.string() + ": cannot read dataset " + path + ": " + hdf5::message(e));
  }
}

DatasetData TraceFile::read(const std::string& path) const {
  const hdf5::QuietErrors quiet;
  const std::string file = path_.string();
  const DatasetLayout layout = this->layout(path);
  if (!layout.numeric) throw IoError(file + ": dataset " + path + " is not numeric");
  try {
    H5::DataSet dataset = hdf5_->file.openDataSet(path);
    // The values declared must be stored in the file: a dataset whose chunks were never written
    // reads as its fill value, so a few bytes of a damaged file could declare terabytes. Deflate
    // packs at most 1032 bytes into one, the most the filters of an aic trace achieve.
    constexpr hsize_t kLargestDeflateRatio = 1032;
    const hsize_t value_size = std::max<hsize_t>(1, dataset.getDataType().getSize());
    const hsize_t largest =
        std::numeric_limits<hsize_t>::max() / std::max<hsize_t>(sizeof(double), value_size);
    hsize_t count = 1;
    for (const std::size_t d : layout.shape) {
      if (d != 0 && count > largest / d) {
        throw IoError(file + ": dataset " + path + " declares more values than can be addressed");
      }
      count *= d;
    }
    const hsize_t stored = dataset.getStorageSize();
    if (count * value_size / kLargestDeflateRatio > stored) {
      throw IoError(file + ": dataset " + path + " declares " + std::to_string(count) +
                    " values but the file stores " + std::to_string(stored) +
                    " bytes of them (a damaged file)");
    }
    DatasetData data;
    data.shape = layout.shape;
    data.values.resize(static_cast<std::size_t>(count));
    if (!data.values.empty()) dataset.read(data.values.data(), H5::PredType::NATIVE_DOUBLE);
    data.units = optional_string_attribute(dataset, "units");
    data.description = optional_string_attribute(dataset, "description");
    return data;
  } catch (const H5::Exception& e) {
    throw IoError(file + ": cannot read dataset " + path + ": " + hdf5::message(e));
  }
}

TraceFile open_trace(const std::filesystem::path& path) {
  return TraceFile(path);
}

}  // namespace aic::io
