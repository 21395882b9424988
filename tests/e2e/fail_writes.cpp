// A fault injector for the end-to-end tests, preloaded into aic-sim (LD_PRELOAD): pwrite() to a
// file whose path contains $AIC_FAIL_WRITES_PATH fails with $AIC_FAIL_WRITES_ERRNO (default EIO)
// once $AIC_FAIL_WRITES_AFTER bytes have been written to such files. It stands in for a disk that
// starts failing: an I/O error cannot be had from a real device without special hardware.
#include <dlfcn.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {

using PwriteFn = ssize_t (*)(int, const void*, size_t, off_t);

std::atomic<long long> g_written{0};

bool matches(int fd, const char* needle) {
  char link[64];
  char target[4096];
  std::snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = ::readlink(link, target, sizeof target - 1);
  if (n <= 0) return false;
  target[n] = '\0';
  return std::strstr(target, needle) != nullptr;
}

}  // namespace

extern "C" ssize_t pwrite(int fd, const void* buf, size_t count, off_t offset) {
  static const PwriteFn real = reinterpret_cast<PwriteFn>(::dlsym(RTLD_NEXT, "pwrite"));
  const char* needle = std::getenv("AIC_FAIL_WRITES_PATH");
  if (needle != nullptr && *needle != '\0' && matches(fd, needle)) {
    const char* after = std::getenv("AIC_FAIL_WRITES_AFTER");
    const long long limit = after != nullptr ? std::atoll(after) : 0;
    if (g_written.load() + static_cast<long long>(count) > limit) {
      const char* code = std::getenv("AIC_FAIL_WRITES_ERRNO");
      errno = code != nullptr ? std::atoi(code) : EIO;
      return -1;
    }
    g_written += static_cast<long long>(count);
  }
  return real(fd, buf, count, offset);
}

extern "C" ssize_t pwrite64(int fd, const void* buf, size_t count, off_t offset) {
  return pwrite(fd, buf, count, offset);
}
