#include "aic/io/temporary_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <fstream>
#include <iterator>
#include <string>
#include <system_error>

namespace aic::io {
namespace {

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0 || name[0] == '\0') return "localhost";
  std::string host(name);
  for (char& c : host)
    if (c == '/' || c == '@') c = '_';
  return host;
}

bool all_digits(const std::string& text) {
  return !text.empty() && text.size() <= 9 &&
         std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// `pid.tid@host`, `pid@host`, `pid.tid` or `pid` after ".tmp-": the pid, if the file is this
// host's (a form without a host is taken as this host's).
bool parse_temporary_suffix(const std::string& suffix, const std::string& host, long& pid) {
  const std::size_t at = suffix.find('@');
  if (at != std::string::npos && suffix.substr(at + 1) != host) return false;
  std::string digits = suffix.substr(0, at);
  if (const std::size_t dot = digits.find('.'); dot != std::string::npos) {
    if (!all_digits(digits.substr(dot + 1))) return false;
    digits.resize(dot);
  }
  if (!all_digits(digits)) return false;
  pid = std::stol(digits);
  return pid > 0;
}

// True when no process `pid` runs: it does not exist (kill(pid, 0) fails with ESRCH; EPERM means
// another user's live process), or it is a zombie that has exited and waits to be reaped.
bool process_ended(long pid) {
  if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) return true;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const std::size_t end_of_name = text.rfind(')');
  return end_of_name != std::string::npos && text.compare(end_of_name, 4, ") Z ") == 0;
}

}  // namespace

std::filesystem::path folder_of(const std::filesystem::path& file) {
  std::filesystem::path parent = file.parent_path();
  return parent.empty() ? std::filesystem::path(".") : parent;
}

std::filesystem::path temporary_path_for(const std::filesystem::path& final_path) {
  std::filesystem::path temporary = final_path;
  // Appended piece by piece: GCC 12 finds a false overlap (-Wrestrict) in the one expression.
  std::string suffix = ".tmp-" + std::to_string(::getpid());
  suffix += '.';
  suffix += std::to_string(::gettid());
  suffix += '@';
  suffix += host_name();
  temporary += suffix;
  return temporary;
}

std::vector<std::filesystem::path> remove_abandoned_temporaries(
    const std::filesystem::path& final_path) {
  std::vector<std::filesystem::path> removed;
  const std::string prefix = final_path.filename().string() + ".tmp-";
  const std::string host = host_name();
  std::error_code ec;
  std::filesystem::directory_iterator it(folder_of(final_path), ec);
  for (; !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    long pid = 0;
    if (!parse_temporary_suffix(name.substr(prefix.size()), host, pid)) continue;
    std::error_code status_ec;
    if (!std::filesystem::is_regular_file(it->symlink_status(status_ec))) continue;
    // Only a process that no longer runs is known not to write it any more.
    if (pid == ::getpid() || !process_ended(pid)) continue;
    std::error_code remove_ec;
    if (std::filesystem::remove(it->path(), remove_ec)) removed.push_back(it->path());
  }
  return removed;
}

int write_atomically(const std::filesystem::path& path, std::string_view text) {
  remove_abandoned_temporaries(path);
  const std::filesystem::path temporary = temporary_path_for(path);
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  int error = fd < 0 ? errno : 0;
  for (std::size_t written = 0; error == 0 && written < text.size();) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno != EINTR) error = errno;
    if (n > 0) written += static_cast<std::size_t>(n);
  }
  if (fd >= 0 && ::close(fd) != 0 && error == 0) error = errno;
  if (error == 0 && ::rename(temporary.c_str(), path.c_str()) != 0) error = errno;
  if (error != 0 && fd >= 0) {
    std::error_code ec;
    std::filesystem::remove(temporary, ec);
  }
  return error;
}

}  // namespace aic::io
