// The generic serial arm allocates nothing after construction: the global allocation functions of
// this test binary count calls, and every run-time function (what a closed-loop step and the
// plant evaluate, and the inverse kinematics) must not add to the count.
#include <gtest/gtest.h>

#include "../core/allocation_counter.hpp"
#include "aic/chain/serial_arm.hpp"
#include "chains.hpp"

namespace {

using namespace aic;

template <int N>
void expect_no_allocation(const chain::Chain& c, const Eigen::Vector3d& gravity) {
  using Arm = chain::SerialArm<N>;
  const Arm arm(c, gravity);  // the derivation allocates; nothing after it does
  const auto thd = arm.dynamic_parameters(c);
  const auto thk = arm.kinematic_parameters(c);
  using V = typename Arm::JointVector;
  double sum = 0.0;
  const long before = aic_test::allocations();
  for (int s = 0; s < 1000; ++s) {
    const V q = V::Constant(0.001 * s + 0.2), qd = V::Constant(0.3 - 0.001 * s),
            qdd = V::Constant(-0.7);
    const auto k = arm.configure(q);
    const auto x = arm.forward_kinematics(k, thk);
    sum += x.sum() + arm.jacobian(k, thk).sum() +
           arm.jacobian_derivative_times_velocity(k, qd, thk).sum() +
           arm.kinematic_regressor(k, qd).sum() + arm.contact_regressor(k, x).sum() +
           arm.inertia(k, thd).sum() + arm.coriolis_times_velocity(k, qd, thd).sum() +
           arm.gravity(k, thd).sum() + arm.dynamic_regressor(k, qd, qdd).sum();
    if (s % 100 == 0) {
      const auto ik = arm.inverse_kinematics(x, thk, model::Elbow::kPositive);
      sum += ik ? ik->sum() : 0.0;
    }
  }
  EXPECT_EQ(aic_test::allocations() - before, 0);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(NoAllocation, PaperArmRunTimeFunctionsDoNotAllocate) {
  expect_no_allocation<2>(chain::testing::paper_chain(chain::testing::paper_physical()),
                          {0.0, -9.81, 0.0});
}

TEST(NoAllocation, SpatialChainRunTimeFunctionsDoNotAllocate) {
  expect_no_allocation<3>(chain::testing::puma_like_chain(), {0.0, 0.0, -9.81});
  expect_no_allocation<3>(chain::testing::random_chain(9, 3, 3), {0.4, -9.6, 1.3});
}

}  // namespace
