// The parts of TraceWriter that its source files share (trace_writer.cpp: the HDF5 writing;
// trace_writer_thread.cpp: the writing thread; trace_dimension_scales.cpp: the dimension
// scales). The temporary-file protocol is aic/io/temporary_file.hpp.
#pragma once

#include <hdf5.h>

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "aic/io/trace.hpp"

namespace aic::io {

// The writer uses HDF5's C API: it decides when each object is closed, and closing never prints
// (the C++ API's destructors print to stderr when a close fails).
struct TraceWriter::Hdf5 {
  hid_t file = H5I_INVALID_HID;
  std::vector<hid_t> datasets;
  // A direct chunk write that failed: HDF5 had allocated its space in the file, so the file's
  // end of allocation (EOA) lies beyond the last byte its driver wrote (EOF), and no record of
  // the chunk is left to write it again at close, as a chunk of the cache is. The close would
  // then ask the driver to extend the file to the EOA, which the descriptor pointed at
  // /dev/null refuses (EINVAL): the file could not be released. discard() writes the chunk
  // again to /dev/null, which allocates and writes a new chunk at the end, bringing the EOF to
  // the EOA.
  hid_t unwritten_dataset = H5I_INVALID_HID;
  hsize_t unwritten_offset[2] = {0, 0};
  const double* unwritten_data = nullptr;
  std::size_t unwritten_bytes = 0;
};

// WriterOptions::background: the caller fills one buffer of rows while the thread writes the
// other. The thread is the only one to call HDF5 while it writes (the caller's other operations
// first drain it), and it writes in the order the rows came, so the file is the one the caller's
// thread would have written. A failure is kept and rethrown to the caller at its next operation.
struct TraceWriter::Background {
  std::thread thread;
  std::mutex mutex;
  std::condition_variable work;    // a buffer was given, or the thread is to end
  std::condition_variable idle;    // the given buffer is written
  std::unique_ptr<double[]> rows;  // the buffer given to the thread, else the free one
  std::size_t count = 0;           // its rows
  std::size_t first = 0;           // the trace's row of its first
  bool pending = false;            // given and not yet written
  bool stop = false;
  std::exception_ptr error;  // the failure of a write; nothing is written after it
};

// The dimension scales of /summary's vector entries (TraceWriter::write_summary;
// trace_dimension_scales.cpp): check_summary_axes throws IoError, naming `trace`, for axes that
// do not fit the entries, before anything is written; write_summary_scales writes them after
// the entries, false when an HDF5 call fails.
void check_summary_axes(const std::string& trace, const std::vector<SummaryEntry>& entries,
                        const std::vector<ColumnAxis>& axes);
bool write_summary_scales(hid_t file, const std::vector<ColumnAxis>& axes);

}  // namespace aic::io
