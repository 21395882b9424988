// The lanes' run loop for AVX2 (compiled with -mavx2): 4 points a core (lockstep_kernels.hpp).
#define AIC_LANES_TARGET 2
#include "lockstep_kernels.hpp"

namespace aic::runner::detail {

AIC_DEFINE_LOCKSTEP_KERNEL(lockstep_avx2, AIC_WIDE_LANES(4), 2)

}  // namespace aic::runner::detail
