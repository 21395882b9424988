// TraceWriter: the HDF5 writing of a trace (the datasets, their rows, the attributes, /summary,
// the close and the discarding of a failed file). The writing thread is trace_writer_thread.cpp,
// the dimension scales trace_dimension_scales.cpp, the temporary file's name and clean-up
// temporary_file.cpp.
#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstddef>
#include <set>
#include <system_error>

#include "aic/io/temporary_file.hpp"
#include "aic/io/text.hpp"
#include "aic/io/trace.hpp"
#include "hdf5_util.hpp"
#include "trace_writer_internal.hpp"

namespace aic::io {

namespace {

std::atomic<bool> g_hdf5_damaged{false};

// The reason of an HDF5 failure: the operating system's when the driver reported an errno,
// else HDF5's innermost message.
std::string reason_of(const hdf5::Failure& failure) {
  if (failure.error_number != 0) return os_reason(failure.error_number);
  if (!failure.innermost.empty()) return "HDF5: " + failure.innermost;
  return "HDF5 reported an error without a reason";
}

// After a failed write HDF5 keeps the data it could not write and writes it again when its
// objects are closed; if the file close fails too, HDF5 1.10 keeps a damaged file object (and
// crashes on it when the library shuts down). A file being discarded is never read again, so its
// descriptor is pointed at /dev/null first: every close then succeeds and frees everything.
void detach_from_disk(hid_t file) noexcept {
  void* handle = nullptr;
  if (H5Fget_vfd_handle(file, H5P_DEFAULT, &handle) < 0 || handle == nullptr) {
    H5Eclear2(H5E_DEFAULT);
    return;
  }
  const int fd = *static_cast<int*>(handle);
  const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (null < 0) return;
  if (fd >= 0 && fd != null) ::dup2(null, fd);
  ::close(null);
}

// A variable-length UTF-8 string attribute on an HDF5 object, replacing one of the same name
// (`replace`; an object just created has none).
bool write_string_attribute(hid_t object, const std::string& name, const std::string& value,
                            bool replace = true) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  if (type < 0) return false;
  bool ok = H5Tset_size(type, H5T_VARIABLE) >= 0 && H5Tset_cset(type, H5T_CSET_UTF8) >= 0;
  if (ok && replace && H5Aexists(object, name.c_str()) > 0)
    ok = H5Adelete(object, name.c_str()) >= 0;
  const hid_t space = ok ? H5Screate(H5S_SCALAR) : H5I_INVALID_HID;
  const hid_t attribute =
      space >= 0 ? H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT)
                 : H5I_INVALID_HID;
  const char* text = value.c_str();
  ok = attribute >= 0 && H5Awrite(attribute, type, &text) >= 0;
  if (attribute >= 0) ok = H5Aclose(attribute) >= 0 && ok;
  if (space >= 0) H5Sclose(space);
  H5Tclose(type);
  return ok;
}

bool write_integer_attribute(hid_t object, const std::string& name, std::int64_t value) {
  if (H5Aexists(object, name.c_str()) > 0 && H5Adelete(object, name.c_str()) < 0) return false;
  const hid_t space = H5Screate(H5S_SCALAR);
  if (space < 0) return false;
  const hid_t attribute =
      H5Acreate2(object, name.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  bool ok = attribute >= 0 && H5Awrite(attribute, H5T_NATIVE_INT64, &value) >= 0;
  if (attribute >= 0) ok = H5Aclose(attribute) >= 0 && ok;
  H5Sclose(space);
  return ok;
}

bool ensure_groups(hid_t file, const std::string& path) {
  std::size_t slash = path.find('/', 1);
  while (slash != std::string::npos) {
    const std::string group = path.substr(0, slash);
    if (!hdf5::link_exists(file, group)) {
      const hid_t id = H5Gcreate2(file, group.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      if (id < 0 || H5Gclose(id) < 0) return false;
    }
    slash = path.find('/', slash + 1);
  }
  return true;
}

// A chunked, extendible float64 dataset of `columns` columns (rank 1 when not vector valued).
hid_t create_channel(hid_t file, const ChannelSpec& c, const WriterOptions& options,
                     std::size_t chunks_per_write) {
  const int rank = c.vector_valued ? 2 : 1;
  const hsize_t dims[2] = {0, c.columns};
  const hsize_t max_dims[2] = {H5S_UNLIMITED, c.columns};
  const hsize_t chunk[2] = {options.chunk_rows, c.columns};
  const hid_t space = H5Screate_simple(rank, dims, max_dims);
  const hid_t properties = H5Pcreate(H5P_DATASET_CREATE);
  hid_t dataset = H5I_INVALID_HID;
  bool ok = space >= 0 && properties >= 0 && H5Pset_chunk(properties, rank, chunk) >= 0;
  if (ok && options.compression_level > 0) {
    // Byte-shuffling float64 helps deflate (ratio and speed).
    ok = H5Pset_shuffle(properties) >= 0 &&
         H5Pset_deflate(properties, static_cast<unsigned>(options.compression_level)) >= 0;
  }
  // A chunk cache of one write's chunks (they are flushed before the next write, which then
  // evicts them clean and reuses their memory), not HDF5's 1 MiB: that kept every chunk of a
  // short run's trace in memory, a page fault each 4 KiB.
  const hid_t access = ok ? H5Pcreate(H5P_DATASET_ACCESS) : H5I_INVALID_HID;
  ok = access >= 0 &&
       H5Pset_chunk_cache(access, H5D_CHUNK_CACHE_NSLOTS_DEFAULT,
                          chunks_per_write * options.chunk_rows * c.columns * sizeof(double),
                          H5D_CHUNK_CACHE_W0_DEFAULT) >= 0;
  if (ok) {
    dataset =
        H5Dcreate2(file, c.path.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, properties, access);
  }
  if (access >= 0) H5Pclose(access);
  if (properties >= 0) H5Pclose(properties);
  if (space >= 0) H5Sclose(space);
  if (dataset >= 0 && (!write_string_attribute(dataset, "units", c.units, false) ||
                       !write_string_attribute(dataset, "description", c.description, false))) {
    H5Dclose(dataset);
    return H5I_INVALID_HID;
  }
  return dataset;
}

// Copies `columns` values of each of `rows` rows, `stride` values apart, into `block`, row after
// row. A channel has a few columns: a std::copy of a run-time length called memmove for every
// row of every channel (800 000 calls for a 20 s Test 1, 5 % of its process).
template <std::size_t Columns>
void gather_fixed(const double* from, std::size_t stride, std::size_t rows, double* block) {
  for (std::size_t r = 0; r < rows; ++r, from += stride, block += Columns) {
    for (std::size_t k = 0; k < Columns; ++k) block[k] = from[k];
  }
}

void gather_columns(const double* from, std::size_t stride, std::size_t rows, std::size_t columns,
                    double* block) {
  switch (columns) {
    case 1:
      return gather_fixed<1>(from, stride, rows, block);
    case 2:
      return gather_fixed<2>(from, stride, rows, block);
    case 3:
      return gather_fixed<3>(from, stride, rows, block);
    case 4:
      return gather_fixed<4>(from, stride, rows, block);
    case 5:
      return gather_fixed<5>(from, stride, rows, block);
    case 6:
      return gather_fixed<6>(from, stride, rows, block);
    default:
      for (std::size_t r = 0; r < rows; ++r, from += stride, block += columns)
        std::copy(from, from + columns, block);
  }
}

// Rows `start` to `start + rows` of a dataset of `columns` columns from the contiguous `block`,
// through HDF5's chunk cache.
bool write_hyperslab(hid_t dataset, int rank, hsize_t start, hsize_t rows, hsize_t columns,
                     const double* block) {
  const hsize_t file_start[2] = {start, 0};
  const hsize_t count[2] = {rows, columns};
  const hid_t file_space = H5Dget_space(dataset);
  const hid_t memory_space = H5Screate_simple(rank, count, nullptr);
  const bool ok =
      file_space >= 0 && memory_space >= 0 &&
      H5Sselect_hyperslab(file_space, H5S_SELECT_SET, file_start, nullptr, count, nullptr) >= 0 &&
      H5Dwrite(dataset, H5T_NATIVE_DOUBLE, memory_space, file_space, H5P_DEFAULT, block) >= 0;
  if (memory_space >= 0) H5Sclose(memory_space);
  if (file_space >= 0) H5Sclose(file_space);
  return ok;
}

}  // namespace

void silence_hdf5_errors() noexcept {
  hdf5::silence_errors();
}

bool hdf5_left_damaged() noexcept {
  return g_hdf5_damaged.load();
}

namespace {

void validate_channels(const std::vector<ChannelSpec>& channels, const std::string& file) {
  std::set<std::string> seen;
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

}  // namespace

TraceWriter::TraceWriter(std::filesystem::path final_path, std::vector<ChannelSpec> channels,
                         WriterOptions options)
    : final_path_(std::move(final_path)), channels_(std::move(channels)), options_(options) {
  const std::string name = final_path_.string();
  if (final_path_.filename().empty())
    throw OutputPathError("trace '" + name + "': not a file name");
  validate_channels(channels_, name);
  if (options_.chunk_rows == 0) throw IoError("trace '" + name + "': chunk_rows must be ≥ 1");
  if (options_.compression_level < 0 || options_.compression_level > 9) {
    throw IoError("trace '" + name + "': compression level must be from 0 to 9, got " +
                  std::to_string(options_.compression_level));
  }
  const std::filesystem::path folder = folder_of(final_path_);
  std::error_code ec;
  if (!std::filesystem::exists(folder, ec)) {
    throw OutputPathError("cannot write trace '" + name + "': folder '" + folder.string() +
                          "' does not exist");
  }
  if (!std::filesystem::is_directory(folder, ec)) {
    throw OutputPathError("cannot write trace '" + name + "': '" + folder.string() +
                          "' is not a folder");
  }
  if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    throw OutputPathError("cannot write trace '" + name + "': folder '" + folder.string() +
                          "' is not writable: " + os_reason(errno));
  }
  // The rename at the end replaces a file, never a folder or a device.
  const std::filesystem::file_status existing = std::filesystem::symlink_status(final_path_, ec);
  if (std::filesystem::is_directory(existing)) {
    throw OutputPathError("cannot write trace '" + name + "': it is a folder");
  }
  if (std::filesystem::exists(existing) && !std::filesystem::is_regular_file(existing) &&
      !std::filesystem::is_symlink(existing)) {
    throw OutputPathError("cannot write trace '" + name + "': it exists and is not a regular file");
  }
  remove_abandoned_temporaries(final_path_);
  temporary_path_ = temporary_path_for(final_path_);

  for (const ChannelSpec& c : channels_) {
    offsets_.push_back(row_size_);
    row_size_ += c.columns;
  }
  std::size_t widest = 0;
  for (const ChannelSpec& c : channels_) widest = std::max(widest, c.columns);

  const hdf5::Guard hdf5_lock;
  // Direct chunk writes store the memory's bytes as they are: only when nothing filters the
  // chunks and the file's float64 little-endian is the machine's double.
  direct_chunks_ =
      options_.compression_level == 0 && H5Tequal(H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE) > 0;
  // The chunks of a group are flushed together, once all are written (an HDF5 write and flush
  // per dataset cost about as much for one chunk as for eight). No more chunks than the expected
  // rows fill. Written directly, a chunk goes to the file as soon as its rows are buffered, so
  // the buffer holds one chunk (for Test 1 327 kB, not the group's 2.6 MB: 560 page faults
  // fewer); through the cache, the group's rows are buffered and written at once.
  group_chunks_ = std::max<std::size_t>(1, options_.chunks_per_write);
  if (options_.expected_rows > 0) {
    group_chunks_ = std::min(
        group_chunks_, (options_.expected_rows + options_.chunk_rows - 1) / options_.chunk_rows);
  }
  buffer_rows_ = options_.chunk_rows * (direct_chunks_ ? 1 : group_chunks_);
  // Not zeroed: every buffered row is written by the caller before it is read (gathered), and
  // zeroing 2.6 MB for Test 1 cost 2.4 million instructions.
  buffer_ = std::make_unique_for_overwrite<double[]>(buffer_rows_ * row_size_);
  // A write through the cache gathers all the buffered rows of a channel, a direct write one
  // chunk.
  gather_ = std::make_unique_for_overwrite<double[]>(buffer_rows_ * widest);

  hdf5_ = std::make_unique<Hdf5>();
  created_ = true;  // the name holds this process's id: whatever is there is this writer's
  hdf5_->file = H5Fcreate(temporary_path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (hdf5_->file < 0) fail("creating the file");
  for (const ChannelSpec& c : channels_) {
    if (!ensure_groups(hdf5_->file, c.path)) fail("creating the groups of dataset " + c.path);
    const hid_t dataset =
        create_channel(hdf5_->file, c, options_, direct_chunks_ ? 1 : group_chunks_);
    if (dataset < 0) fail("creating dataset " + c.path);
    hdf5_->datasets.push_back(dataset);
  }
  if (options_.background) start_background();
}

TraceWriter::~TraceWriter() {
  stop_background();
  if (!closed_) discard();
}

void TraceWriter::discard() noexcept {
  const hdf5::Guard hdf5_lock;
  if (hdf5_) {
    if (hdf5_->file >= 0) {
      detach_from_disk(hdf5_->file);
      if (hdf5_->unwritten_dataset >= 0) {
        H5Dwrite_chunk(hdf5_->unwritten_dataset, H5P_DEFAULT, 0, hdf5_->unwritten_offset,
                       hdf5_->unwritten_bytes, hdf5_->unwritten_data);
        hdf5_->unwritten_dataset = H5I_INVALID_HID;
      }
      for (hid_t dataset : hdf5_->datasets) H5Dclose(dataset);
      if (H5Fclose(hdf5_->file) < 0) g_hdf5_damaged.store(true);
    }
    H5Eclear2(H5E_DEFAULT);
    hdf5_.reset();
  }
  if (created_) {  // never delete what this writer did not create
    std::error_code ec;
    if (std::filesystem::is_regular_file(std::filesystem::symlink_status(temporary_path_, ec)))
      std::filesystem::remove(temporary_path_, ec);
    created_ = false;
  }
}

void TraceWriter::fail(const std::string& doing) {
  const hdf5::Guard hdf5_lock;
  const int error_number = errno;
  hdf5::Failure failure = hdf5::last_failure();
  // Some of HDF5's failures leave its error stack empty; the errno of the write that failed is
  // still there. Only errors no internal call makes in passing are taken from it.
  if (failure.error_number == 0 && failure.innermost.empty() &&
      (error_number == ENOSPC || error_number == EDQUOT || error_number == EFBIG ||
       error_number == EIO || error_number == EROFS)) {
    failure.error_number = error_number;
  }
  // A folder removed under the writer fails whatever HDF5 was doing (creating the file, writing
  // a chunk), often with a reason of HDF5's own: say what happened, as the rename does.
  const std::filesystem::path folder = folder_of(final_path_);
  std::error_code folder_ec;
  const bool folder_gone = !std::filesystem::is_directory(folder, folder_ec);
  discard();
  closed_ = true;
  if (folder_gone) {
    throw WriteError("cannot write trace '" + final_path_.string() + "': " + os_reason(ENOENT) +
                         " (the folder '" + folder.string() + "' was removed during the run)",
                     ENOENT);
  }
  throw WriteError("cannot write trace '" + final_path_.string() + "': " + reason_of(failure) +
                       " (" + doing + ")",
                   failure.error_number);
}

void TraceWriter::set_attribute(const std::string& name, const std::string& value) {
  drain();
  const hdf5::Guard hdf5_lock;
  if (closed_) throw_closed();
  if (!write_string_attribute(hdf5_->file, name, value)) fail("writing attribute " + name);
}

void TraceWriter::set_attribute(const std::string& name, std::int64_t value) {
  drain();
  const hdf5::Guard hdf5_lock;
  if (closed_) throw_closed();
  if (!write_integer_attribute(hdf5_->file, name, value)) fail("writing attribute " + name);
}

std::span<double> TraceWriter::next_row() {
  if (closed_) throw_closed();
  if (buffered_ == buffer_rows_) {
    if (background_) {
      hand_off();
    } else {
      flush(false);
    }
  }
  double* row = buffer_.get() + buffered_ * row_size_;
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

void TraceWriter::flush(bool last) {
  // Rows are written when the next one finds the buffer full, so that the trace's last rows are
  // still buffered when it ends, unless there are none.
  if (buffered_ == 0) return;
  write_rows(buffer_.get(), buffered_, rows_written_, last);
  rows_written_ += buffered_;
  buffered_ = 0;
}

void TraceWriter::write_rows(const double* rows, std::size_t count, std::size_t first, bool last) {
  const hdf5::Guard hdf5_lock;
  if (direct_chunks_) {
    write_direct(rows, count, first, last);
  } else {
    write_through_cache(rows, count, first);
    datasets_flushed_ = true;
  }
}

void TraceWriter::throw_closed() {
  drain();  // a failure of the writing thread closed it: that is the error
  throw IoError("trace '" + final_path_.string() + "': already closed");
}

void TraceWriter::write_through_cache(const double* buffer, std::size_t count, std::size_t first) {
  const hsize_t rows = count;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const ChannelSpec& c = channels_[i];
    const hid_t dataset = hdf5_->datasets[i];
    const hsize_t new_dims[2] = {first + rows, c.columns};
    if (H5Dset_extent(dataset, new_dims) < 0) fail("extending dataset " + c.path);
    // Gather this channel's columns from the row buffer into a contiguous block: much faster
    // than letting HDF5 walk a strided memory selection.
    double* block = gather_.get();
    gather_columns(buffer + offsets_[i], row_size_, count, c.columns, block);
    if (!write_hyperslab(dataset, c.vector_valued ? 2 : 1, first, rows, c.columns, block))
      fail("writing dataset " + c.path);
    // Written now rather than when HDF5 evicts the chunks from its cache: a write that fails
    // inside an eviction loses the chunk's memory (HDF5 1.10) and sometimes its reason too. The
    // chunks of one write (at most 8 of at most 40 kB) fit the cache of 1 MiB a dataset, so none
    // is evicted while dirty.
    if (H5Dflush(dataset) < 0) fail("writing dataset " + c.path);
  }
}

// A chunk of chunk_rows rows of a channel's columns, row-major, is the chunk's layout in the
// file (float64 little-endian, checked by the constructor): the buffered chunk (at most
// chunk_rows rows) of each channel is gathered from the row buffer and written with
// H5Dwrite_chunk, bypassing the chunk cache (no copy into it, no fill of a new chunk). The rows of
// a last chunk beyond the extent are zeros, as HDF5's default fill value makes them; a reader
// never sees them. A chunk is written within the datasets' extent, which grows a group of chunks
// at a time and is the rows written when the group's chunks are flushed and when the trace
// ends (`last`).
void TraceWriter::write_direct(const double* rows, std::size_t count, std::size_t first,
                               bool last) {
  const std::size_t chunk_rows = options_.chunk_rows;
  const std::size_t total = first + count;
  if (last ? total != extent_rows_ : total > extent_rows_) {
    const std::size_t extent = last ? total : first + group_chunks_ * chunk_rows;
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      const hsize_t new_dims[2] = {extent, channels_[i].columns};
      if (H5Dset_extent(hdf5_->datasets[i], new_dims) < 0)
        fail("extending dataset " + channels_[i].path);
    }
    extent_rows_ = extent;
  }
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const std::size_t columns = channels_[i].columns;
    double* chunk = gather_.get();
    gather_columns(rows + offsets_[i], row_size_, count, columns, chunk);
    std::fill(chunk + count * columns, chunk + chunk_rows * columns, 0.0);
    const hsize_t offset[2] = {first, 0};
    const std::size_t bytes = chunk_rows * columns * sizeof(double);
    if (H5Dwrite_chunk(hdf5_->datasets[i], H5P_DEFAULT, 0, offset, bytes, chunk) < 0) {
      hdf5_->unwritten_dataset = hdf5_->datasets[i];
      std::copy(offset, offset + 2, hdf5_->unwritten_offset);
      hdf5_->unwritten_data = chunk;
      hdf5_->unwritten_bytes = bytes;
      fail("writing dataset " + channels_[i].path);
    }
  }
  // Each chunk is in the file once written; the datasets' chunk indexes and extents are written
  // when a group's chunks are (the extent is then the rows written), as the chunks of the cache
  // are, so that a failure is met here. One flush of the file's metadata, not one a dataset:
  // each H5Dflush walks HDF5's metadata cache for its dataset's entries (3 million instructions
  // more for Test 1).
  datasets_flushed_ = false;
  if (last || total == extent_rows_) {
    if (H5Fflush(hdf5_->file, H5F_SCOPE_LOCAL) < 0) fail("writing the datasets' chunk indexes");
    datasets_flushed_ = true;
  }
}

void TraceWriter::write_summary(const std::vector<SummaryEntry>& entries,
                                const std::vector<ColumnAxis>& axes) {
  drain();
  const hdf5::Guard hdf5_lock;
  if (closed_) throw_closed();
  for (const SummaryEntry& entry : entries) {
    if (entry.name.empty() || entry.name.find('/') != std::string::npos) {
      throw IoError("trace '" + final_path_.string() + "': summary entry '" + entry.name +
                    "': a name must be non-empty and contain no '/'");
    }
    if (entry.scalar && entry.values.size() != 1) {
      throw IoError("trace '" + final_path_.string() + "': summary entry '" + entry.name +
                    "' is scalar but has " + std::to_string(entry.values.size()) + " values");
    }
  }
  check_summary_axes(final_path_.string(), entries, axes);
  const hid_t file = hdf5_->file;
  // A /summary created now holds only this call's entries: no need to ask HDF5 for each.
  const bool existed = hdf5::link_exists(file, "/summary");
  if (!existed) {
    const hid_t group = H5Gcreate2(file, "/summary", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (group < 0 || H5Gclose(group) < 0) fail("creating group /summary");
  }
  std::set<std::string> names;
  for (const SummaryEntry& entry : entries) {
    const std::string path = "/summary/" + entry.name;
    if (!names.insert(entry.name).second || (existed && hdf5::link_exists(file, path))) {
      throw IoError("trace '" + final_path_.string() + "': summary entry '" + entry.name +
                    "' written twice");
    }
    const hsize_t dims[1] = {entry.values.size()};
    const hid_t space = entry.scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, dims, nullptr);
    const hid_t dataset = space >= 0 ? H5Dcreate2(file, path.c_str(), H5T_IEEE_F64LE, space,
                                                  H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)
                                     : H5I_INVALID_HID;
    bool ok = dataset >= 0 &&
              (entry.values.empty() || H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL,
                                                H5P_DEFAULT, entry.values.data()) >= 0) &&
              write_string_attribute(dataset, "units", entry.units, false) &&
              write_string_attribute(dataset, "description", entry.description, false);
    if (dataset >= 0) ok = H5Dclose(dataset) >= 0 && ok;
    if (space >= 0) H5Sclose(space);
    if (!ok) fail("writing dataset " + path);
  }
  if (!axes.empty() && !write_summary_scales(file, axes)) {
    fail("adding the dimension scales of /summary");
  }
}

void TraceWriter::close(std::string_view status, std::string_view message) {
  drain();
  stop_background();  // the last rows are written here
  const hdf5::Guard hdf5_lock;
  if (closed_) throw_closed();
  flush(true);
  set_attribute("status", std::string(status));
  set_attribute("status_message", std::string(message));
  // Flushed before they are closed: a failed H5Dflush leaves the dataset open with its data,
  // which the close after detach_from_disk() frees, while a failed H5Dclose loses (leaks) it.
  // Each dataset was flushed after the last write to it unless no row came after the datasets
  // were created or given their dimension scales (a flush with nothing to write still costs
  // a walk of every dirty entry of HDF5's metadata cache: 15 of them were 4 % of a short run).
  if (!datasets_flushed_) {
    for (std::size_t i = 0; i < hdf5_->datasets.size(); ++i) {
      if (H5Dflush(hdf5_->datasets[i]) < 0) fail("writing dataset " + channels_[i].path);
    }
  }
  while (!hdf5_->datasets.empty()) {
    const hid_t dataset = hdf5_->datasets.back();
    hdf5_->datasets.pop_back();
    if (H5Dclose(dataset) < 0) fail("writing dataset " + channels_[hdf5_->datasets.size()].path);
  }
  // The file's own metadata is written last. Should that fail, HDF5 cannot be made to release
  // the file (see detach_from_disk): it is left open and the temporary file is removed.
  const hid_t file = hdf5_->file;
  hdf5_->file = H5I_INVALID_HID;
  if (H5Fclose(file) < 0) {
    g_hdf5_damaged.store(true);
    fail("writing the file's metadata");
  }
  hdf5_.reset();
  std::error_code ec;
  std::filesystem::rename(temporary_path_, final_path_, ec);
  if (ec) {
    const std::filesystem::path folder = folder_of(final_path_);
    std::error_code exists_ec;
    const std::string note =
        std::filesystem::is_directory(folder, exists_ec)
            ? "renaming the temporary file " + temporary_path_.string()
            : "the folder '" + folder.string() + "' was removed during the run";
    discard();
    closed_ = true;
    throw WriteError("cannot write trace '" + final_path_.string() + "': " + os_reason(ec.value()) +
                         " (" + note + ")",
                     ec.value());
  }
  created_ = false;
  closed_ = true;
}

}  // namespace aic::io
