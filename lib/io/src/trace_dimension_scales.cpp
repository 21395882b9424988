// TraceWriter::add_dimension_scales: the dimension scales (H5DS, the HDF5 high-level library) of
// a trace, for netCDF-4 readers (docs/hdf5-format.md).
#include <hdf5.h>
// after hdf5.h, which it needs
#include <H5DSpublic.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "hdf5_util.hpp"
#include "trace_writer_internal.hpp"

namespace aic::io {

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

// Which scales are attached to which axis of which channel, in the order they were attached.
struct Attachments {
  explicit Attachments(std::size_t channels) : of_channel(channels) {}
  void attach(std::size_t channel, int axis, const std::string& scale) {
    auto& on_axis = of_channel[channel][static_cast<std::size_t>(axis)];
    if (std::find(on_axis.begin(), on_axis.end(), scale) != on_axis.end()) return;  // as H5DS
    on_axis.push_back(scale);
    auto& list = of_scale[scale];
    list.emplace_back(channel, axis);
  }
  std::vector<std::array<std::vector<std::string>, 2>> of_channel;  // scale paths of axes 0, 1
  // scale path -> (channel, axis); a std::map, so in the order of the paths, as the scales are
  // independent of one another.
  std::map<std::string, std::vector<std::pair<std::size_t, int>>> of_scale;
};

// DIMENSION_LIST of a dataset of `rank` axes: for each axis the object references of its scales
// (a variable-length sequence of H5T_STD_REF_OBJ), as H5DSattach_scale writes it. Nothing when no
// scale is attached.
bool write_dimension_list(hid_t file, hid_t dataset, int rank,
                          const std::array<std::vector<std::string>, 2>& scales) {
  if (scales[0].empty() && scales[1].empty()) return true;
  std::array<std::vector<hobj_ref_t>, 2> refs;
  std::array<hvl_t, 2> lists{};
  for (std::size_t a = 0; a < static_cast<std::size_t>(rank); ++a) {
    refs[a].resize(scales[a].size());
    for (std::size_t k = 0; k < scales[a].size(); ++k) {
      if (H5Rcreate(&refs[a][k], file, scales[a][k].c_str(), H5R_OBJECT, -1) < 0) return false;
    }
    lists[a].len = refs[a].size();
    lists[a].p = refs[a].empty() ? nullptr : refs[a].data();
  }
  const hsize_t count[1] = {static_cast<hsize_t>(rank)};
  const hid_t type = H5Tvlen_create(H5T_STD_REF_OBJ);
  const hid_t space = H5Screate_simple(1, count, nullptr);
  const hid_t attribute = type >= 0 && space >= 0 ? H5Acreate2(dataset, DIMENSION_LIST, type, space,
                                                               H5P_DEFAULT, H5P_DEFAULT)
                                                  : H5I_INVALID_HID;
  bool ok = attribute >= 0 && H5Awrite(attribute, type, lists.data()) >= 0;
  if (attribute >= 0) ok = H5Aclose(attribute) >= 0 && ok;
  if (space >= 0) H5Sclose(space);
  if (type >= 0) H5Tclose(type);
  return ok;
}

// REFERENCE_LIST of a scale: the datasets it is attached to and the axis of each (a compound of
// "dataset", H5T_STD_REF_OBJ, and "dimension", a native int), as H5DSattach_scale writes it.
bool write_reference_list(hid_t file, const std::string& scale,
                          const std::vector<std::pair<std::string, int>>& datasets) {
  struct Entry {
    hobj_ref_t dataset;
    int dimension;
  };
  std::vector<Entry> entries(datasets.size());
  for (std::size_t k = 0; k < datasets.size(); ++k) {
    if (H5Rcreate(&entries[k].dataset, file, datasets[k].first.c_str(), H5R_OBJECT, -1) < 0)
      return false;
    entries[k].dimension = datasets[k].second;
  }
  const hsize_t count[1] = {entries.size()};
  const hid_t type = H5Tcreate(H5T_COMPOUND, sizeof(Entry));
  bool ok = type >= 0 &&
            H5Tinsert(type, "dataset", offsetof(Entry, dataset), H5T_STD_REF_OBJ) >= 0 &&
            H5Tinsert(type, "dimension", offsetof(Entry, dimension), H5T_NATIVE_INT) >= 0;
  const hid_t space = ok ? H5Screate_simple(1, count, nullptr) : H5I_INVALID_HID;
  const hid_t target = space >= 0 ? H5Dopen2(file, scale.c_str(), H5P_DEFAULT) : H5I_INVALID_HID;
  const hid_t attribute =
      target >= 0 ? H5Acreate2(target, REFERENCE_LIST, type, space, H5P_DEFAULT, H5P_DEFAULT)
                  : H5I_INVALID_HID;
  ok = attribute >= 0 && H5Awrite(attribute, type, entries.data()) >= 0;
  if (attribute >= 0) ok = H5Aclose(attribute) >= 0 && ok;
  if (target >= 0) ok = H5Dclose(target) >= 0 && ok;
  if (space >= 0) H5Sclose(space);
  if (type >= 0) H5Tclose(type);
  return ok;
}

// A 1-D dataset of UTF-8 labels at `path`, made a dimension scale named `dimension`.
bool write_label_scale(hid_t file, const std::string& path, const std::string& dimension,
                       const std::vector<std::string>& labels) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  if (type < 0) return false;
  const hsize_t count[1] = {labels.size()};
  bool ok = H5Tset_size(type, H5T_VARIABLE) >= 0 && H5Tset_cset(type, H5T_CSET_UTF8) >= 0;
  const hid_t space = ok ? H5Screate_simple(1, count, nullptr) : H5I_INVALID_HID;
  const hid_t scale = space >= 0 ? H5Dcreate2(file, path.c_str(), type, space, H5P_DEFAULT,
                                              H5P_DEFAULT, H5P_DEFAULT)
                                 : H5I_INVALID_HID;
  std::vector<const char*> text;
  for (const std::string& label : labels) text.push_back(label.c_str());
  // Strings are converted on the way to the file through a buffer that HDF5 allocates and
  // zeroes for every write, 1 MiB unless told: for a few labels that zeroing was a third of the
  // cost of a short run's trace. A few kilobytes hold them.
  const hid_t transfer = H5Pcreate(H5P_DATASET_XFER);
  ok = transfer >= 0 && H5Pset_buffer(transfer, 16 * 1024, nullptr, nullptr) >= 0;
  ok = ok && scale >= 0 && H5Dwrite(scale, type, H5S_ALL, H5S_ALL, transfer, text.data()) >= 0 &&
       H5DSset_scale(scale, dimension.c_str()) >= 0;
  if (transfer >= 0) H5Pclose(transfer);
  if (scale >= 0) ok = H5Dclose(scale) >= 0 && ok;
  if (space >= 0) H5Sclose(space);
  H5Tclose(type);
  return ok;
}

}  // namespace

void check_summary_axes(const std::string& trace, const std::vector<SummaryEntry>& entries,
                        const std::vector<ColumnAxis>& axes) {
  std::map<std::string, std::vector<std::string>> labels_of;  // dimension -> labels
  for (const ColumnAxis& axis : axes) {
    const std::string where = "trace '" + trace + "': summary dimension '" + axis.dimension +
                              "' of '" + axis.channel + "': ";
    const std::string prefix = "/summary/";
    const std::string name =
        axis.channel.rfind(prefix, 0) == 0 ? axis.channel.substr(prefix.size()) : std::string();
    const auto entry = std::find_if(entries.begin(), entries.end(),
                                    [&name](const SummaryEntry& e) { return e.name == name; });
    if (entry == entries.end() || entry->scalar) throw IoError(where + "no vector summary entry");
    if (!valid_name(axis.dimension)) throw IoError(where + "not a valid name");
    if (axis.labels.size() != entry->values.size()) {
      throw IoError(where + std::to_string(axis.labels.size()) + " labels for " +
                    std::to_string(entry->values.size()) + " values");
    }
    if (std::any_of(entries.begin(), entries.end(),
                    [&axis](const SummaryEntry& e) { return e.name == axis.dimension; })) {
      throw IoError(where + "the name of a summary entry");
    }
    const auto [found, added] = labels_of.emplace(axis.dimension, axis.labels);
    if (!added && found->second != axis.labels) {
      throw IoError(where + "other labels than another entry's of that dimension");
    }
  }
}

bool write_summary_scales(hid_t file, const std::vector<ColumnAxis>& axes) {
  std::set<std::string> created;
  for (const ColumnAxis& axis : axes) {
    const std::string path = "/summary/" + axis.dimension;
    if (created.insert(path).second &&
        !write_label_scale(file, path, axis.dimension, axis.labels)) {
      return false;
    }
    const hid_t scale = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
    const hid_t dataset =
        scale >= 0 ? H5Dopen2(file, axis.channel.c_str(), H5P_DEFAULT) : H5I_INVALID_HID;
    bool ok = dataset >= 0 && H5DSattach_scale(dataset, scale, 0) >= 0;
    if (dataset >= 0) ok = H5Dclose(dataset) >= 0 && ok;
    if (scale >= 0) ok = H5Dclose(scale) >= 0 && ok;
    if (!ok) return false;
  }
  return true;
}

void TraceWriter::add_dimension_scales(const std::string& time_channel,
                                       const std::vector<ColumnAxis>& axes) {
  drain();
  const hdf5::Guard hdf5_lock;
  if (closed_) throw_closed();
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
  datasets_flushed_ = false;  // (rows() == 0: no flush came yet)
  const hid_t time = hdf5_->datasets[time_index];
  if (H5DSset_scale(time, time_name.c_str()) < 0) {
    fail("adding dimension scales at " + time_channel);
  }
  // The attachments, written at the end as one DIMENSION_LIST a channel and one REFERENCE_LIST
  // a scale, what H5DSattach_scale writes (the names and types of H5DS, so that any reader of
  // dimension scales reads them), without its reading and rewriting of both for each attachment.
  Attachments attachments(channels_.size());
  std::set<std::string> linked{group_of(time_channel)};
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (i == time_index) continue;
    attachments.attach(i, 0, time_channel);
    const std::string group = group_of(channels_[i].path);
    if (!linked.insert(group).second) continue;
    const std::string link = child(group, time_name);
    if (hdf5::link_exists(hdf5_->file, link)) {
      throw IoError("trace '" + file + "': dimension scales: '" + link +
                    "' is already taken (the time axis is linked there)");
    }
    if (H5Lcreate_hard(hdf5_->file, time_channel.c_str(), hdf5_->file, link.c_str(), H5P_DEFAULT,
                       H5P_DEFAULT) < 0) {
      fail("adding dimension scales at " + link);
    }
  }
  std::map<std::string, std::vector<std::string>> created;  // scale path -> labels
  for (const ColumnAxis& axis : axes) {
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
    auto found = created.find(path);
    if (found != created.end()) {
      if (found->second != axis.labels) {
        throw IoError(where + "other labels than another channel of the group");
      }
    } else {
      if (hdf5::link_exists(hdf5_->file, path)) throw IoError(where + "'" + path + "' is taken");
      if (!write_label_scale(hdf5_->file, path, axis.dimension, axis.labels)) {
        fail("adding dimension scales at " + path);
      }
      created.emplace(path, axis.labels);
    }
    attachments.attach(i, 1, path);
  }
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (!write_dimension_list(hdf5_->file, hdf5_->datasets[i], channels_[i].vector_valued ? 2 : 1,
                              attachments.of_channel[i])) {
      fail("adding dimension scales at " + channels_[i].path);
    }
  }
  for (const auto& [scale, channels] : attachments.of_scale) {
    std::vector<std::pair<std::string, int>> list;
    for (const auto& [i, axis] : channels) list.emplace_back(channels_[i].path, axis);
    if (!write_reference_list(hdf5_->file, scale, list)) {
      fail("adding dimension scales at " + scale);
    }
  }
}

}  // namespace aic::io
