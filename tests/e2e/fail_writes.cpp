// A fault injector for the end-to-end tests, preloaded into aic-sim or aic-batch (LD_PRELOAD):
// pwrite() or write() to a file whose path contains $AIC_FAIL_WRITES_PATH fails with
// $AIC_FAIL_WRITES_ERRNO (default EIO) once $AIC_FAIL_WRITES_AFTER bytes have been written to such
// files, or from its $AIC_FAIL_WRITES_AFTER_CALLS-th call on (0-based); $AIC_FAIL_WRITES_COUNT_FILE
// receives the number of such calls at exit. It stands in for a disk that starts failing: an I/O
// error cannot be had from a real device without special hardware.
#include <dlfcn.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

using PwriteFn = ssize_t (*)(int, const void*, size_t, off_t);
using WriteFn = ssize_t (*)(int, const void*, size_t);

std::atomic<long long> g_written{0};
std::atomic<long long> g_calls{0};

long long env_number(const char* name, long long otherwise) {
  const char* text = std::getenv(name);
  return text != nullptr && *text != '\0' ? std::atoll(text) : otherwise;
}

__attribute__((destructor)) void report_calls() {
  const char* path = std::getenv("AIC_FAIL_WRITES_COUNT_FILE");
  if (path == nullptr) return;
  if (std::FILE* out = std::fopen(path, "w")) {
    std::fprintf(out, "%lld\n", g_calls.load());
    std::fclose(out);
  }
}

bool matches(int fd, const char* needle) {
  char link[64];
  char target[4096];
  std::snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = ::readlink(link, target, sizeof target - 1);
  if (n <= 0) return false;
  target[n] = '\0';
  return std::strstr(target, needle) != nullptr;
}

// True when this write to `fd` is to fail (errno set); counts it otherwise.
bool fails(int fd, size_t count) {
  const char* needle = std::getenv("AIC_FAIL_WRITES_PATH");
  if (needle == nullptr || *needle == '\0' || !matches(fd, needle)) return false;
  const long long limit = env_number("AIC_FAIL_WRITES_AFTER", -1);
  const long long calls = env_number("AIC_FAIL_WRITES_AFTER_CALLS", -1);
  const long long call = g_calls++;
  if ((limit >= 0 && g_written.load() + static_cast<long long>(count) > limit) ||
      (calls >= 0 && call >= calls)) {
    const char* code = std::getenv("AIC_FAIL_WRITES_ERRNO");
    errno = code != nullptr ? std::atoi(code) : EIO;
    return true;
  }
  g_written += static_cast<long long>(count);
  return false;
}

}  // namespace

extern "C" ssize_t pwrite(int fd, const void* buf, size_t count, off_t offset) {
  static const PwriteFn real = reinterpret_cast<PwriteFn>(::dlsym(RTLD_NEXT, "pwrite"));
  return fails(fd, count) ? -1 : real(fd, buf, count, offset);
}

extern "C" ssize_t pwrite64(int fd, const void* buf, size_t count, off_t offset) {
  return pwrite(fd, buf, count, offset);
}

extern "C" ssize_t write(int fd, const void* buf, size_t count) {
  static const WriteFn real = reinterpret_cast<WriteFn>(::dlsym(RTLD_NEXT, "write"));
  return fails(fd, count) ? -1 : real(fd, buf, count);
}
