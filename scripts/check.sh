#!/usr/bin/env bash
# The test command: installs what is missing (Debian 12, as root), builds, runs every test, then
# builds again with AddressSanitizer and UndefinedBehaviorSanitizer and runs every C++ test and
# the golden comparisons once more, then builds with ThreadSanitizer and runs the tests that run
# threads, then builds the libFuzzer targets with clang and runs each for a bounded time.
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/setup.sh
jobs=$(nproc)

echo "== release build and tests"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"

echo "== ASan + UBSan build and tests"
# Every C++ test (GoogleTest: core, io, compare, e2e) and the golden comparisons run again
# instrumented. Left out: the Python tests of scripts/ (matplotlib, tables, Slurm: what they
# drive is aic-sim, aic-batch and aic-compare on the scenarios the e2e tests run), the Python
# module's tests (an instrumented module cannot load into the uninstrumented interpreter; what it
# runs is runner::run, which the e2e in-memory tests run instrumented), the packaging tests
# (install, .deb) and the format check, none of which runs new C++ paths.
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAIC_SANITIZE=ON -DAIC_BUILD_BENCHMARKS=OFF
cmake --build build-sanitize -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-sanitize --output-on-failure -j"$jobs" -LE '^(scripts|slurm|install|format|python)$'

echo "== ThreadSanitizer build and the tests that run threads"
# Only what runs threads: aic-batch's thread pool (every AicBatch test runs it at -j > 1 or
# stops it by a signal) and the trace writer's writing thread (the TraceWriter tests of both
# paths, and aic-sim, which writes on it when it may use more than one core: its CLI and
# output-fault tests). A race makes the instrumented program or test exit non-zero
# (halt_on_error).
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAIC_SANITIZE_THREAD=ON -DAIC_BUILD_BENCHMARKS=OFF
cmake --build build-tsan -j"$jobs" --target aic-sim aic-batch e2e_tests io_tests
TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 \
  ctest --test-dir build-tsan --output-on-failure -j"$jobs" \
  -R '^(AicBatch|TraceWriter|AicSimCli|OutputFaults)\.'

echo "== libFuzzer targets (clang, ASan + UBSan), each for a bounded time"
# The scenario loader, the --set overrides, aic-batch's points file and the trace readers
# (tests/fuzz): a clang build tree of their own, only the targets and the libraries they link.
# Each fuzz.* test runs its target for AIC_FUZZ_SECONDS (30 s) from the seeds and fails on a
# crash, leak, undefined behaviour, escaped exception or an input slower than 10 s; the input is
# written to build-fuzz/tests/fuzz/artifacts/.
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DAIC_BUILD_FUZZERS=ON -DAIC_BUILD_TESTS=OFF -DAIC_BUILD_BENCHMARKS=OFF
cmake --build build-fuzz -j"$jobs" --target fuzzers
ctest --test-dir build-fuzz --output-on-failure -L fuzz -j"$jobs"
