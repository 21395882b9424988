// Fuzz target: the trace readers on the raw bytes of a file. Not run by the test command: HDF5
// 1.10.8 itself (Debian 12) reads corrupt files out of bounds within seconds (the first finding,
// a memcpy-param-overlap in H5HG_read of a variable-length string attribute), which no reader
// built on it can prevent. fuzz_trace builds well-formed HDF5 files instead; this one is kept
// to run by hand (tests/fuzz/CMakeLists.txt).
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "fuzz_trace_readers.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  aic::io::silence_hdf5_errors();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  aic::fuzz::read_with_both_readers(aic::fuzz::scratch_file(data, size, ".h5"));
  return 0;
}
