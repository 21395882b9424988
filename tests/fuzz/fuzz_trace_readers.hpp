#pragma once
// The trace readers as the fuzz targets drive them: aic-compare's read_trace, then the
// comparison of the trace with itself; io's TraceFile (its attributes and every dataset). Each
// file is read or rejected with the reader's own error (compare::Error, io::IoError); anything
// else escaping (an HDF5 exception, std::bad_alloc, a crash) is a finding.
#include <filesystem>

#include "aic/compare/compare.hpp"
#include "aic/compare/error.hpp"
#include "aic/compare/tolerance.hpp"
#include "aic/compare/trace.hpp"
#include "aic/io/trace.hpp"

namespace aic::fuzz {

inline void read_with_both_readers(const std::filesystem::path& file) {
  try {
    const compare::TraceFile trace = compare::read_trace(file.string());
    const compare::Report report = compare::compare(trace, trace, compare::ToleranceSet{});
    (void)report.failed_datasets();
  } catch (const compare::Error&) {
  }
  try {
    const io::TraceFile trace(file);
    for (const auto& path : trace.datasets()) (void)trace.read(path);
  } catch (const io::IoError&) {
  }
}

}  // namespace aic::fuzz
