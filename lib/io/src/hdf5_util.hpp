// Small helpers over HDF5 shared by the trace writer (C API) and reader (C++ API).
#pragma once

#include <H5Cpp.h>

#include <cstdlib>
#include <mutex>
#include <string>

namespace aic::io::hdf5 {

// Held by every writer operation that calls HDF5: a program running points on several threads
// (aic-batch) then never interleaves two writers' HDF5 sequences (a call that fails and the
// reading of its error stack, the flag of a damaged file). Debian's HDF5 is built thread-safe
// and serializes each call behind its own global lock anyway, so this costs no parallelism;
// the simulation itself runs outside it. Recursive: a writer operation calls others.
inline std::recursive_mutex& process_lock() {
  static std::recursive_mutex lock;
  return lock;
}

// The library prints its error stack by default; aic reports errors through exceptions. For the
// whole process: what the programs call first (io::silence_hdf5_errors), never the library.
inline void silence_errors() {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  H5::Exception::dontPrint();
}

// The same while aic calls HDF5, on the calling thread (a thread-safe HDF5 keeps the setting per
// thread), and the setting restored after: a host process that shares the library (a Python
// interpreter with h5py beside the module aic) keeps its own. Nests: only the outermost one
// calls HDF5 (an inner one, met while an error is being read from the stack, must not, as HDF5's
// calls clear the stack). A host that set an error handler of HDF5's old (version 1) form keeps
// it in place.
class QuietErrors {
 public:
  QuietErrors() noexcept {
    if (depth()++ > 0) return;
    unsigned is_v2 = 0;
    saved_ = H5Eauto_is_v2(H5E_DEFAULT, &is_v2) >= 0 && is_v2 != 0 &&
             H5Eget_auto2(H5E_DEFAULT, &function_, &data_) >= 0;
    if (saved_) H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() {
    --depth();
    if (saved_) H5Eset_auto2(H5E_DEFAULT, function_, data_);
  }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  static int& depth() noexcept {
    thread_local int d = 0;
    return d;
  }
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
  bool saved_ = false;
};

// What every writer operation that calls HDF5 holds: the process lock, then quiet errors.
class Guard {
 public:
  Guard() = default;
  Guard(const Guard&) = delete;
  Guard& operator=(const Guard&) = delete;

 private:
  std::lock_guard<std::recursive_mutex> lock_{process_lock()};
  QuietErrors quiet_;
};

// Why the last HDF5 call failed, from the library's error stack (which is then cleared).
struct Failure {
  int error_number = 0;   // the errno the file driver reported, 0 if none
  std::string innermost;  // the innermost entry's description, e.g. "unable to extend dataset"
};

// The file driver (sec2) records the operating system's errno in its entry's text:
// "file write failed: time = ..., errno = 28, error message = 'No space left on device', ...".
inline herr_t collect_failure(unsigned, const H5E_error2_t* entry, void* data) {
  auto* failure = static_cast<Failure*>(data);
  if (entry->desc == nullptr) return 0;
  const std::string desc = entry->desc;
  if (failure->error_number == 0) {
    const std::size_t at = desc.find("errno = ");
    if (at != std::string::npos) failure->error_number = std::atoi(desc.c_str() + at + 8);
  }
  if (failure->innermost.empty()) {
    failure->innermost = desc.substr(0, desc.find_first_of(":\n"));
    if (entry->func_name != nullptr)
      failure->innermost = std::string(entry->func_name) + ": " + failure->innermost;
  }
  return 0;
}

inline Failure last_failure() {
  Failure failure;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, collect_failure, &failure);
  H5Eclear2(H5E_DEFAULT);
  return failure;
}

// The innermost entry of the library's error stack says why (e.g. "errno = 21, error message =
// 'Is a directory'"); the exception itself only names the failing call.
inline herr_t collect_error(unsigned, const H5E_error2_t* entry, void* data) {
  if (entry->desc != nullptr) *static_cast<std::string*>(data) = entry->desc;
  return 0;
}

inline std::string message(const H5::Exception& e) {
  std::string detail = e.getDetailMsg();
  std::string innermost;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &innermost);
  H5Eclear2(H5E_DEFAULT);
  if (!innermost.empty() && innermost != detail) detail += ": " + innermost;
  for (char& c : detail)
    if (c == '\n') c = ' ';  // one line
  return detail;
}

// Whether a link exists at the absolute path `path` of the file (or group) `location`: every
// parent must exist for a true answer.
inline bool link_exists(hid_t location, const std::string& path) {
  std::size_t slash = path.find('/', 1);
  while (true) {
    if (H5Lexists(location, path.substr(0, slash).c_str(), H5P_DEFAULT) <= 0) return false;
    if (slash == std::string::npos) return true;
    slash = path.find('/', slash + 1);
  }
}

}  // namespace aic::io::hdf5
