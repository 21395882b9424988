#pragma once
// Running the built aic-sim and reading what it wrote.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "aic/io/trace.hpp"

namespace e2e {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string out, err;
};

inline std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Removes the test folders at exit, unless AIC_KEEP_TEST_FILES is set (to look at them).
struct TempDirs {
  std::vector<fs::path> dirs;
  ~TempDirs() {
    if (std::getenv("AIC_KEEP_TEST_FILES") != nullptr) return;
    std::error_code ec;
    for (const auto& d : dirs) fs::remove_all(d, ec);
  }
};

// A fresh temporary folder for one test.
inline fs::path temp_dir(const std::string& name) {
  static TempDirs all;
  const fs::path d =
      fs::temp_directory_path() / ("aic-e2e-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  all.dirs.push_back(d);
  return d;
}

// `command` (already quoted) with `args`, its output in files of `dir`.
inline Result run_shell(std::string cmd, const std::vector<std::string>& args,
                        const fs::path& dir) {
  for (const auto& a : args) cmd += " " + quote(a);
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  cmd += " >" + quote(out.string()) + " 2>" + quote(err.string()) + " </dev/null";
  const int status = std::system(cmd.c_str());
  Result r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

inline Result run(const std::vector<std::string>& args, const fs::path& dir) {
  return run_shell(quote(AIC_SIM), args, dir);
}

inline std::string config(const std::string& relative) {
  return (fs::path(AIC_SOURCE_DIR) / relative).string();
}

// `program` with `args` under an address-space limit of `kib` KiB (`ulimit -v`), its output in
// files of `dir`.
inline Result run_with_memory_limit(const std::string& program,
                                    const std::vector<std::string>& args, const fs::path& dir,
                                    long kib) {
  return run_shell("ulimit -v " + std::to_string(kib) + " && exec " + quote(program), args, dir);
}

// A memory limit that a program starts under but that `big_scenario` does not fit in.
constexpr long kSmallMemoryKib = 80 * 1024;

// Test 1 with a 16 MB string added (an unknown key, found only once the file is parsed): reading
// it runs out of memory under kSmallMemoryKib.
inline fs::path big_scenario(const fs::path& dir) {
  const fs::path file = dir / "big.yaml";
  std::ofstream out(file);
  out << slurp(config("configs/paper/test1_unconstrained.yaml")) << "\nnote: \""
      << std::string(16u << 20, 'x') << "\"\n";
  return file;
}

// The sanitizers reserve terabytes of address space at start: no address-space limit can be set
// under them.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kMemoryLimitsWork = false;
#else
constexpr bool kMemoryLimitsWork = true;
#endif

// Files in `dir` other than the captured output.
inline std::vector<std::string> produced_files(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    const auto n = e.path().filename().string();
    if (n != "stdout.txt" && n != "stderr.txt") names.push_back(n);
  }
  return names;
}

inline double summary(const aic::io::TraceFile& f, const std::string& name, std::size_t i = 0) {
  return f.read("/summary/" + name).values.at(i);
}

// A small tmpfs mounted for one test: a real file system that fills up. Needs root.
class Tmpfs {
 public:
  Tmpfs(const fs::path& where, const std::string& options, unsigned long flags = 0)
      : where_(where) {
    fs::create_directories(where_);
    if (::geteuid() != 0) {
      why_not_ = "mounting a tmpfs needs root (CI runs as root)";
    } else if (::mount("tmpfs", where_.c_str(), "tmpfs", MS_NOSUID | MS_NODEV | flags,
                       options.c_str()) != 0) {
      why_not_ = std::string("mount -t tmpfs is not permitted here: ") + std::strerror(errno);
    }
  }
  ~Tmpfs() {
    if (why_not_.empty()) ::umount2(where_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return why_not_.empty(); }
  const std::string& why_not() const { return why_not_; }
  // With MS_RDONLY in `flags`, the files already there stay and none can be written.
  void remount(const std::string& options, unsigned long flags = 0) {
    ASSERT_EQ(::mount("tmpfs", where_.c_str(), "tmpfs", MS_REMOUNT | MS_NOSUID | MS_NODEV | flags,
                      options.c_str()),
              0)
        << std::strerror(errno);
  }

 private:
  fs::path where_;
  std::string why_not_;
};

}  // namespace e2e
