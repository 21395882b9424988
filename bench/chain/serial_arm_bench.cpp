// The generic serial arm against the closed-form planar2r: one evaluation of each function a
// closed-loop step needs, and all of them together at one state (what one derivative evaluation
// of the closed loop asks of the arm model: the plant's M, C q̇, g and the controller's
// regressors and kinematics), for the paper's arm as a Chain, planar2r, and a PUMA-like chain.
//   cmake --build build --target bench_chain && build/bench/chain/bench_chain
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "aic/chain/serial_arm.hpp"
#include "aic/model/planar2r.hpp"
#include "chains.hpp"

namespace {

using namespace aic;

template <int N>
struct States {
  using V = Eigen::Matrix<double, N, 1>;
  std::vector<V> q, qd, qdd;
  explicit States(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    for (int i = 0; i < 64; ++i) {
      V a, b, c;
      for (int j = 0; j < N; ++j) a[j] = u(rng), b[j] = u(rng), c[j] = u(rng);
      q.push_back(a);
      qd.push_back(b);
      qdd.push_back(c);
    }
  }
};

struct Paper {
  chain::Chain chain = chain::testing::paper_chain(chain::testing::paper_physical());
  chain::SerialArm<2> generic{chain, {0.0, -9.81, 0.0}};
  chain::SerialArm<2>::DynamicParameters thd = generic.dynamic_parameters(chain);
  chain::SerialArm<2>::KinematicParameters thk = generic.kinematic_parameters(chain);
  model::Planar2R closed{};
  model::Planar2R::DynamicParameters thd_closed =
      model::dynamic_parameters_of(chain::testing::paper_physical());
  model::Planar2R::KinematicParameters thk_closed{0.45, 0.45};
};

struct Puma {
  chain::Chain chain = chain::testing::puma_like_chain();
  chain::SerialArm<3> generic{chain, {0.0, 0.0, -9.81}};
  chain::SerialArm<3>::DynamicParameters thd = generic.dynamic_parameters(chain);
  chain::SerialArm<3>::KinematicParameters thk = generic.kinematic_parameters(chain);
};

enum class What {
  kConfigure,
  kDynamicRegressor,
  kInertia,
  kCoriolis,
  kGravity,
  kJacobian,
  kJacobianRate,
  kKinematicRegressor,
  kAll
};

template <What w, class Arm, class Thd, class Thk, int N>
void evaluate(benchmark::State& state, const Arm& arm, const Thd& thd, const Thk& thk,
              const States<N>& s) {
  std::size_t i = 0;
  const auto k0 = arm.configure(s.q[0]);
  // Escaped, so that ClobberMemory below makes every iteration read them again (nothing is
  // hoisted out of the loop as invariant).
  benchmark::DoNotOptimize(&k0);
  benchmark::DoNotOptimize(&thd);
  benchmark::DoNotOptimize(&thk);
  benchmark::DoNotOptimize(&arm);
  for (auto _ : state) {
    const auto& q = s.q[i];
    const auto& qd = s.qd[i];
    const auto& qdd = s.qdd[i];
    i = (i + 1) % s.q.size();
    // Configured in place, as the closed loop does, or once before the loop.
    auto rest = [&](const auto& k) {
      if constexpr (w == What::kDynamicRegressor || w == What::kAll) {
        auto y = arm.dynamic_regressor(k, qd, qdd);
        benchmark::DoNotOptimize(y.data());
      }
      if constexpr (w == What::kInertia || w == What::kAll) {
        auto m = arm.inertia(k, thd);
        benchmark::DoNotOptimize(m.data());
      }
      if constexpr (w == What::kCoriolis || w == What::kAll) {
        auto c = arm.coriolis_times_velocity(k, qd, thd);
        benchmark::DoNotOptimize(c.data());
      }
      if constexpr (w == What::kGravity || w == What::kAll) {
        auto g = arm.gravity(k, thd);
        benchmark::DoNotOptimize(g.data());
      }
      if constexpr (w == What::kJacobian || w == What::kAll) {
        auto j = arm.jacobian(k, thk);
        benchmark::DoNotOptimize(j.data());
      }
      if constexpr (w == What::kJacobianRate || w == What::kAll) {
        auto a = arm.jacobian_derivative_times_velocity(k, qd, thk);
        benchmark::DoNotOptimize(a.data());
      }
      if constexpr (w == What::kKinematicRegressor || w == What::kAll) {
        auto y = arm.kinematic_regressor(k, qd);
        benchmark::DoNotOptimize(y.data());
      }
    };
    if constexpr (w == What::kConfigure || w == What::kAll) {
      const auto k = arm.configure(q);
      if constexpr (w == What::kConfigure) benchmark::DoNotOptimize(&k);
      rest(k);
    } else {
      rest(k0);
    }
    benchmark::ClobberMemory();
  }
}

template <What w>
void BM_Planar2R(benchmark::State& state) {
  const Paper p;
  const States<2> s(1);
  evaluate<w>(state, p.closed, p.thd_closed, p.thk_closed, s);
}

template <What w>
void BM_Generic2R(benchmark::State& state) {
  const Paper p;
  const States<2> s(1);
  evaluate<w>(state, p.generic, p.thd, p.thk, s);
}

template <What w>
void BM_PumaLike(benchmark::State& state) {
  const Puma p;
  const States<3> s(1);
  evaluate<w>(state, p.generic, p.thd, p.thk, s);
}

#define AIC_CHAIN_BENCH(what)                   \
  BENCHMARK_TEMPLATE(BM_Planar2R, What::what);  \
  BENCHMARK_TEMPLATE(BM_Generic2R, What::what); \
  BENCHMARK_TEMPLATE(BM_PumaLike, What::what);

AIC_CHAIN_BENCH(kConfigure)
AIC_CHAIN_BENCH(kDynamicRegressor)
AIC_CHAIN_BENCH(kInertia)
AIC_CHAIN_BENCH(kCoriolis)
AIC_CHAIN_BENCH(kGravity)
AIC_CHAIN_BENCH(kJacobian)
AIC_CHAIN_BENCH(kJacobianRate)
AIC_CHAIN_BENCH(kKinematicRegressor)
AIC_CHAIN_BENCH(kAll)

}  // namespace

BENCHMARK_MAIN();
