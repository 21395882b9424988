#include <H5Cpp.h>
#include <H5DSpublic.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <map>
#include <set>
#include <system_error>

#include "aic/io/trace.hpp"
#include "hdf5_util.hpp"

namespace aic::io {

struct TraceWriter::Hdf5 {
  H5::H5File file;
  std::vector<H5::DataSet> datasets;
};

namespace {

// The folder that will hold `path`, for the writability check.
std::filesystem::path folder_of(const std::filesystem::path& path) {
  std::filesystem::path parent = path.parent_path();
  return parent.empty() ? std::filesystem::path(".") : parent;
}

void validate_channels(const std::vector<ChannelSpec>& channels, const std::string& file) {
  std::set<std::string> seen;
  if (channels.empty()) throw IoError("trace '" + file + "': no channels declared");
  for (const ChannelSpec& c : channels) {
    const std::string where = "trace '" + file + "': channel '" + c.path + "': ";
    if (c.path.size() < 2 || c.path.front() != '/' || c.path.back() == '/' ||
        c.path.find("//") != std::string::npos) {
      throw IoError(where + "path must be absolute, like /group/name");
    }
    if (c.columns == 0) throw IoError(where + "needs at least one column");
    if (!c.vector_valued && c.columns != 1) {
      throw IoError(where + "a 1-D channel has exactly one column, got " +
                    std::to_string(c.columns));
    }
    if (!seen.insert(c.path).second) throw IoError(where + "declared twice");
    if (c.path == "/summary" || c.path.rfind("/summary/", 0) == 0) {
      throw IoError(where + "/summary is reserved for write_summary()");
    }
  }
  // A channel may not be a group of another channel (e.g. /a and /a/b).
  for (const std::string& p : seen) {
    for (const std::string& q : seen) {
      if (q.size() > p.size() && q.compare(0, p.size(), p) == 0 && q[p.size()] == '/') {
        throw IoError("trace '" + file + "': channel '" + p + "' is also a group of channel '" + q +
                      "'");
      }
    }
  }
}

void ensure_groups(H5::H5File& file, const std::string& path) {
  std::size_t slash = path.find('/', 1);
  while (slash != std::string::npos) {
    const std::string group = path.substr(0, slash);
    if (!hdf5::exists(file, group)) file.createGroup(group);
    slash = path.find('/', slash + 1);
  }
}

}  // namespace

TraceWriter::TraceWriter(std::filesystem::path final_path, std::vector<ChannelSpec> channels,
                         WriterOptions options)
    : final_path_(std::move(final_path)), channels_(std::move(channels)), options_(options) {
  const std::string name = final_path_.string();
  if (final_path_.filename().empty()) throw IoError("trace '" + name + "': not a file name");
  validate_channels(channels_, name);
  if (options_.chunk_rows == 0) throw IoError("trace '" + name + "': chunk_rows must be ≥ 1");
  if (options_.compression_level < 0 || options_.compression_level > 9) {
    throw IoError("trace '" + name + "': compression level must be from 0 to 9, got " +
                  std::to_string(options_.compression_level));
  }
  const std::filesystem::path folder = folder_of(final_path_);
  std::error_code ec;
  if (!std::filesystem::exists(folder, ec)) {
    throw IoError("cannot write trace '" + name + "': folder '" + folder.string() +
                  "' does not exist");
  }
  if (!std::filesystem::is_directory(folder, ec)) {
    throw IoError("cannot write trace '" + name + "': '" + folder.string() + "' is not a folder");
  }
  if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    throw IoError("cannot write trace '" + name + "': folder '" + folder.string() +
                  "' is not writable: " + std::strerror(errno));
  }
  temporary_path_ = final_path_;
  temporary_path_ += ".tmp-" + std::to_string(::getpid());

  for (const ChannelSpec& c : channels_) {
    offsets_.push_back(row_size_);
    row_size_ += c.columns;
  }
  buffer_.assign(options_.chunk_rows * row_size_, 0.0);
  std::size_t widest = 0;
  for (const ChannelSpec& c : channels_) widest = std::max(widest, c.columns);
  gather_.assign(options_.chunk_rows * widest, 0.0);

  hdf5::silence_errors();
  hdf5_ = std::make_unique<Hdf5>();
  std::string current = "(file)";
  try {
    hdf5_->file = H5::H5File(temporary_path_.string(), H5F_ACC_TRUNC);
    created_ = true;
    for (const ChannelSpec& c : channels_) {
      current = c.path;
      ensure_groups(hdf5_->file, c.path);
      const int rank = c.vector_valued ? 2 : 1;
      const hsize_t dims[2] = {0, c.columns};
      const hsize_t max_dims[2] = {H5S_UNLIMITED, c.columns};
      const hsize_t chunk[2] = {options_.chunk_rows, c.columns};
      H5::DataSpace space(rank, dims, max_dims);
      H5::DSetCreatPropList properties;
      properties.setChunk(rank, chunk);
      if (options_.compression_level > 0) {
        properties.setShuffle();  // byte-shuffling float64 helps deflate (ratio and speed)
        properties.setDeflate(options_.compression_level);
      }
      H5::DataSet dataset =
          hdf5_->file.createDataSet(c.path, H5::PredType::IEEE_F64LE, space, properties);
      hdf5::write_string_attribute(dataset, "units", c.units);
      hdf5::write_string_attribute(dataset, "description", c.description);
      hdf5_->datasets.push_back(dataset);
    }
  } catch (const H5::Exception& e) {
    discard();
    throw IoError("cannot create trace '" + temporary_path_.string() + "', dataset '" + current +
                  "': " + hdf5::message(e));
  }
}

TraceWriter::~TraceWriter() {
  if (!closed_) discard();
}

void TraceWriter::discard() noexcept {
  if (hdf5_) {
    try {
      hdf5_->datasets.clear();
      hdf5_->file.close();
    } catch (...) {
      // The file is deleted below anyway.
    }
    hdf5_.reset();
  }
  if (created_) {  // never delete what this writer did not create
    std::error_code ec;
    std::filesystem::remove(temporary_path_, ec);
    created_ = false;
  }
}

void TraceWriter::set_attribute(const std::string& name, const std::string& value) {
  if (closed_) throw IoError("trace '" + final_path_.string() + "': already closed");
  try {
    hdf5::write_string_attribute(hdf5_->file, name, value);
  } catch (const H5::Exception& e) {
    throw IoError("trace '" + temporary_path_.string() + "': cannot set attribute '" + name +
                  "': " + hdf5::message(e));
  }
}

void TraceWriter::set_attribute(const std::string& name, std::int64_t value) {
  if (closed_) throw IoError("trace '" + final_path_.string() + "': already closed");
  try {
    if (hdf5_->file.attrExists(name)) hdf5_->file.removeAttr(name);
    H5::Attribute attribute =
        hdf5_->file.createAttribute(name, H5::PredType::STD_I64LE, H5::DataSpace(H5S_SCALAR));
    attribute.write(H5::PredType::NATIVE_INT64, &value);
  } catch (const H5::Exception& e) {
    throw IoError("trace '" + temporary_path_.string() + "': cannot set attribute '" + name +
                  "': " + hdf5::message(e));
  }
}

std::span<double> TraceWriter::next_row() {
  if (closed_) throw IoError("trace '" + final_path_.string() + "': already closed");
  if (buffered_ == options_.chunk_rows) flush();
  double* row = buffer_.data() + buffered_ * row_size_;
  ++buffered_;
  return {row, row_size_};
}

void TraceWriter::append(std::span<const double> values) {
  if (values.size() != row_size_) {
    throw IoError("trace '" + final_path_.string() + "': a row has " + std::to_string(row_size_) +
                  " values, got " + std::to_string(values.size()));
  }
  std::span<double> row = next_row();
  std::copy(values.begin(), values.end(), row.begin());
}

void TraceWriter::flush() {
  if (buffered_ == 0) return;
  const hsize_t rows = buffered_;
  const hsize_t total = rows_written_ + rows;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const ChannelSpec& c = channels_[i];
    try {
      H5::DataSet& dataset = hdf5_->datasets[i];
      const hsize_t new_dims[2] = {total, c.columns};
      dataset.extend(new_dims);
      H5::DataSpace file_space = dataset.getSpace();
      const hsize_t file_start[2] = {rows_written_, 0};
      const hsize_t count[2] = {rows, c.columns};
      file_space.selectHyperslab(H5S_SELECT_SET, count, file_start);
      // Gather this channel's columns from the row buffer into a contiguous block: much faster
      // than letting HDF5 walk a strided memory selection.
      double* block = gather_.data();
      for (std::size_t r = 0; r < buffered_; ++r) {
        const double* row = buffer_.data() + r * row_size_ + offsets_[i];
        std::copy(row, row + c.columns, block + r * c.columns);
      }
      H5::DataSpace memory_space(2, count);
      dataset.write(block, H5::PredType::NATIVE_DOUBLE, memory_space, file_space);
    } catch (const H5::Exception& e) {
      throw IoError("trace '" + temporary_path_.string() + "': cannot write dataset '" + c.path +
                    "': " + hdf5::message(e));
    }
  }
  rows_written_ = total;
  buffered_ = 0;
}

void TraceWriter::write_summary(const std::vector<SummaryEntry>& entries) {
  if (closed_) throw IoError("trace '" + final_path_.string() + "': already closed");
  std::string current = "/summary";
  try {
    if (!hdf5::exists(hdf5_->file, "/summary")) hdf5_->file.createGroup("/summary");
    for (const SummaryEntry& entry : entries) {
      current = "/summary/" + entry.name;
      if (entry.name.empty() || entry.name.find('/') != std::string::npos) {
        throw IoError("trace '" + temporary_path_.string() + "': summary entry '" + entry.name +
                      "': a name must be non-empty and contain no '/'");
      }
      if (hdf5::exists(hdf5_->file, current)) {
        throw IoError("trace '" + temporary_path_.string() + "': summary entry '" + entry.name +
                      "' written twice");
      }
      if (entry.scalar && entry.values.size() != 1) {
        throw IoError("trace '" + temporary_path_.string() + "': summary entry '" + entry.name +
                      "' is scalar but has " + std::to_string(entry.values.size()) + " values");
      }
      const hsize_t dims[1] = {entry.values.size()};
      H5::DataSpace space = entry.scalar ? H5::DataSpace(H5S_SCALAR) : H5::DataSpace(1, dims);
      H5::DataSet dataset = hdf5_->file.createDataSet(current, H5::PredType::IEEE_F64LE, space);
      if (!entry.values.empty()) dataset.write(entry.values.data(), H5::PredType::NATIVE_DOUBLE);
      hdf5::write_string_attribute(dataset, "units", entry.units);
      hdf5::write_string_attribute(dataset, "description", entry.description);
    }
  } catch (const H5::Exception& e) {
    throw IoError("trace '" + temporary_path_.string() + "': cannot write dataset '" + current +
                  "': " + hdf5::message(e));
  }
}

void TraceWriter::close(std::string_view status, std::string_view message) {
  if (closed_) throw IoError("trace '" + final_path_.string() + "': already closed");
  try {
    flush();
    set_attribute("status", std::string(status));
    set_attribute("status_message", std::string(message));
    try {
      hdf5_->datasets.clear();
      hdf5_->file.close();
    } catch (const H5::Exception& e) {
      throw IoError("trace '" + temporary_path_.string() + "': cannot close: " + hdf5::message(e));
    }
    hdf5_.reset();
    std::error_code ec;
    std::filesystem::rename(temporary_path_, final_path_, ec);
    if (!ec) created_ = false;
    if (ec) {
      throw IoError("cannot rename trace '" + temporary_path_.string() + "' to '" +
                    final_path_.string() + "': " + ec.message());
    }
  } catch (...) {
    discard();
    closed_ = true;
    throw;
  }
  closed_ = true;
}

// ---------------------------------------------------------------------------------------------
// Dimension scales (H5DS, the HDF5 high-level library), for netCDF-4 readers.

namespace {

std::string group_of(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == 0 ? std::string("/") : path.substr(0, slash);
}

std::string child(const std::string& group, const std::string& name) {
  return group == "/" ? "/" + name : group + "/" + name;
}

bool valid_name(const std::string& name) {
  return !name.empty() && name.find('/') == std::string::npos && name != "." && name != "..";
}

}  // namespace

void TraceWriter::add_dimension_scales(const std::string& time_channel,
                                       const std::vector<ColumnAxis>& axes) {
  if (closed_) throw IoError("trace '" + final_path_.string() + "': already closed");
  const std::string file = temporary_path_.string();
  auto index_of = [this, &file](const std::string& path) {
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      if (channels_[i].path == path) return i;
    }
    throw IoError("trace '" + file + "': dimension scales: no channel '" + path + "'");
  };
  const std::size_t time_index = index_of(time_channel);
  if (channels_[time_index].vector_valued) {
    throw IoError("trace '" + file + "': dimension scales: time channel '" + time_channel +
                  "' must be 1-D");
  }
  if (rows() != 0) {
    throw IoError("trace '" + file + "': dimension scales must be added before the first row");
  }
  const std::string time_name = time_channel.substr(time_channel.rfind('/') + 1);
  std::string current = time_channel;
  try {
    H5::DataSet& time = hdf5_->datasets[time_index];
    if (H5DSset_scale(time.getId(), time_name.c_str()) < 0) throw H5::Exception("H5DSset_scale");
    std::set<std::string> linked{group_of(time_channel)};
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      if (i == time_index) continue;
      current = channels_[i].path;
      if (H5DSattach_scale(hdf5_->datasets[i].getId(), time.getId(), 0) < 0) {
        throw H5::Exception("H5DSattach_scale");
      }
      const std::string group = group_of(channels_[i].path);
      if (!linked.insert(group).second) continue;
      const std::string link = child(group, time_name);
      if (hdf5::exists(hdf5_->file, link)) {
        throw IoError("trace '" + file + "': dimension scales: '" + link +
                      "' is already taken (the time axis is linked there)");
      }
      if (H5Lcreate_hard(hdf5_->file.getId(), time_channel.c_str(), hdf5_->file.getId(),
                         link.c_str(), H5P_DEFAULT, H5P_DEFAULT) < 0) {
        throw H5::Exception("H5Lcreate_hard");
      }
    }
    std::map<std::string, std::vector<std::string>> created;  // scale path -> labels
    for (const ColumnAxis& axis : axes) {
      current = axis.channel;
      const std::size_t i = index_of(axis.channel);
      const std::string where = "trace '" + file + "': dimension '" + axis.dimension +
                                "' of channel '" + axis.channel + "': ";
      if (!valid_name(axis.dimension)) throw IoError(where + "not a valid name");
      if (!channels_[i].vector_valued || axis.labels.size() != channels_[i].columns) {
        throw IoError(where + std::to_string(axis.labels.size()) + " labels for " +
                      std::to_string(channels_[i].vector_valued ? channels_[i].columns : 0) +
                      " columns");
      }
      const std::string path = child(group_of(axis.channel), axis.dimension);
      current = path;
      auto found = created.find(path);
      if (found != created.end()) {
        if (found->second != axis.labels) {
          throw IoError(where + "other labels than another channel of the group");
        }
      } else {
        if (hdf5::exists(hdf5_->file, path)) throw IoError(where + "'" + path + "' is taken");
        const H5::StrType type = hdf5::utf8_string_type();
        const hsize_t count[1] = {axis.labels.size()};
        H5::DataSet scale = hdf5_->file.createDataSet(path, type, H5::DataSpace(1, count));
        std::vector<const char*> text;
        for (const std::string& label : axis.labels) text.push_back(label.c_str());
        scale.write(text.data(), type);
        if (H5DSset_scale(scale.getId(), axis.dimension.c_str()) < 0) {
          throw H5::Exception("H5DSset_scale");
        }
        created.emplace(path, axis.labels);
      }
      H5::DataSet scale = hdf5_->file.openDataSet(path);
      if (H5DSattach_scale(hdf5_->datasets[i].getId(), scale.getId(), 1) < 0) {
        throw H5::Exception("H5DSattach_scale");
      }
    }
  } catch (const H5::Exception& e) {
    throw IoError("trace '" + file + "': cannot add dimension scales at '" + current +
                  "': " + hdf5::message(e));
  }
}

}  // namespace aic::io
