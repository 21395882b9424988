// The temporary-file protocol of every file aic writes whole (traces, aic-batch's log.txt and
// result.json): the file is written under a temporary name next to it and renamed over it when
// complete, so that a reader sees the old file or the new one, never a part. The temporary name
// is `<final>.tmp-<pid>.<tid>@<host>` (the OS thread id, gettid(); the host name with '/' and '@'
// replaced by '_', "localhost" if empty): no two threads of any process on any host sharing a
// folder share one. aic's Python tools (scripts/aic_tools) recognise the same names.
#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

namespace aic::io {

// The folder that holds `file`: its parent, "." for a bare name.
std::filesystem::path folder_of(const std::filesystem::path& file);

// The temporary file this thread writes `final_path` through: `<final>.tmp-<pid>.<tid>@<host>`.
std::filesystem::path temporary_path_for(const std::filesystem::path& final_path);

// Removes the temporary files of `final_path` left by writers that no longer run (killed with
// SIGKILL, or the machine stopped): `<final>.tmp-<pid>.<tid>@<host>` of this host whose process
// does not exist (kill(pid, 0) fails with ESRCH) or is a zombie, and the older forms
// `<final>.tmp-<pid>@<host>`, `<final>.tmp-<pid>.<tid>` and `<final>.tmp-<pid>` likewise (the
// last two name no host: taken as this host's). A live process's file, this process's, another
// host's, or anything that is not a regular file is never touched. Returns the files removed.
std::vector<std::filesystem::path> remove_abandoned_temporaries(
    const std::filesystem::path& final_path);

// Writes `text` to `path` by the protocol: removes the abandoned temporaries of `path`, writes
// temporary_path_for(path) and renames it to `path`. Returns 0, or the operating system's error
// number (the temporary file removed; `path` keeps its previous content).
int write_atomically(const std::filesystem::path& path, std::string_view text);

}  // namespace aic::io
