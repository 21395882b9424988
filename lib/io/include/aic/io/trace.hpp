// Writing and reading `aic-trace` HDF5 files (docs/hdf5-format.md). The writer knows nothing of
// physics: it writes the channels declared up front, one row per logged sample.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "aic/io/temporary_file.hpp"
#include "aic/simulation/trace_format.hpp"

namespace aic::io {

// A file-system or HDF5 failure; the message names the file (and dataset) and the reason.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The output path cannot be used: its folder is missing or not writable, or the path names a
// folder or something other than a regular file. Found before anything is written.
class OutputPathError : public IoError {
 public:
  using IoError::IoError;
};

// Writing a trace failed: no space left on the device, an I/O error, a file-size limit, the
// folder removed during the run. The message is one line naming the file and the operating
// system's reason (or HDF5's, when the failure is not the operating system's). By the time it is
// thrown the temporary file is removed and a file at the final path is untouched.
class WriteError : public IoError {
 public:
  WriteError(const std::string& message, int error_number)
      : IoError(message), error_number_(error_number) {}
  // The errno of the failure (e.g. ENOSPC), 0 when HDF5 did not say.
  int error_number() const noexcept { return error_number_; }

 private:
  int error_number_;
};

// Turns off HDF5's automatic printing of its error stack for the whole process: aic reports
// errors itself, in one line. Programs call it first. The writer and reader turn it off only
// while they call HDF5, on their thread, and put back what they found: a process that holds aic
// as a library (the Python module beside h5py, both on Debian's shared HDF5) keeps its setting.
void silence_hdf5_errors() noexcept;

// True after HDF5 failed to close a file it had open for writing (an I/O error while it wrote
// its last metadata). HDF5 1.10 then keeps a damaged file object that it dereferences when the
// library shuts down at exit, so a program should end with std::_Exit after reporting the error.
bool hdf5_left_damaged() noexcept;

// The trace's channels, column axes and summary metrics are the simulation's own structs
// (aic/simulation/trace_format.hpp, plain data): what a run declares is what is written.
using ChannelSpec = simulation::Channel;
using ColumnAxis = simulation::ColumnAxis;
using SummaryEntry = simulation::Metric;

struct WriterOptions {
  std::size_t chunk_rows = 1024;     // rows per HDF5 chunk (≥ 1)
  int compression_level = 4;         // deflate level 0..9; 0 writes uncompressed
  std::size_t chunks_per_write = 8;  // chunks written, then flushed together (≥ 1)
  std::size_t expected_rows = 0;     // rows the caller will write, if known: a smaller buffer
  // Write the rows on a thread of the writer's own, so that the caller does not wait for HDF5
  // and the file system (aic-sim when it may use more than one core). The file is the same.
  bool background = false;
};

// Writes to temporary_path_for(final) and renames it to `<final>` on close(). Not copyable.
// Every failure of the file system is a WriteError, after which the temporary file is gone.
// A row is the values of all channels concatenated in declaration order; appending a row never
// allocates (uncompressed: a buffer of one chunk of rows, written when full as whole chunks
// straight to the file with H5Dwrite_chunk, the datasets flushed every chunks_per_write chunks;
// compressed: a buffer of chunks_per_write chunks of rows, written when full as one hyperslab per
// dataset through HDF5's chunk cache, then flushed. Both buffers are allocated by the
// constructor).
class TraceWriter {
 public:
  // Checks that the folder exists and is writable and that the final path is not a folder
  // (OutputPathError, before creating anything), removes abandoned temporaries of the final path,
  // creates the temporary file and every dataset (WriteError). Throws IoError for a bad
  // declaration of channels.
  TraceWriter(std::filesystem::path final_path, std::vector<ChannelSpec> channels,
              WriterOptions options = {});
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;
  // Not closed (e.g. an exception unwinds the run): closes and deletes the temporary file;
  // nothing is left under the final name.
  ~TraceWriter();

  // Root attributes; setting a name again replaces the value.
  void set_attribute(const std::string& name, const std::string& value);
  void set_attribute(const std::string& name, std::int64_t value);

  // The next row to fill (row_size() values, every one must be written by the caller). Valid
  // until the next call of next_row(), append() or close().
  std::span<double> next_row();
  // The same, copying a whole row; throws IoError if values.size() != row_size().
  void append(std::span<const double> values);

  std::size_t row_size() const noexcept { return row_size_; }
  std::size_t rows() const noexcept { return rows_written_ + buffered_; }
  const std::filesystem::path& temporary_path() const noexcept { return temporary_path_; }
  const std::filesystem::path& final_path() const noexcept { return final_path_; }

  // Dimension scales (docs/hdf5-format.md), so that netCDF readers (xarray with h5netcdf) see
  // time-indexed variables with named columns: makes the 1-D channel `time_channel` a dimension
  // scale named after it, attaches it to axis 0 of every other channel, hard-links it under the
  // same name into every group holding a channel (a group opened alone then has its time
  // coordinate; no data is copied), and creates and attaches the labelled column axes. Called
  // once, before the first row; nothing is added per row. Throws IoError (a name already taken,
  // labels that do not match the columns, an unknown channel).
  void add_dimension_scales(const std::string& time_channel, const std::vector<ColumnAxis>& axes);

  // Writes the /summary datasets (names must be new and contain no '/'), and for each of `axes`
  // (channel: "/summary/NAME" of a vector entry) the string dataset /summary/<dimension> of its
  // labels, made a dimension scale and attached to the entry's axis 0, so that netCDF readers
  // (xarray) open /summary with named coordinates; entries naming the same dimension share it
  // (their labels must be the same). Throws IoError for an axis of no vector entry, labels that
  // do not match its length, or a dimension that is also an entry's name.
  void write_summary(const std::vector<SummaryEntry>& entries,
                     const std::vector<ColumnAxis>& axes = {});

  // Flushes, sets the root attributes `status` and `status_message`, closes the file and renames
  // it to the final path (replacing a file of that name). Throws WriteError; after a failure the
  // temporary file is removed.
  void close(std::string_view status, std::string_view message);
  bool closed() const noexcept { return closed_.load(); }

 private:
  struct Hdf5;            // the HDF5 objects, kept out of this header
  struct Background;      // the writing thread of WriterOptions::background
  void flush(bool last);  // writes the buffered rows here; `last`: the trace ends with them
  // `count` rows from `rows`, the first being row `first` of the trace: uncompressed, one chunk
  // of each channel (H5Dwrite_chunk); compressed, one hyperslab a dataset (H5Dwrite).
  void write_rows(const double* rows, std::size_t count, std::size_t first, bool last);
  void write_direct(const double* rows, std::size_t count, std::size_t first, bool last);
  void write_through_cache(const double* rows, std::size_t count, std::size_t first);
  void start_background();     // WriterOptions::background: starts the writing thread
  void hand_off();             // the full buffer to the writing thread, which gives a free one
  void write_in_background();  // the writing thread's loop
  void start_writeback();      // the kernel starts writing the file's pages out
  // Waits until the writing thread has written what it was given; rethrows its failure. Called
  // without the HDF5 lock, which the writing thread takes.
  void drain();
  std::unique_lock<std::mutex> background_idle();  // the same, returning the thread's lock held
  void stop_background() noexcept;                 // drains and ends the writing thread
  [[noreturn]] void throw_closed();
  void discard() noexcept;
  // Discards the file and throws the WriteError of the HDF5 failure that just happened.
  [[noreturn]] void fail(const std::string& doing);

  std::filesystem::path final_path_;
  std::filesystem::path temporary_path_;
  std::vector<ChannelSpec> channels_;
  std::vector<std::size_t> offsets_;  // first column of each channel in a row
  WriterOptions options_;
  std::size_t row_size_ = 0;
  std::size_t group_chunks_ = 1;      // chunks written, then flushed together
  std::size_t buffer_rows_ = 0;       // chunk_rows × (direct: 1, else group_chunks_)
  std::size_t extent_rows_ = 0;       // the datasets' extent (direct writes)
  std::unique_ptr<double[]> buffer_;  // buffer_rows_ × row_size, row-major, not initialised
  std::unique_ptr<double[]> gather_;  // one channel's columns of the buffered rows, contiguous
  std::size_t buffered_ = 0;
  std::size_t rows_written_ = 0;
  std::atomic<bool> closed_{false};  // set by the writing thread too, when a write fails
  bool created_ = false;             // the temporary file exists and is this writer's
  bool direct_chunks_ = false;       // uncompressed: whole chunks written with H5Dwrite_chunk
  // Every dataset flushed since it last changed (true after a flush() that wrote rows).
  bool datasets_flushed_ = false;
  std::unique_ptr<Hdf5> hdf5_;
  std::unique_ptr<Background> background_;
};

// A dataset's shape ({} for a scalar) and whether it holds numbers (float or integer), known
// without reading its values.
struct DatasetLayout {
  std::vector<std::size_t> shape;
  bool numeric = false;
};

// A dataset read back: values in row-major order and the dataset's shape ({} for a scalar).
struct DatasetData {
  std::vector<double> values;
  std::vector<std::size_t> shape;
  std::string units;        // the `units` attribute, empty if absent
  std::string description;  // the `description` attribute, empty if absent
};

// A trace file opened for reading: the one reader of the HDF5 files TraceWriter writes (what
// aic-compare reads goes through it too: aic::compare::read_trace checks the aic-trace format
// on top). Every failure is an IoError whose message starts with the file's name, e.g.
// "run.h5: not an HDF5 file", "run.h5: dataset /a is not numeric".
class TraceFile {
 public:
  // Throws IoError when the file is missing, a folder, unreadable or not HDF5, or a root
  // attribute cannot be read.
  explicit TraceFile(const std::filesystem::path& path);
  TraceFile(TraceFile&&) noexcept;
  TraceFile& operator=(TraceFile&&) noexcept;
  ~TraceFile();

  const std::filesystem::path& path() const noexcept { return path_; }
  // Root attributes: strings (trailing NULs of fixed-length strings removed) and scalar
  // integers. A root attribute of another type is in neither, but has_attribute() is true.
  const std::map<std::string, std::string>& string_attributes() const noexcept { return strings_; }
  const std::map<std::string, std::int64_t>& integer_attributes() const noexcept {
    return integers_;
  }
  // A string root attribute; throws IoError if it is absent.
  std::string attribute(const std::string& name) const;
  bool has_attribute(const std::string& name) const;

  bool has_dataset(const std::string& path) const;
  // Absolute paths of the datasets in the file, sorted: the traces, /time and /summary/*. The
  // dimension scales other than /time (column labels, the links of /time in each group) are
  // left out, as aic-compare leaves them out.
  std::vector<std::string> datasets() const;
  DatasetLayout layout(const std::string& path) const;
  // Any numeric dataset as float64, with its shape and units/description attributes (string
  // attributes; empty when absent or of another type). Throws IoError for a dataset that is
  // absent or not numeric, or that declares more values than the file stores (more than 1032
  // bytes of values per stored byte, deflate's limit: unwritten chunks of a damaged file).
  DatasetData read(const std::string& path) const;

 private:
  struct Hdf5;
  std::filesystem::path path_;
  std::map<std::string, std::string> strings_;
  std::map<std::string, std::int64_t> integers_;
  std::unique_ptr<Hdf5> hdf5_;
};

TraceFile open_trace(const std::filesystem::path& path);

}  // namespace aic::io
