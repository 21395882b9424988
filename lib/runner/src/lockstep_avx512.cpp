// The lanes' run loop for AVX-512 (compiled with -mavx512f): 8 points a core
// (lockstep_kernels.hpp).
#define AIC_LANES_TARGET 3
#include "lockstep_kernels.hpp"

namespace aic::runner::detail {

AIC_DEFINE_LOCKSTEP_KERNEL(lockstep_avx512, AIC_WIDE_LANES(8), 3)

}  // namespace aic::runner::detail
