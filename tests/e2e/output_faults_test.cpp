// Faults of the machine rather than of the user, through the built aic-sim: a full disk, a
// file-size limit, the output folder removed during the run, a run killed with SIGKILL, two
// runs writing one path, and the output checks done before integrating.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <optional>

#include "e2e_support.hpp"

namespace {

using namespace e2e;

const std::string kTest1 = "configs/paper/test1_unconstrained.yaml";

// How the harness starts aic-sim: its file-size limit and what it does with SIGXFSZ.
struct Limits {
  std::optional<rlim_t> file_size;  // RLIMIT_FSIZE soft limit, bytes
  bool ignore_sigxfsz = true;       // as a harness that wants EFBIG rather than the signal
  std::vector<std::pair<std::string, std::string>> env = {};  // added to the environment
};

// A started aic-sim, stdout and stderr going to files of `dir`.
struct Process {
  pid_t pid = -1;
  fs::path dir;
  std::string tag;
};

Process start(const std::vector<std::string>& args, const fs::path& dir, const Limits& limits = {},
              const std::string& tag = "") {
  std::vector<std::string> argv = {AIC_SIM};
  argv.insert(argv.end(), args.begin(), args.end());
  const fs::path out = dir / ("stdout" + tag + ".txt"), err = dir / ("stderr" + tag + ".txt");
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int in_fd = ::open("/dev/null", O_RDONLY);
    const int out_fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err_fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in_fd < 0 || out_fd < 0 || err_fd < 0) ::_exit(126);
    ::dup2(in_fd, 0);
    ::dup2(out_fd, 1);
    ::dup2(err_fd, 2);
    std::signal(SIGXFSZ, limits.ignore_sigxfsz ? SIG_IGN : SIG_DFL);
    for (const auto& [name, value] : limits.env) ::setenv(name.c_str(), value.c_str(), 1);
    if (limits.file_size) {
      rlimit limit{};
      ::getrlimit(RLIMIT_FSIZE, &limit);
      limit.rlim_cur = *limits.file_size;
      ::setrlimit(RLIMIT_FSIZE, &limit);
    }
    std::vector<char*> raw;
    for (auto& a : argv) raw.push_back(a.data());
    raw.push_back(nullptr);
    ::execv(raw[0], raw.data());
    ::_exit(127);
  }
  return {pid, dir, tag};
}

struct Finished {
  int exit_code = -1;  // -1 when killed by a signal
  int signal = 0;
  std::string out, err;
};

// Waits for the process, killing it after `timeout_s` (a run that should have stopped early).
Finished finish(const Process& p, int timeout_s = 120) {
  int status = 0;
  bool ended = false;
  for (int i = 0; i < timeout_s * 50 && !ended; ++i) {
    ended = ::waitpid(p.pid, &status, WNOHANG) == p.pid;
    if (!ended) ::usleep(20000);
  }
  if (!ended) {
    ::kill(p.pid, SIGKILL);
    ::waitpid(p.pid, &status, 0);
    ADD_FAILURE() << "aic-sim still ran after " << timeout_s << " s";
  }
  Finished f;
  if (WIFEXITED(status)) f.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) f.signal = WTERMSIG(status);
  f.out = slurp(p.dir / ("stdout" + p.tag + ".txt"));
  f.err = slurp(p.dir / ("stderr" + p.tag + ".txt"));
  return f;
}

Finished run_sim(const std::vector<std::string>& args, const fs::path& dir,
                 const Limits& limits = {}, int timeout_s = 120) {
  return finish(start(args, dir, limits), timeout_s);
}

// Files of `dir` other than the captured output, sorted.
std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    const auto n = e.path().filename().string();
    if (n.rfind("stdout", 0) != 0 && n.rfind("stderr", 0) != 0) names.push_back(n);
  }
  std::sort(names.begin(), names.end());
  return names;
}

bool has_temporary(const fs::path& dir) {
  for (const auto& n : files_in(dir))
    if (n.find(".tmp-") != std::string::npos) return true;
  return false;
}

// A short completed trace at `path`, as a previous run would have left it; returns its bytes.
std::string previous_trace(const fs::path& path, const fs::path& work) {
  const auto r = run_sim({config(kTest1), "-o", path.string(), "-q", "--set",
                          "simulation.duration=0.05", "--set", "output.decimation=100"},
                         work);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return slurp(path);
}

void expect_intact(const fs::path& path, const std::string& bytes) {
  ASSERT_TRUE(fs::exists(path));
  EXPECT_TRUE(slurp(path) == bytes) << path << " changed";
  const aic::io::TraceFile f(path);
  EXPECT_EQ(f.attribute("status"), "completed");
}

// One line, "aic-sim: cannot write trace 'OUT': REASON (...)", and nothing from HDF5 itself.
void expect_one_line_write_error(const std::string& err, const fs::path& out,
                                 const std::string& reason) {
  const std::string prefix = "aic-sim: cannot write trace '" + out.string() + "': " + reason;
  EXPECT_EQ(err.substr(0, prefix.size()), prefix) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  for (const char* noise : {"HDF5", "H5", "DataSet", "#000"})
    EXPECT_EQ(err.find(noise), std::string::npos) << noise << " in: " << err;
}

// A 5 s Test 1 run writes about 1.3 MB.
std::vector<std::string> five_seconds(const fs::path& out) {
  return {config(kTest1), "-o", out.string(), "-q", "--set", "simulation.duration=5"};
}

TEST(OutputFaults, FileSizeLimitExitsOneNamingTheReasonAndLeavesThePreviousTraceAlone) {
  const auto dir = temp_dir("fsize");
  const auto out = dir / "out.h5";
  const std::string before = previous_trace(out, dir);
  const auto r = run_sim(five_seconds(out), dir, {256 * 1024, true});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  expect_one_line_write_error(r.err, out, "file too large (");
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"out.h5"});
  expect_intact(out, before);
}

TEST(OutputFaults, FileSizeLimitWithSigxfszAtItsDefaultIsTheSameCleanError) {
  // aic-sim ignores SIGXFSZ itself: under `ulimit -f` it is not killed with a core dump. The
  // whole Test 1 (a 5.1 MB trace) meets the limit of 3 MB late in the run, when HDF5 holds many
  // chunks (what it must not leak, as the sanitizer build checks).
  const auto dir = temp_dir("fsize_signal");
  const auto out = dir / "out.h5";
  const auto r = run_sim({config(kTest1), "-o", out.string(), "-q"}, dir, {3u << 20, false});
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  expect_one_line_write_error(r.err, out, "file too large (");
  EXPECT_TRUE(files_in(dir).empty());
}

// aic-sim with fail_writes.cpp preloaded: writes to the temporary file of `out` fail with EIO
// once `after` bytes have been written to it (or, with `setting` AIC_FAIL_WRITES_AFTER_CALLS,
// from its after-th write on); `count_file` receives the number of writes.
Limits failing_disk(const fs::path& out, std::uintmax_t after,
                    const std::string& setting = "AIC_FAIL_WRITES_AFTER",
                    const fs::path& count_file = {}) {
  std::string asan = std::getenv("ASAN_OPTIONS") ? std::getenv("ASAN_OPTIONS") : "";
  asan += std::string(asan.empty() ? "" : ":") + "verify_asan_link_order=0";
  return {std::nullopt,
          true,
          {{"LD_PRELOAD", AIC_FAIL_WRITES},
           {"ASAN_OPTIONS", asan},
           {"AIC_FAIL_WRITES_PATH", out.filename().string() + ".tmp-"},
           {setting, std::to_string(after)},
           {"AIC_FAIL_WRITES_COUNT_FILE", count_file.string()}}};
}

TEST(OutputFaults, IoErrorExitsOneNamingTheReasonAndLeavesThePreviousTraceAlone) {
  // A disk that fails after the first 64 kB of the new trace.
  const auto dir = temp_dir("eio");
  const auto out = dir / "out.h5";
  const std::string before = previous_trace(out, dir);
  const auto r = run_sim(five_seconds(out), dir, failing_disk(out, 65536));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  expect_one_line_write_error(r.err, out, "input/output error (");
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"out.h5"});
  expect_intact(out, before);
}

TEST(OutputFaults, IoErrorInTheLastMetadataWriteOfTheCloseIsTheSameCleanError) {
  // Every dataset is written, then the file's own metadata fails: HDF5 cannot release such a
  // file, and aic-sim must still end with its one line, no crash.
  const auto dir = temp_dir("eio_close");
  const auto out = dir / "out.h5";
  const auto count = dir / "writes.txt";  // how many writes a complete trace takes
  const auto clean = run_sim(five_seconds(out), dir,
                             failing_disk(out, 1u << 30, "AIC_FAIL_WRITES_AFTER_CALLS", count));
  ASSERT_EQ(clean.exit_code, 0) << clean.err;
  fs::remove(out);
  const std::uintmax_t writes = std::stoull(slurp(count));
  ASSERT_GT(writes, 1u);
  // Only the very last write fails: the file's own metadata, written by H5Fclose.
  const auto r =
      run_sim(five_seconds(out), dir, failing_disk(out, writes - 1, "AIC_FAIL_WRITES_AFTER_CALLS"));
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  expect_one_line_write_error(r.err, out, "input/output error (writing the file's metadata)");
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"writes.txt"});
}

TEST(OutputFaults, FullDiskExitsOneNamingTheReasonAndLeavesThePreviousTraceAlone) {
  const auto dir = temp_dir("full_disk");
  const auto disk = dir / "disk";
  Tmpfs tmpfs(disk, "size=1m,mode=0755");
  if (!tmpfs.mounted()) GTEST_SKIP() << tmpfs.why_not();
  const auto out = disk / "out.h5";
  const std::string before = previous_trace(out, dir);
  const auto r = run_sim(five_seconds(out), dir);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  expect_one_line_write_error(r.err, out, "no space left on device (");
  EXPECT_EQ(files_in(disk), std::vector<std::string>{"out.h5"});
  expect_intact(out, before);

  // Without a previous trace nothing at all is left; with space again the same run completes.
  fs::remove(out);
  const auto again = run_sim(five_seconds(out), dir);
  EXPECT_EQ(again.exit_code, 1) << again.err;
  expect_one_line_write_error(again.err, out, "no space left on device (");
  EXPECT_TRUE(files_in(disk).empty());
  tmpfs.remount("size=4m");
  const auto freed = run_sim(five_seconds(out), dir);
  EXPECT_EQ(freed.exit_code, 0) << freed.err;
  EXPECT_EQ(aic::io::TraceFile(out).attribute("status"), "completed");
  EXPECT_EQ(files_in(disk), std::vector<std::string>{"out.h5"});
}

TEST(OutputFaults, ReadOnlyOutputFolderExitsTwoBeforeIntegratingAndCreatesNothing) {
  const auto dir = temp_dir("read_only");
  const auto folder = dir / "ro";
  std::optional<Tmpfs> tmpfs;
  if (::geteuid() == 0) {
    tmpfs.emplace(folder, "size=64k", MS_RDONLY);  // permissions do not bind root
    if (!tmpfs->mounted()) GTEST_SKIP() << tmpfs->why_not();
  } else {
    fs::create_directories(folder);
    fs::permissions(folder, fs::perms::owner_read | fs::perms::owner_exec);
  }
  const auto out = folder / "out.h5";
  // A run that would take hours if it integrated: the check comes first.
  const auto r = run_sim({config(kTest1), "-o", out.string(), "--set", "simulation.duration=1e5"},
                         dir, {}, 60);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  const std::string expected =
      "aic-sim: cannot write trace '" + out.string() + "': folder '" + folder.string() +
      "' is not writable: " + (::geteuid() == 0 ? "read-only file system" : "permission denied") +
      "\n";
  EXPECT_EQ(r.err, expected);
  EXPECT_TRUE(fs::is_empty(folder));
  if (::geteuid() != 0) fs::permissions(folder, fs::perms::owner_all);
}

TEST(OutputFaults, OutputPathThatIsAFolderExitsTwoBeforeIntegratingAndCreatesNothing) {
  const auto dir = temp_dir("output_folder");
  const auto out = dir / "out.h5";
  fs::create_directory(out);
  const auto r = run_sim({config(kTest1), "-o", out.string(), "--set", "simulation.duration=1e5"},
                         dir, {}, 60);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err, "aic-sim: cannot write trace '" + out.string() + "': it is a folder\n");
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"out.h5"});
  EXPECT_TRUE(fs::is_empty(out));
}

// Waits until a temporary file of the run exists in `dir`, i.e. the run is integrating.
bool wait_for_temporary(const fs::path& dir) {
  for (int i = 0; i < 1500; ++i) {
    if (has_temporary(dir)) return true;
    ::usleep(20000);
  }
  return false;
}

TEST(OutputFaults, FolderRemovedDuringTheRunExitsOneNamingTheReason) {
  const auto dir = temp_dir("folder_removed");
  const auto folder = dir / "gone";
  fs::create_directories(folder);
  const auto out = folder / "out.h5";
  const Process p = start({config(kTest1), "-o", out.string(), "-q", "--set",
                           "simulation.duration=1e5", "--set", "output.decimation=1000"},
                          dir);
  ASSERT_TRUE(wait_for_temporary(folder));
  fs::remove_all(folder);
  ASSERT_EQ(::kill(p.pid, SIGINT), 0);  // the run stops, closes its trace and renames it
  const auto r = finish(p);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  expect_one_line_write_error(r.err, out,
                              "no such file or directory (the folder '" + folder.string() +
                                  "' was removed during the run)");
  EXPECT_FALSE(fs::exists(folder));
}

TEST(OutputFaults, KilledRunLeavesThePreviousTraceAndTheNextRunRemovesItsTemporaryFile) {
  const auto dir = temp_dir("killed");
  const auto out = dir / "out.h5";
  const std::string before = previous_trace(out, dir);
  const Process p =
      start({config(kTest1), "-o", out.string(), "-q", "--set", "simulation.duration=1e5"}, dir);
  ASSERT_TRUE(wait_for_temporary(dir));
  ASSERT_EQ(::kill(p.pid, SIGKILL), 0);
  const auto killed = finish(p);
  EXPECT_EQ(killed.signal, SIGKILL);
  ASSERT_EQ(files_in(dir).size(), 2u);  // out.h5 and the dead run's temporary file
  EXPECT_TRUE(has_temporary(dir));
  expect_intact(out, before);

  // The temporary file of a process that still runs (this test) is not touched.
  const fs::path live = aic::io::temporary_path_for(out);
  std::ofstream(live) << "a live writer's file";
  const auto next = run_sim({config(kTest1), "-o", out.string(), "-q", "--set",
                             "simulation.duration=0.1", "--set", "output.decimation=100"},
                            dir);
  EXPECT_EQ(next.exit_code, 0) << next.err;
  EXPECT_EQ(next.err, "");
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"out.h5", live.filename().string()}));
  EXPECT_EQ(slurp(live), "a live writer's file");
  const aic::io::TraceFile f(out);
  EXPECT_EQ(f.attribute("status"), "completed");
  EXPECT_DOUBLE_EQ(summary(f, "final_time"), 0.1);
}

TEST(OutputFaults, TwoRunsWritingOnePathAtOnceBothCompleteAndLeaveOneCompleteTrace) {
  const auto dir = temp_dir("concurrent");
  const auto out = dir / "out.h5";
  const std::vector<std::string> args = {
      config(kTest1),          "-o",    out.string(),          "-q", "--set",
      "simulation.duration=1", "--set", "output.decimation=10"};
  const Process a = start(args, dir, {}, "a");
  const Process b = start(args, dir, {}, "b");
  const auto ra = finish(a), rb = finish(b);
  EXPECT_EQ(ra.exit_code, 0) << ra.err;
  EXPECT_EQ(rb.exit_code, 0) << rb.err;
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"out.h5"});
  const aic::io::TraceFile f(out);
  EXPECT_EQ(f.attribute("status"), "completed");
  EXPECT_EQ(f.read("/time").shape.at(0), 1001u);  // 10 000 steps, every 10th and the first
  EXPECT_DOUBLE_EQ(summary(f, "final_time"), 1.0);
}

}  // namespace
