#pragma once
// The lanes' run loop of points in lockstep (simulation::lockstep_kernel), compiled once per
// instruction set in a translation unit of its own: lockstep_sse2.cpp (2 lanes, the x86-64
// baseline), lockstep_avx2.cpp (4 lanes, -mavx2) and lockstep_avx512.cpp (8 lanes,
// -mavx512f). Each defines AIC_LANES_TARGET before it includes this header, so that its lane
// types are its own (model/scalar.hpp), and instantiates only functions of those lane types:
// what a point does alone (messages, metrics, observers) is in the host, compiled with the rest
// of the library for the baseline (tests/core/lockstep_isolation_test.cmake checks the objects).
// The runner calls the one the processor has (lockstep.cpp).

#include <span>

#include "aic/model/planar2r.hpp"
#include "aic/model/planar2r_horizontal.hpp"
#include "aic/simulation/lockstep.hpp"

namespace aic::runner::detail {

template <class Arm>
using LockstepLoops = std::span<const simulation::ClosedLoop<Arm>* const>;
template <class Arm>
using LockstepStates = std::span<const typename simulation::ClosedLoop<Arm>::State>;

#define AIC_DECLARE_LOCKSTEP_KERNEL(name)                                                        \
  void name(LockstepLoops<model::Planar2R>, LockstepStates<model::Planar2R>,                     \
            const simulation::LockstepPlan&, simulation::LockstepHost<model::Planar2R>&);        \
  void name(LockstepLoops<model::Planar2RHorizontal>, LockstepStates<model::Planar2RHorizontal>, \
            const simulation::LockstepPlan&,                                                     \
            simulation::LockstepHost<model::Planar2RHorizontal>&);
AIC_DECLARE_LOCKSTEP_KERNEL(lockstep_sse2)
AIC_DECLARE_LOCKSTEP_KERNEL(lockstep_avx2)
AIC_DECLARE_LOCKSTEP_KERNEL(lockstep_avx512)
#undef AIC_DECLARE_LOCKSTEP_KERNEL

// clang refuses Eigen's 16-byte alignment of fixed-size storage for the 32- and 64-byte lane
// types; its only build here is the fuzz targets' (AIC_LANES_BASELINE_ONLY), where the wider
// kernels are built with the baseline's 2 lanes and never called (runner: lane_isa).
#ifdef AIC_LANES_BASELINE_ONLY
#define AIC_WIDE_LANES(W) 2
#else
#define AIC_WIDE_LANES(W) W
#endif

// The definitions of one instruction set's kernels, W lanes, target tag T.
#define AIC_DEFINE_LOCKSTEP_KERNEL(name, W, T)                                                \
  void name(LockstepLoops<model::Planar2R> loops, LockstepStates<model::Planar2R> initial,    \
            const simulation::LockstepPlan& plan,                                             \
            simulation::LockstepHost<model::Planar2R>& host) {                                \
    simulation::lockstep_kernel<W, T, model::Planar2R>(loops, initial, plan, host);           \
  }                                                                                           \
  void name(LockstepLoops<model::Planar2RHorizontal> loops,                                   \
            LockstepStates<model::Planar2RHorizontal> initial,                                \
            const simulation::LockstepPlan& plan,                                             \
            simulation::LockstepHost<model::Planar2RHorizontal>& host) {                      \
    simulation::lockstep_kernel<W, T, model::Planar2RHorizontal>(loops, initial, plan, host); \
  }

}  // namespace aic::runner::detail
