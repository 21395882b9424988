#pragma once
// The layout of Eigen's fixed-size objects that aic's libraries are compiled with: they turn off
// Eigen's explicit vectorization (EIGEN_DONT_VECTORIZE, for speed: lib/CMakeLists.txt) but keep
// the static alignment of a default x86-64 build, 16 bytes, so that a struct holding a fixed-size
// vector (a path's points, an environment's normal in an io::Scenario) has the same size and
// offsets in the libraries and in a user's code compiled without the definition. Code compiled
// with another alignment (-mavx gives 32) would read those structs at other offsets: it is refused
// here, at compile time.

#include <Eigen/Core>

static_assert(EIGEN_MAX_STATIC_ALIGN_BYTES == 16,
              "aic's libraries are compiled with Eigen's static alignment of 16 bytes; this code "
              "has another (compiled with -mavx or -march=native?): link aic::eigen_as_built, or "
              "define EIGEN_MAX_STATIC_ALIGN_BYTES=16 and EIGEN_MAX_ALIGN_BYTES=16 "
              "(docs/cpp-api.md, \"Eigen's vectorization\")");
