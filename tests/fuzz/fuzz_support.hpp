#pragma once
// Shared by the fuzz targets: a scratch file of this process for the entry points that read
// files, and the shipped scenario texts.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace aic::io {
struct Scenario;
}

namespace aic::fuzz {

// A loaded scenario survives its own round trip (to_yaml, then loading that, gives the same
// scenario), which --print-config and aic-batch --resolve rely on; aborts with the text if not.
void expect_round_trip(const io::Scenario& scenario);

// A file in the temporary folder named after this process, holding `data` (rewritten at every
// call). Removed at exit.
const std::filesystem::path& scratch_file(const std::uint8_t* data, std::size_t size,
                                          const std::string& suffix);

// The text of a file of the source tree (path relative to its root); aborts when unreadable, since
// a fuzz target without its base input would test nothing.
std::string source_file(const std::string& relative);

}  // namespace aic::fuzz
