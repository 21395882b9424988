#include <H5Cpp.h>
#include <H5DSpublic.h>

#include <algorithm>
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

}  // namespace

TraceFile::TraceFile(const std::filesystem::path& path) : path_(path) {
  hdf5::silence_errors();
  const std::string name = path_.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path_, ec)) {
    throw IoError("cannot open trace '" + name + "': no such file");
  }
  hdf5_ = std::make_unique<Hdf5>();
  std::string current = "(file)";
  try {
    hdf5_->file.openFile(name, H5F_ACC_RDONLY);
    const int count = hdf5_->file.getNumAttrs();
    for (int i = 0; i < count; ++i) {
      H5::Attribute attribute = hdf5_->file.openAttribute(static_cast<unsigned>(i));
      current = attribute.getName();
      const H5T_class_t type = attribute.getTypeClass();
      if (type == H5T_STRING) {
        std::string value;
        attribute.read(attribute.getStrType(), value);
        strings_[current] = value;
      } else if (type == H5T_INTEGER && attribute.getSpace().getSimpleExtentNpoints() == 1) {
        std::int64_t value = 0;
        attribute.read(H5::PredType::NATIVE_INT64, &value);
        integers_[current] = value;
      }
    }
  } catch (const H5::Exception& e) {
    throw IoError("cannot read trace '" + name + "', attribute '" + current +
                  "': " + hdf5::message(e));
  }
}

TraceFile::TraceFile(TraceFile&&) noexcept = default;
TraceFile& TraceFile::operator=(TraceFile&&) noexcept = default;
TraceFile::~TraceFile() = default;

std::string TraceFile::attribute(const std::string& name) const {
  auto it = strings_.find(name);
  if (it == strings_.end()) {
    throw IoError("trace '" + path_.string() + "': no string attribute '" + name + "'");
  }
  return it->second;
}

bool TraceFile::has_dataset(const std::string& path) const {
  if (path.empty() || path.front() != '/' || !hdf5::exists(hdf5_->file, path)) return false;
  H5O_info_t info;
  if (H5Oget_info_by_name(hdf5_->file.getId(), path.c_str(), &info, H5P_DEFAULT) < 0) {
    return false;
  }
  return info.type == H5O_TYPE_DATASET;
}

std::vector<std::string> TraceFile::datasets() const {
  std::vector<std::string> names;
  if (H5Lvisit(hdf5_->file.getId(), H5_INDEX_NAME, H5_ITER_INC, collect_dataset, &names) < 0) {
    throw IoError("trace '" + path_.string() + "': cannot list datasets");
  }
  // The dimension scales other than /time are coordinates, not traces (docs/hdf5-format.md).
  std::vector<std::string> traces;
  for (const std::string& name : names) {
    if (name != "/time") {
      const H5::DataSet dataset = hdf5_->file.openDataSet(name);
      if (H5DSis_scale(dataset.getId()) > 0) continue;
    }
    traces.push_back(name);
  }
  std::sort(traces.begin(), traces.end());
  return traces;
}

DatasetData TraceFile::read(const std::string& path) const {
  if (!has_dataset(path)) {
    throw IoError("trace '" + path_.string() + "': no dataset '" + path + "'");
  }
  try {
    H5::DataSet dataset = hdf5_->file.openDataSet(path);
    if (dataset.getTypeClass() != H5T_FLOAT) {
      throw IoError("trace '" + path_.string() + "': dataset '" + path +
                    "' is not a float dataset");
    }
    H5::DataSpace space = dataset.getSpace();
    const int rank = space.getSimpleExtentNdims();
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    if (rank > 0) space.getSimpleExtentDims(dims.data());
    // The values declared must be stored in the file: a dataset whose chunks were never written
    // reads as its fill value, so a few bytes of a damaged file could declare terabytes. Deflate
    // packs at most 1032 bytes into one, the most the filters of an aic trace achieve.
    const hsize_t value_size = std::max<hsize_t>(1, dataset.getDataType().getSize());
    const hsize_t largest =
        std::numeric_limits<hsize_t>::max() / std::max<hsize_t>(sizeof(double), value_size);
    hsize_t count = 1;
    for (const hsize_t d : dims) {
      if (d != 0 && count > largest / d) {
        throw IoError("trace '" + path_.string() + "': dataset '" + path +
                      "' declares more values than can be addressed");
      }
      count *= d;
    }
    const hsize_t stored = dataset.getStorageSize();
    if (count * value_size / 1032 > stored) {
      throw IoError("trace '" + path_.string() + "': dataset '" + path + "' declares " +
                    std::to_string(count) + " values but the file stores " +
                    std::to_string(stored) + " bytes of them (a damaged file)");
    }
    DatasetData data;
    data.shape.assign(dims.begin(), dims.end());
    data.values.resize(static_cast<std::size_t>(count));
    if (!data.values.empty()) dataset.read(data.values.data(), H5::PredType::NATIVE_DOUBLE);
    if (dataset.attrExists("units")) data.units = hdf5::read_string_attribute(dataset, "units");
    if (dataset.attrExists("description")) {
      data.description = hdf5::read_string_attribute(dataset, "description");
    }
    return data;
  } catch (const H5::Exception& e) {
    throw IoError("trace '" + path_.string() + "': cannot read dataset '" + path +
                  "': " + hdf5::message(e));
  }
}

TraceFile open_trace(const std::filesystem::path& path) {
  return TraceFile(path);
}

}  // namespace aic::io
