// TraceWriter's writing thread (WriterOptions::background): the caller fills one buffer of rows
// while the thread writes the other.
#include <fcntl.h>
#include <hdf5.h>

#include <system_error>
#include <utility>

#include "hdf5_util.hpp"
#include "trace_writer_internal.hpp"

namespace aic::io {

void TraceWriter::start_background() {
  background_ = std::make_unique<Background>();
  background_->rows = std::make_unique_for_overwrite<double[]>(buffer_rows_ * row_size_);
  try {
    background_->thread = std::thread([this] { write_in_background(); });
  } catch (const std::system_error&) {
    background_.reset();  // no thread to be had: the rows are written here
  }
}

void TraceWriter::hand_off() {
  Background& bg = *background_;
  const std::unique_lock<std::mutex> lock = background_idle();
  std::swap(buffer_, bg.rows);
  bg.count = buffered_;
  bg.first = rows_written_;
  bg.pending = true;
  rows_written_ += buffered_;
  buffered_ = 0;
  bg.work.notify_one();
}

void TraceWriter::write_in_background() {
  Background& bg = *background_;
  std::unique_lock<std::mutex> lock(bg.mutex);
  for (;;) {
    bg.work.wait(lock, [&bg] { return bg.pending || bg.stop; });
    if (!bg.pending) return;
    lock.unlock();
    std::exception_ptr error;
    try {
      write_rows(bg.rows.get(), bg.count, bg.first, false);
      start_writeback();
    } catch (...) {
      error = std::current_exception();  // fail() has discarded the file
    }
    lock.lock();
    bg.error = error;
    bg.pending = false;
    bg.idle.notify_all();
    if (error) return;
  }
}

// Asks the kernel to start writing the file's pages to the disk, without waiting. Replacing a
// file by renaming another over it makes ext4 write the new file's pages out first (its
// auto_da_alloc), and the rename waits for that; begun on the writing thread as the rows come, it
// is mostly done by then. A hint: a failure is met by the writes and the close.
void TraceWriter::start_writeback() {
  const hdf5::Guard hdf5_lock;
  void* handle = nullptr;
  if (H5Fget_vfd_handle(hdf5_->file, H5P_DEFAULT, &handle) >= 0 && handle != nullptr) {
    ::sync_file_range(*static_cast<int*>(handle), 0, 0, SYNC_FILE_RANGE_WRITE);
  } else {
    H5Eclear2(H5E_DEFAULT);
  }
}

std::unique_lock<std::mutex> TraceWriter::background_idle() {
  Background& bg = *background_;
  std::unique_lock<std::mutex> lock(bg.mutex);
  bg.idle.wait(lock, [&bg] { return !bg.pending; });
  if (bg.error) {
    const std::exception_ptr error = bg.error;
    lock.unlock();
    std::rethrow_exception(error);
  }
  return lock;
}

void TraceWriter::drain() {
  if (background_) background_idle();
}

void TraceWriter::stop_background() noexcept {
  if (!background_ || !background_->thread.joinable()) return;
  {
    const std::lock_guard<std::mutex> lock(background_->mutex);
    background_->stop = true;  // after what it was given
  }
  background_->work.notify_one();
  background_->thread.join();
}

}  // namespace aic::io
