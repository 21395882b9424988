// The whole-process yardstick: the hand-written Test 1 loop of yardstick_test1.hpp for Test 1's
// duration (20 s, 200 000 RK4 steps of 1e-4 s), no trace, printing the final state. A whole
// `aic-sim configs/paper/test1_unconstrained.yaml` process is timed beside it (README, "Speed"):
//   build/bench/core/yardstick_test1_process [DURATION]
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "yardstick_test1.hpp"

int main(int argc, char** argv) {
  using namespace aic::bench::yardstick;
  const double duration = argc > 1 ? std::atof(argv[1]) : 20.0;
  const double h = 1e-4;
  const long steps = static_cast<long>(std::ceil(duration / h - 1e-9));
  const Test1 test;
  // q(0): x(0) = [0.45, -0.45] m with the negative elbow, the scenario's inverse kinematics.
  const double l1 = test.l1, l2 = test.l2, u = 0.45, v = 0.45;
  const double c2 = (u * u + v * v - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  const double s2 = -std::sqrt(1.0 - c2 * c2);
  const double q2 = std::atan2(s2, c2);
  const double q1 = std::atan2(u, v) - std::atan2(l2 * s2, l1 + l2 * c2);
  State s = test.initial_state(q1, q2);
  Rk4 rk4;
  for (long k = 0; k < steps; ++k) rk4.step(test, static_cast<double>(k) * h, s, h);
  std::printf("t = %.6g s after %ld steps: q = [%.17g, %.17g], theta_k_hat = [%.17g, %.17g]\n",
              static_cast<double>(steps) * h, steps, s[0], s[1], s[4], s[5]);
  return std::isfinite(s[0]) ? 0 : 1;
}
