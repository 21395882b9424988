// The lanes' run loop for the x86-64 baseline (SSE2): 2 points a core (lockstep_kernels.hpp).
#define AIC_LANES_TARGET 1
#include "lockstep_kernels.hpp"

namespace aic::runner::detail {

AIC_DEFINE_LOCKSTEP_KERNEL(lockstep_sse2, 2, 1)

}  // namespace aic::runner::detail
