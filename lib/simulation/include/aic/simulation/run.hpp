#pragma once
// The run loop, for the continuous (closed_loop.hpp) or the sampled (sampled_loop.hpp) closed
// loop: fixed-step RK4 over the closed-loop state (a sampled loop first runs its controller's
// read / update / write at every sample instant), a sample to the observer every
// `decimation` steps, summary metrics at every step, a check of the matrices the law inverts at
// the start of every step (ClosedLoop::singular_matrix), a divergence check after every step and
// a cooperative stop flag. The library never prints or exits: it returns a RunResult.

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>

#include "aic/simulation/closed_loop.hpp"
#include "aic/simulation/loop_hooks.hpp"
#include "aic/simulation/rk4.hpp"
#include "aic/simulation/sampled_loop.hpp"
#include "aic/simulation/summary.hpp"

namespace aic::simulation {

// kSingular: a matrix the law inverts (Ĵ, or M − M̂ + M̂0 with the exact acceleration) became
// singular (model/singularity.hpp); the run stops there, before the state becomes non-finite.
// kPlantError: the plant's physics engine reported a failure (a MuJoCo plant's warning: too many
// contacts, a singular inertia; mujoco/plant.hpp), with its message.
enum class RunStatus { kCompleted, kDiverged, kInterrupted, kSingular, kPlantError };

inline const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::kCompleted:
      return "completed";
    case RunStatus::kDiverged:
      return "diverged";
    case RunStatus::kInterrupted:
      return "interrupted";
    case RunStatus::kSingular:
      return "singular";
    case RunStatus::kPlantError:
      return "plant_error";
  }
  return "unknown";
}

struct RunOptions {
  double duration = 0.0;               // s
  double time_step = 1e-4;             // RK4 step h (s)
  std::int64_t decimation = 1;         // a sample every `decimation` steps (and the last one)
  std::int64_t check_interval = 1024;  // steps between checks of the stop flag and progress
};

// Number of steps for a duration: the smallest N with N h ≥ duration (up to rounding). Checked
// before the cast: none for a ratio that is not positive (or NaN), at most 2^62 for one too large
// for the integer (the loader refuses more than 2^53 steps, scenario.cpp).
inline std::int64_t step_count(double duration, double h) {
  const double steps = std::ceil(duration / h - 1e-9);
  if (!(steps > 0.0)) return 0;
  if (!(steps < 0x1p62)) return std::int64_t{1} << 62;
  return static_cast<std::int64_t>(steps);
}

struct RunResult {
  RunStatus status = RunStatus::kCompleted;
  std::string message;
  double final_time = 0.0;
  std::int64_t steps = 0;
  double wall_time = 0.0;  // s
  std::vector<Metric> summary;
};

// An observer receives `sample(state, signals)` for every logged instant and
// `progress(time)` every `check_interval` steps.
template <class O, class Loop>
concept RunObserver = requires(O& o, const typename Loop::State& s,
                               const typename Loop::Signals& sig) {
  o.sample(s, sig);
  o.progress(0.0);
};

// The component whose magnitude grew by the largest factor from `then` to `now` (both finite),
// with a floor of 1 on both magnitudes so that a component near zero does not win by a factor
// over round-off. Ties go to the first.
template <class V>
int fastest_growing(const V& then, const V& now) {
  int best = 0;
  double best_factor = -1.0;
  for (Eigen::Index i = 0; i < now.size(); ++i) {
    const double factor = std::fmax(std::fabs(now[i]), 1.0) / std::fmax(std::fabs(then[i]), 1.0);
    if (factor > best_factor) {
      best_factor = factor;
      best = static_cast<int>(i);
    }
  }
  return best;
}

// Whether every component of v is finite: the sum of the components is finite when they all are,
// except when finite components overflow it, which the component-wise test then settles. A sum
// is 22 additions for the 23 components of the continuous loop's state, against 23 subtractions
// and 23 compares of Eigen's allFinite.
template <class V>
bool all_finite(const V& v) {
  return std::isfinite(v.sum()) || v.allFinite();
}

// The span, in s, over which the divergence report looks for the fastest-growing quantity.
inline constexpr double kGrowthWindow = 0.1;

// The f(t, y, dy) that the run loop's RK4 integrates, and the evaluation with signals of each
// step's first stage. The continuous loop's desired path (its trigonometry is an eighth of a
// step) is sampled once for each time the stages meet: the stages k2 and k3 of a step are both
// at t + h/2, and the stage k4 of a step is at t + h, which is the next step's t = (k + 1) h in
// most steps (82 % of them at h = 1e-4 s; the other ones differ in the last bit). A sample is
// reused only for the same time, so the result is the same, bit for bit.
//
// For points in lockstep (simulation/lockstep.hpp) the determinants are lanes and each lane
// watches its own.
struct DeterminantPassage {
  double before, before_time, after, after_time;
};
template <class LoopRef>
class StageDerivative {
  using Loop = std::remove_const_t<LoopRef>;
  using Scalar = typename Loop::State::Scalar;
  static constexpr int kLanes = model::kWidth<Scalar>;

 public:
  explicit StageDerivative(LoopRef& loop) : loop_(loop) {}
  void operator()(double t, const typename Loop::State& y, typename Loop::State& dy) {
    if constexpr (requires { loop_.desired(t); }) {
      // The continuous loop: det Ĵ of every stage, against the step's start.
      const Scalar determinant = loop_.derivative(t, desired(t), y, dy);
      const auto changed = model::opposite_signs(start_determinant_, determinant);
      if (model::any(changed)) [[unlikely]] {
        if (reference_ != nullptr) {
          const auto seen = changed && resolved(*reference_, y);
          for (int j = 0; j < kLanes; ++j) {
            if (model::lane(seen, j)) {
              passage(j, {model::lane(start_determinant_, j), start_time_,
                          model::lane(determinant, j), t});
            }
          }
        }
      }
    } else {
      loop_.derivative(t, y, dy);
    }
  }

  // The watch over det Ĵ. At every step's start the run loop shows det Ĵ there (`start`); a
  // passage is a sign change (or a zero) from one step's start to the next, or, in the continuous
  // loop, from the step's start to one of its stages: Ĵ went through a singular matrix between
  // the two evaluations, where none fell. Only within a step that moved no joint by
  // kResolvedJointStep or more: a larger move is no path the step resolved (a diverging run, whose
  // stages jump by radians), and the divergence check reports it.
  using Passage = DeterminantPassage;
  // `s` the state at the step's start, `last` the one at the previous step's start.
  void start(Scalar determinant, double t, const typename Loop::State& s,
             const typename Loop::State& last) {
    const auto changed = model::opposite_signs(start_determinant_, determinant);
    if (model::any(changed)) [[unlikely]] {
      const auto seen = changed && resolved(last, s);
      for (int j = 0; j < kLanes; ++j) {
        if (model::lane(seen, j)) {
          passage(
              j, {model::lane(start_determinant_, j), start_time_, model::lane(determinant, j), t});
        }
      }
    }
    start_determinant_ = determinant;
    start_time_ = t;
    reference_ = &s;
  }
  // The passages so far (of lane j, for points in lockstep) and the first one.
  std::int64_t passages(int j = 0) const { return passages_[static_cast<std::size_t>(j)]; }
  const Passage& first_passage(int j = 0) const {
    return first_passage_[static_cast<std::size_t>(j)];
  }

  static constexpr double kResolvedJointStep = 1.0;  // rad

  // dy = f(t, y) with the instant's signals.
  void evaluate(double t, const typename Loop::State& y, typename Loop::State& dy,
                typename Loop::Signals& sig) {
    if constexpr (requires { loop_.desired(t); }) {
      loop_.evaluate(t, desired(t), y, dy, sig);
    } else {
      loop_.evaluate(t, y, dy, sig);
    }
  }

 private:
  const path::BasicPathSample<Loop::ArmModel::kTask>& desired(double t) {
    if (!(t == time_)) {
      desired_ = loop_.desired(t);
      time_ = t;
    }
    return desired_;
  }

  static model::mask_t<Scalar> resolved(const typename Loop::State& a,
                                        const typename Loop::State& b) {
    constexpr int n = Loop::ArmModel::kJoints;
    model::mask_t<Scalar> all(true);
    for (int i = 0; i < n; ++i) {
      all = all && model::fabs(Scalar(a[i] - b[i])) < Scalar(kResolvedJointStep);
    }
    return all;
  }
  void passage(int j, const Passage& p) {
    const auto lane = static_cast<std::size_t>(j);
    if (passages_[lane] == 0) first_passage_[lane] = p;
    ++passages_[lane];
  }

  LoopRef& loop_;
  Scalar start_determinant_ = std::numeric_limits<double>::quiet_NaN();
  double start_time_ = 0.0;
  const typename Loop::State* reference_ = nullptr;  // the state at the step's start
  std::array<std::int64_t, kLanes> passages_{};
  std::array<Passage, kLanes> first_passage_{};
  double time_ = std::numeric_limits<double>::quiet_NaN();
  path::BasicPathSample<Loop::ArmModel::kTask> desired_;
};

// The status message of a continuous run whose det Ĵ changed sign between two evaluations,
// (before, at t0) and (after, at t1), in or after the step `step`; the trace ends at `end`.
[[gnu::cold, gnu::noinline]] inline std::string passage_message(double before, double t0,
                                                                double after, double t1,
                                                                std::int64_t step, double end) {
  std::ostringstream msg;
  msg.precision(12);
  msg << "the estimated Jacobian \u0134 = J(q; \u03b8\u0302k) passed through a singular matrix "
         "between t = "
      << t0 << " s and t = " << t1 << " s (step " << step << "): det \u0134 = " << before
      << " at t = " << t0 << " s, " << after << " at t = " << t1
      << " s; the law's torque is infinite in between (docs/model.md); the trace ends at t = "
      << end << " s";
  return msg.str();
}

// The status message of a run stopped at the step `k` (at t) by a singular matrix of the law
// (ClosedLoop::singular_matrix).
template <class Singularity>
[[gnu::cold, gnu::noinline]] std::string singular_message(const Singularity& singular, double t,
                                                          std::int64_t k) {
  const auto& a = singular.value;
  std::ostringstream msg;
  msg.precision(12);
  msg << singular.matrix << " is singular at t = " << t << " s (step " << k << "): [";
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    msg << (i ? "; " : "");
    for (Eigen::Index j = 0; j < a.cols(); ++j) msg << (j ? ", " : "") << a(i, j);
  }
  msg << "], det = " << a.determinant() << ", relative determinant "
      << singular.relative_determinant << " < " << model::kSingularRelativeDeterminant
      << " (docs/model.md); the trace ends at t = " << t << " s";
  return msg.str();
}

// The status message of a run whose state became non-finite in the step from t (step k): the
// first non-finite component, and the fastest growing one since the older snapshot (taken at the
// step `older_snapshot_step`).
template <class Loop, class State>
[[gnu::cold, gnu::noinline]] std::string divergence_message(const State& state,
                                                            const State& previous,
                                                            const State& older_snapshot,
                                                            std::int64_t older_snapshot_step,
                                                            double t, double h, std::int64_t k) {
  int bad = 0;
  while (std::isfinite(state[bad])) ++bad;
  const int fast = fastest_growing(older_snapshot, previous);
  const double since = static_cast<double>(older_snapshot_step) * h;
  std::ostringstream msg;
  msg.precision(12);  // t and t + h differ in the printed digits
  msg << "the state became non-finite in the step from t = " << t << " s to t = " << t + h
      << " s (step " << k + 1 << "): " << Loop::state_name(bad)
      << " = "
      // A NaN as "nan": its sign bit is the choice of the instruction that made it (x86 gives the
      // first operand's NaN, and a compiler may swap the operands of a sum).
      << (std::isnan(state[bad]) ? std::numeric_limits<double>::quiet_NaN() : state[bad])
      << " (it was " << previous[bad] << "); fastest growing before it: " << Loop::state_name(fast)
      << ", from " << older_snapshot[fast] << " at t = " << since << " s to " << previous[fast]
      << " at t = " << t << " s; the trace ends at t = " << t << " s";
  return msg.str();
}

inline std::string interrupted_message(double t) {
  std::ostringstream msg;
  msg << "interrupted at t = " << t << " s";
  return msg.str();
}

// Loop: ClosedLoop<Arm> (const or not) or SampledLoop<Arm> (not const: it holds the torque).
// The loop's hooks are the ones it declares (loop_hooks.hpp); a loop with a `start` hook starts
// from its initial discrete state at every call, so a second run of the same loop repeats the
// first.
template <DeclaresItsHooks LoopRef, RunObserver<std::remove_const_t<LoopRef>> Observer>
RunResult simulate(LoopRef& loop, typename std::remove_const_t<LoopRef>::State state,
                   const RunOptions& options, Observer& observer,
                   const std::atomic<bool>* stop = nullptr) {
  using Loop = std::remove_const_t<LoopRef>;
  using Arm = typename Loop::ArmModel;
  using State = typename Loop::State;
  const auto wall_start = std::chrono::steady_clock::now();
  const double h = options.time_step;
  const std::int64_t total = step_count(options.duration, h);
  SummaryAccumulator<Arm> summary(static_cast<double>(total) * h, loop.plant());
  Rk4<State> rk4;
  State k1;
  State previous;
  typename Loop::Signals sig;
  StageDerivative<LoopRef> f(loop);

  // Snapshots every `window` steps: at a divergence, the older one is between one and two
  // windows before the last finite state.
  const std::int64_t window =
      std::max<std::int64_t>(1, static_cast<std::int64_t>(std::llround(kGrowthWindow / h)));
  State snapshot = state, older_snapshot = state;
  std::int64_t snapshot_step = 0, older_snapshot_step = 0;

  if constexpr (Loop::kHooks.start) loop.start();
  // det Ĵ along the run (StageDerivative::see): the continuous loop ends `singular` at its first
  // passage through a singular Ĵ, since the law's Ĵ⁻¹ went through infinity between two
  // evaluations. A sampled controller holds Ĵ between samples and never evaluated the singular
  // matrix: its passages are counted for the summary.
  constexpr bool kContinuous =
      std::is_same_v<std::remove_cvref_t<decltype(loop.continuous())>, Loop>;

  RunResult result;
  std::int64_t k = 0;
  std::int64_t last_sampled = -1;
  // The steps of the next snapshot, sample and check: counted, not k % n (three 64-bit integer
  // divisions a step, each tens of cycles).
  std::int64_t next_snapshot = window, next_sample = 0, next_check = options.check_interval;
  for (; k < total; ++k) {
    const double t = static_cast<double>(k) * h;
    if (k == next_snapshot) {
      older_snapshot = snapshot;
      older_snapshot_step = snapshot_step;
      snapshot = state;
      snapshot_step = k;
      next_snapshot += window;
    }
    if constexpr (Loop::kHooks.before_step) loop.before_step(k, t, state);
    f.evaluate(t, state, k1, sig);
    if (const auto singular = loop.continuous().singular_matrix(sig)) {
      // The instant is logged, whatever the decimation; no step is taken from it.
      observer.sample(state, sig);
      result.status = RunStatus::kSingular;
      result.message = singular_message(*singular, t, k);
      break;
    }
    f.start(sig.law.estimated_jacobian.determinant(), t, state, previous);
    if (k == next_sample) {
      observer.sample(state, sig);
      last_sampled = k;
      next_sample += options.decimation;
    }
    summary.add_step(state, sig, h);
    previous = state;
    rk4.step_from(f, t, state, h, k1);
    if (kContinuous && f.passages() != 0) [[unlikely]] {
      // No step is taken across it: the trace ends at t, the step's start.
      if (last_sampled != k) observer.sample(previous, sig);
      state = previous;
      const auto& at = f.first_passage();
      result.status = RunStatus::kSingular;
      result.message = passage_message(at.before, at.before_time, at.after, at.after_time, k, t);
      break;
    }
    if constexpr (!Loop::PlantPart::kClosedForm) {
      if (auto failure = loop.continuous().physical_plant().take_failure()) [[unlikely]] {
        if (last_sampled != k) observer.sample(previous, sig);
        std::ostringstream msg;
        msg.precision(12);
        msg << *failure << " in the step from t = " << t << " s to t = " << t + h << " s (step "
            << k + 1 << "); the trace ends at t = " << t << " s";
        result.status = RunStatus::kPlantError;
        result.message = msg.str();
        state = previous;
        break;
      }
    }
    if (!all_finite(state)) {
      if (last_sampled != k) observer.sample(previous, sig);
      result.status = RunStatus::kDiverged;
      result.message =
          divergence_message<Loop>(state, previous, older_snapshot, older_snapshot_step, t, h, k);
      state = previous;
      break;
    }
    // After the finiteness check, so that a clamp cannot hide a non-finite estimate.
    if constexpr (Loop::kHooks.after_step) loop.after_step(state);
    if (k + 1 == next_check) {
      next_check += options.check_interval;
      observer.progress(static_cast<double>(k + 1) * h);
      if (stop != nullptr && stop->load(std::memory_order_relaxed)) {
        ++k;
        result.status = RunStatus::kInterrupted;
        result.message = interrupted_message(static_cast<double>(k) * h);
        break;
      }
    }
  }
  if (result.status != RunStatus::kDiverged && result.status != RunStatus::kSingular &&
      result.status != RunStatus::kPlantError) {
    // The final state is logged whatever the decimation.
    const double t = static_cast<double>(k) * h;
    f.evaluate(t, state, k1, sig);
    observer.sample(state, sig);
  }
  result.final_time = static_cast<double>(k) * h;
  result.steps = k;
  result.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.summary = summary.metrics(state, loop.continuous(), result.final_time,
                                   static_cast<double>(k), result.wall_time);
  if constexpr (!kContinuous) {
    result.summary.push_back({"singular_jacobian_passages",
                              {static_cast<double>(f.passages())},
                              true,
                              "1",
                              "sign changes of det J_hat between consecutive samples: the "
                              "sampled controller stepped over a singular J_hat"});
  }
  return result;
}

}  // namespace aic::simulation
