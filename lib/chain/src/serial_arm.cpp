#include "aic/chain/serial_arm.hpp"

namespace aic::chain {

template class SerialArm<2>;
template class SerialArm<3>;

}  // namespace aic::chain
