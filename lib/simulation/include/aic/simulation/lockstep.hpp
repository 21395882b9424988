#pragma once
// Points of one scenario family in lockstep: W continuous closed loops of the same arm model,
// the same desired path, time step and duration, and the same choices (potential, acceleration
// source, Ĵ̇ q̇, friction and saturation on or off, projection on or off, environment type and
// contact law), differing in every number (gains, impedance, adaptation gains, filters, true
// and initial parameters, friction, torque limits, surfaces, initial state) are stepped together:
// the closed loop instantiated with the scalar Lanes<W> (model/scalar.hpp), each operation on
// W points at once, in one structure of arrays.
//
// Every point's result is the one it has run alone (simulate in run.hpp), bit for bit: its
// state, signals, summary metrics, status and message (tests/core/lockstep_test.cpp, and the
// end-to-end tests through aic-batch). What the run loop decides per point (a singular matrix,
// a passage of det Ĵ through zero, a non-finite state) is decided per lane; a point that ends
// leaves its lane, which then repeats another point's arithmetic, its results unread, and the
// other points go on. Only the wall time is the group's: each point reports the group's.

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "aic/simulation/run.hpp"

namespace aic::simulation {

// An arm model that has a form for lanes: a closed form (an empty struct) whose scalar type is a
// template parameter (model::BasicPlanar2R, model::BasicPlanar2RHorizontal).
template <class Arm>
concept LockstepArm =
    model::ArmModel<Arm> && std::is_empty_v<Arm> && std::is_same_v < model::scalar_t<Arm>,
double > &&requires {
  typename Arm::template WithScalar<model::Lanes<2>>;
};

template <LockstepArm Arm, int W, int Target = AIC_LANES_TARGET>
using LaneArm = typename Arm::template WithScalar<model::Lanes<W, Target>>;

namespace lanes {

// Lane j of a packed value from one point's value (put), and one point's value from lane j
// (get).
template <int W, int T>
void put(model::Lanes<W, T>& out, int j, double x) {
  out.set(j, x);
}
template <int W, int T>
void put(model::LaneMask<W, T>& out, int j, bool x) {
  out.set(j, x);
}
template <class Out, class In>
requires requires(Out o) {
  o.size();
  o.coeffRef(0);
}
void put(Out& out, int j, const In& in) {
  for (Eigen::Index i = 0; i < in.size(); ++i) out.coeffRef(i).set(j, in.coeff(i));
}
inline double get(double x, int /*j*/) {
  return x;
}
template <int W, int T>
double get(const model::Lanes<W, T>& x, int j) {
  return x[j];
}
template <int W, int T>
bool get(const model::LaneMask<W, T>& m, int j) {
  return m[j];
}
template <class Out, class In>
requires requires(In i) {
  i.size();
  i.coeff(0);
}
void get(Out& out, int j, const In& in) {
  for (Eigen::Index i = 0; i < in.size(); ++i) out.coeffRef(i) = in.coeff(i)[j];
}

}  // namespace lanes

// Whether two loops of the same arm model differ only in what lanes may hold.
template <LockstepArm Arm>
bool same_family(const ClosedLoop<Arm>& a, const ClosedLoop<Arm>& b) {
  const auto& pa = a.plant();
  const auto& pb = b.plant();
  const auto& ca = a.controller().parameters();
  const auto& cb = b.controller().parameters();
  auto surface = [](const auto& env) {
    // The alternative, and the choices of a surface.
    return std::visit(
        [&](const auto& e) -> std::array<int, 3> {
          using E = std::decay_t<decltype(e)>;
          if constexpr (std::is_same_v<E, environment::FreeSpace>) {
            return {static_cast<int>(env.index()), 0, 0};
          } else if constexpr (requires { e.free_side; }) {
            return {static_cast<int>(env.index()), static_cast<int>(e.law),
                    static_cast<int>(e.free_side)};
          } else {
            return {static_cast<int>(env.index()), static_cast<int>(e.law), 0};
          }
        },
        env);
  };
  return pa.friction.enabled == pb.friction.enabled && pa.saturate_torque == pb.saturate_torque &&
         ca.potential == cb.potential && ca.acceleration_source == cb.acceleration_source &&
         ca.jacobian_rate == cb.jacobian_rate &&
         ca.robust.kinematic.project == cb.robust.kinematic.project &&
         ca.robust.dynamic.project == cb.robust.dynamic.project &&
         surface(a.environment()) == surface(b.environment()) &&
         a.desired_path() == b.desired_path();
}

// The loop of W points: each number of the points' loops in its lane (lane j is point
// min(j, count − 1): a group of fewer points repeats its last one). The loops are of one family
// (same_family: check_family), between 1 and W of them.
template <int W, int Target, LockstepArm Arm>
ClosedLoop<LaneArm<Arm, W, Target>> pack_lanes(std::span<const ClosedLoop<Arm>* const> loops) {
  using LA = LaneArm<Arm, W, Target>;
  using lanes::put;
  const int count = static_cast<int>(loops.size());
  auto point = [&](int j) -> const ClosedLoop<Arm>& { return *loops[std::min(j, count - 1)]; };

  model::Plant<LA> plant{};
  plant.friction.enabled = point(0).plant().friction.enabled;
  plant.saturate_torque = point(0).plant().saturate_torque;
  control::ControllerParameters<LA> c{};
  const auto& c0 = point(0).controller().parameters();
  c.potential = c0.potential;
  c.acceleration_source = c0.acceleration_source;
  c.jacobian_rate = c0.jacobian_rate;
  c.robust.kinematic.project = c0.robust.kinematic.project;
  c.robust.dynamic.project = c0.robust.dynamic.project;
  environment::BasicEnvironment<LA::kTask, typename LA::Scalar> env;
  switch (point(0).environment().index()) {
    case 1:
      env = environment::Sphere<LA::kTask, typename LA::Scalar>{};
      break;
    case 2:
      env = environment::HalfSpace<LA::kTask, typename LA::Scalar>{};
      break;
    default:
      break;
  }
  for (int j = 0; j < W; ++j) {
    const auto& p = point(j).plant();
    put(plant.kinematic_parameters, j, p.kinematic_parameters);
    put(plant.dynamic_parameters, j, p.dynamic_parameters);
    put(plant.friction.viscous, j, p.friction.viscous);
    put(plant.friction.coulomb_positive, j, p.friction.coulomb_positive);
    put(plant.friction.coulomb_negative, j, p.friction.coulomb_negative);
    put(plant.torque_limits, j, p.torque_limits);

    const auto& q = point(j).controller().parameters();
    put(c.tanh_scale, j, q.tanh_scale);
    put(c.proportional_gain, j, q.proportional_gain);
    put(c.derivative_gain, j, q.derivative_gain);
    put(c.impedance_inertia, j, q.impedance_inertia);
    put(c.impedance_damping, j, q.impedance_damping);
    put(c.impedance_stiffness, j, q.impedance_stiffness);
    put(c.dynamic_adaptation_gain, j, q.dynamic_adaptation_gain);
    put(c.kinematic_adaptation_gain, j, q.kinematic_adaptation_gain);
    put(c.kinematic_filter_weight, j, q.kinematic_filter_weight);
    put(c.kinematic_filter_cutoff, j, q.kinematic_filter_cutoff);
    put(c.acceleration_filter_time_constant, j, q.acceleration_filter_time_constant);
    put(c.initial_kinematic_estimate, j, q.initial_kinematic_estimate);
    put(c.initial_dynamic_estimate, j, q.initial_dynamic_estimate);
    auto law = [&](auto& out, const auto& in) {
      if (in.project) {
        put(out.lower, j, in.lower);
        put(out.upper, j, in.upper);
      }
      put(out.leakage, j, in.leakage);
    };
    law(c.robust.kinematic, q.robust.kinematic);
    law(c.robust.dynamic, q.robust.dynamic);
    put(c.robust.dead_zone, j, q.robust.dead_zone);

    // The alternative is the same for every point (same_family). get_if, which cannot throw,
    // keeps the exception types of std::get and std::visit out of the lanes' objects.
    if (auto* e = std::get_if<environment::Sphere<LA::kTask, typename LA::Scalar>>(&env)) {
      const auto& in = *std::get_if<environment::Sphere<Arm::kTask>>(&point(j).environment());
      put(e->center, j, in.center);
      put(e->radius, j, in.radius);
      e->free_side = in.free_side;
      put(e->stiffness, j, in.stiffness);
      put(e->damping, j, in.damping);
      e->law = in.law;
    } else if (auto* w =
                   std::get_if<environment::HalfSpace<LA::kTask, typename LA::Scalar>>(&env)) {
      const auto& in = *std::get_if<environment::HalfSpace<Arm::kTask>>(&point(j).environment());
      put(w->point, j, in.point);
      put(w->normal, j, in.normal);
      put(w->stiffness, j, in.stiffness);
      put(w->damping, j, in.damping);
      w->law = in.law;
    }
  }
  return ClosedLoop<LA>(std::move(plant), std::move(c), std::move(env), point(0).desired_path());
}

// Throws std::invalid_argument unless there are 1 to W loops, all of one family.
template <LockstepArm Arm>
void check_family(std::span<const ClosedLoop<Arm>* const> loops, int lanes) {
  if (loops.empty() || loops.size() > static_cast<std::size_t>(lanes)) {
    throw std::invalid_argument("lockstep: between 1 and " + std::to_string(lanes) +
                                " loops, got " + std::to_string(loops.size()));
  }
  for (const auto* loop : loops) {
    if (!same_family(*loops[0], *loop)) {
      throw std::invalid_argument("lockstep: the loops are not of one family");
    }
  }
}

template <int W, LockstepArm Arm>
ClosedLoop<LaneArm<Arm, W>> pack_loops(std::span<const ClosedLoop<Arm>* const> loops) {
  check_family(loops, W);
  return pack_lanes<W, AIC_LANES_TARGET, Arm>(loops);
}

// Lane j of the packed state, and of the packed signals, as the point's own types.
template <LockstepArm Arm, class LaneState>
typename ClosedLoop<Arm>::State state_lane(const LaneState& s, int j) {
  typename ClosedLoop<Arm>::State out;
  lanes::get(out, j, s);
  return out;
}

template <LockstepArm Arm, class Lanes>
LoopSignals<Arm> signals_lane(const LoopSignals<Lanes>& in, int j) {
  using lanes::get;
  LoopSignals<Arm> out;
  out.time = in.time;
  get(out.q, j, in.q);
  get(out.qd, j, in.qd);
  get(out.acceleration_used, j, in.acceleration_used);
  get(out.acceleration, j, in.acceleration);
  get(out.x, j, in.x);
  get(out.xd, j, in.xd);
  out.desired = in.desired;
  get(out.contact.force, j, in.contact.force);
  out.contact.in_contact = get(in.contact.in_contact, j);
  out.contact.inside = get(in.contact.inside, j);
  out.contact.points = in.contact.points;
  out.contact.normal = in.contact.normal;
  out.contact.friction = in.contact.friction;
  get(out.torque_command, j, in.torque_command);
  get(out.torque, j, in.torque);
  out.saturated = get(in.saturated, j);
  auto& l = out.law;
  const auto& k = in.law;
  l.configuration = Lanes::configuration_lane(k.configuration, j);
  get(l.impedance_error, j, k.impedance_error);
  get(l.impedance_error_rate, j, k.impedance_error_rate);
  get(l.impedance_offset_acceleration, j, k.impedance_offset_acceleration);
  get(l.potential_gradient, j, k.potential_gradient);
  get(l.command_acceleration, j, k.command_acceleration);
  get(l.torque_base, j, k.torque_base);
  get(l.acceleration_gain, j, k.acceleration_gain);
  get(l.initial_inertia, j, k.initial_inertia);
  get(l.estimated_jacobian, j, k.estimated_jacobian);
  get(l.jacobian_rate_times_velocity, j, k.jacobian_rate_times_velocity);
  get(l.adaptation_direction, j, k.adaptation_direction);
  get(l.kinematic_estimate_rate, j, k.kinematic_estimate_rate);
  l.adapting = get(k.adapting, j);
  get(l.filtered_acceleration, j, k.filtered_acceleration);
  get(out.measured.q, j, in.measured.q);
  get(out.measured.qd, j, in.measured.qd);
  get(out.measured.x, j, in.measured.x);
  get(out.measured.contact_force, j, in.measured.contact_force);
  return out;
}

// The run loop's plan for a lockstep group, the same for every point: steps, snapshot window,
// decimation, check interval, h, the planned duration (for the last quarter) and the stop flag.
struct LockstepPlan {
  std::int64_t total = 0;
  std::int64_t window = 1;
  std::int64_t decimation = 1;
  std::int64_t check_interval = 1024;
  double time_step = 0.0;
  double duration = 0.0;  // total h
  const std::atomic<bool>* stop = nullptr;

  static LockstepPlan of(const RunOptions& options, const std::atomic<bool>* stop) {
    LockstepPlan p;
    p.time_step = options.time_step;
    p.total = step_count(options.duration, options.time_step);
    p.window = std::max<std::int64_t>(
        1, static_cast<std::int64_t>(std::llround(kGrowthWindow / options.time_step)));
    p.decimation = options.decimation;
    p.check_interval = options.check_interval;
    p.duration = static_cast<double>(p.total) * options.time_step;
    p.stop = stop;
    return p;
  }
};

// The points' side of a lockstep run: what the lanes ask of each point alone, in the point's own
// types (double). The lanes' arithmetic (lockstep_kernel) may be compiled for another instruction
// set than the rest of the program (lib/runner/src/lockstep_*.cpp); everything else of a point
// (its singular-matrix check, messages, summary metrics, observer) is here, compiled once.
template <LockstepArm Arm>
class LockstepHost {
 public:
  using State = typename ClosedLoop<Arm>::State;
  using Signals = LoopSignals<Arm>;
  virtual ~LockstepHost() = default;

  // Whether the point takes samples (else sample is not called for it).
  virtual bool observes(int point) const = 0;
  virtual void sample(int point, const State& s, const Signals& sig) = 0;
  virtual void progress(int point, double t) = 0;
  // At the start of step k (at t): whether a matrix the point's law inverts is singular
  // (ClosedLoop::singular_matrix); if so the point has ended, status singular with its message.
  virtual bool singular(int point, const Signals& sig, double t, std::int64_t k) = 0;
  // In the step k from t: det Ĵ passed through zero; or the state became non-finite (`now`).
  virtual void passage(int point, const DeterminantPassage& p, std::int64_t k, double t) = 0;
  virtual void diverged(int point, const State& now, const State& previous,
                        const State& older_snapshot, std::int64_t older_snapshot_step, double t,
                        std::int64_t k) = 0;
  // The run was interrupted at step k (the points still running).
  virtual void interrupted(int point, std::int64_t k) = 0;
  // The point's summary accumulator, which the lanes fill when the point ends; then `ended` with
  // its step count and final state.
  virtual SummaryAccumulator<Arm>& summary(int point) = 0;
  virtual void ended(int point, std::int64_t k, const State& final_state) = 0;
};

// The lanes' run loop: simulate's, step for step, for 1 to W points of one family (check_family).
template <int W, int Target, LockstepArm Arm>
void lockstep_kernel(std::span<const ClosedLoop<Arm>* const> loops,
                     std::span<const typename ClosedLoop<Arm>::State> initial,
                     const LockstepPlan& plan, LockstepHost<Arm>& host) {
  using LA = LaneArm<Arm, W, Target>;
  using Loop = ClosedLoop<LA>;
  using State = typename Loop::State;
  using S = typename Loop::Scalar;
  static_assert(model::ExactInertiaCheck<Arm>,
                "M̂0 and M are checked at load; the lanes check Ĵ (and the exact loop's matrix)");
  const int count = static_cast<int>(loops.size());
  const Loop loop = pack_lanes<W, Target, Arm>(loops);
  auto at = [](int j) { return static_cast<std::size_t>(j); };

  State state;
  for (int j = 0; j < W; ++j) lanes::put(state, j, initial[at(std::min(j, count - 1))]);
  const double h = plan.time_step;
  SummaryAccumulator<LA> summary(plan.duration, loop.plant());
  Rk4<State> rk4;
  State k1;
  State previous;
  typename Loop::Signals sig;
  StageDerivative<const Loop> f(loop);
  State snapshot = state, older_snapshot = state;
  std::int64_t snapshot_step = 0, older_snapshot_step = 0;

  std::array<bool, W> running{};
  std::array<bool, W> observes{};
  for (int j = 0; j < count; ++j) {
    running[at(j)] = true;
    observes[at(j)] = host.observes(j);
  }
  int remaining = count;
  auto sample = [&](int j, const State& s) {
    if (observes[at(j)]) host.sample(j, state_lane<Arm>(s, j), signals_lane<Arm>(sig, j));
  };
  auto end = [&](int j, const State& last, std::int64_t k) {
    summary.lane(j, host.summary(j));
    host.ended(j, k, state_lane<Arm>(last, j));
    running[at(j)] = false;
    --remaining;
  };
  // A lane whose point ended repeats the arithmetic of a point still running (its own state
  // may be non-finite, where the sine and cosine take their slow path); nothing reads it.
  auto refill = [&]() {
    int donor = -1;
    for (int j = 0; j < count; ++j)
      if (running[at(j)]) donor = j;
    if (donor < 0) return;
    for (int j = 0; j < W; ++j) {
      if (j < count && running[at(j)]) continue;
      for (int i = 0; i < State::RowsAtCompileTime; ++i) state[i].set(j, state[i][donor]);
    }
  };

  const bool exact =
      loop.controller().parameters().acceleration_source == control::AccelerationSource::kExact;
  std::int64_t k = 0;
  std::int64_t last_sampled = -1;
  std::int64_t next_snapshot = plan.window, next_sample = 0, next_check = plan.check_interval;
  bool interrupted = false;
  for (; k < plan.total && remaining > 0; ++k) {
    const double t = static_cast<double>(k) * h;
    if (k == next_snapshot) {
      older_snapshot = snapshot;
      older_snapshot_step = snapshot_step;
      snapshot = state;
      snapshot_step = k;
      next_snapshot += plan.window;
    }
    f.evaluate(t, state, k1, sig);
    // The matrices the law inverts, decided by the point alone (ClosedLoop::singular_matrix)
    // where the cheap test of the lanes does not clear them.
    auto regular = model::clearly_regular<Arm::kJoints>(sig.law.estimated_jacobian);
    if (exact) {
      regular =
          regular &&
          model::clearly_regular<Arm::kJoints>(typename LA::JointMatrix(
              loop.physical_plant().inertia(sig.law.configuration) - sig.law.acceleration_gain));
    }
    if (!model::all(regular)) [[unlikely]] {
      bool ended = false;
      for (int j = 0; j < count; ++j) {
        if (!running[at(j)] || model::lane(regular, j)) continue;
        const auto one = signals_lane<Arm>(sig, j);
        if (host.singular(j, one, t, k)) {
          if (observes[at(j)]) host.sample(j, state_lane<Arm>(state, j), one);
          end(j, state, k);
          ended = true;
        }
      }
      if (ended) {
        if (remaining == 0) break;
        refill();
        f.evaluate(t, state, k1, sig);
      }
    }
    f.start(sig.law.estimated_jacobian.determinant(), t, state, previous);
    if (k == next_sample) {
      for (int j = 0; j < count; ++j)
        if (running[at(j)]) sample(j, state);
      last_sampled = k;
      next_sample += plan.decimation;
    }
    summary.add_step(state, sig, h);
    previous = state;
    rk4.step_from(f, t, state, h, k1);
    bool ended = false;
    for (int j = 0; j < count; ++j) {
      if (running[at(j)] && f.passages(j) != 0) [[unlikely]] {
        if (last_sampled != k) sample(j, previous);
        host.passage(j, f.first_passage(j), k, t);
        end(j, previous, k);
        ended = true;
      }
    }
    const auto finite = model::isfinite(S(state.sum()));
    if (!model::all(finite)) [[unlikely]] {
      for (int j = 0; j < count; ++j) {
        if (!running[at(j)] || model::lane(finite, j)) continue;
        const auto now = state_lane<Arm>(state, j);
        if (now.allFinite()) continue;
        if (last_sampled != k) sample(j, previous);
        host.diverged(j, now, state_lane<Arm>(previous, j), state_lane<Arm>(older_snapshot, j),
                      older_snapshot_step, t, k);
        end(j, previous, k);
        ended = true;
      }
    }
    if (ended) {
      if (remaining == 0) break;
      refill();
    }
    loop.after_step(state);
    if (k + 1 == next_check) {
      next_check += plan.check_interval;
      for (int j = 0; j < count; ++j)
        if (running[at(j)] && observes[at(j)]) host.progress(j, static_cast<double>(k + 1) * h);
      if (plan.stop != nullptr && plan.stop->load(std::memory_order_relaxed)) {
        ++k;
        interrupted = true;
        break;
      }
    }
  }
  if (remaining > 0) {
    // The points still running completed (or were interrupted) at the same step.
    f.evaluate(static_cast<double>(k) * h, state, k1, sig);
    for (int j = 0; j < count; ++j) {
      if (!running[at(j)]) continue;
      sample(j, state);
      if (interrupted) host.interrupted(j, k);
      end(j, state, k);
    }
  }
}

// What simulate_lockstep needs of each point besides its loop: where its samples go (an
// observer as simulate takes, or none for a run that logs nothing) and its initial state.
template <LockstepArm Arm, class Observer>
struct LockstepPoint {
  const ClosedLoop<Arm>* loop = nullptr;
  typename ClosedLoop<Arm>::State initial_state;
  Observer* observer = nullptr;  // none: no samples (a summary-only run); progress not reported
};

// The host of points with observers of simulate's kind: each point's RunResult as simulate
// gives it.
template <LockstepArm Arm, class Observer>
class PointsHost final : public LockstepHost<Arm> {
 public:
  using typename LockstepHost<Arm>::State;
  using typename LockstepHost<Arm>::Signals;
  PointsHost(std::span<const LockstepPoint<Arm, Observer>> points, const LockstepPlan& plan)
      : points_(points), plan_(plan), results_(points.size()), final_state_(points.size()) {
    for (const auto& p : points) summaries_.emplace_back(plan.duration, p.loop->plant());
  }
  bool observes(int j) const override { return point(j).observer != nullptr; }
  void sample(int j, const State& s, const Signals& sig) override {
    point(j).observer->sample(s, sig);
  }
  void progress(int j, double t) override { point(j).observer->progress(t); }
  bool singular(int j, const Signals& sig, double t, std::int64_t k) override {
    const auto singular = point(j).loop->singular_matrix(sig);
    if (!singular) return false;
    result(j).status = RunStatus::kSingular;
    result(j).message = singular_message(*singular, t, k);
    return true;
  }
  void passage(int j, const DeterminantPassage& p, std::int64_t k, double t) override {
    result(j).status = RunStatus::kSingular;
    result(j).message = passage_message(p.before, p.before_time, p.after, p.after_time, k, t);
  }
  void diverged(int j, const State& now, const State& previous, const State& older,
                std::int64_t older_step, double t, std::int64_t k) override {
    result(j).status = RunStatus::kDiverged;
    result(j).message = divergence_message<ClosedLoop<Arm>>(now, previous, older, older_step, t,
                                                            plan_.time_step, k);
  }
  void interrupted(int j, std::int64_t k) override {
    result(j).status = RunStatus::kInterrupted;
    result(j).message = interrupted_message(static_cast<double>(k) * plan_.time_step);
  }
  SummaryAccumulator<Arm>& summary(int j) override { return summaries_[at(j)]; }
  void ended(int j, std::int64_t k, const State& final_state) override {
    result(j).steps = k;
    result(j).final_time = static_cast<double>(k) * plan_.time_step;
    final_state_[at(j)] = final_state;
  }

  // Every point's result, its summary metrics with the group's wall time.
  std::vector<RunResult> results(double wall_time) {
    for (std::size_t j = 0; j < results_.size(); ++j) {
      RunResult& r = results_[j];
      r.wall_time = wall_time;
      r.summary = summaries_[j].metrics(final_state_[j], *points_[j].loop, r.final_time,
                                        static_cast<double>(r.steps), wall_time);
    }
    return std::move(results_);
  }

 private:
  static std::size_t at(int j) { return static_cast<std::size_t>(j); }
  const LockstepPoint<Arm, Observer>& point(int j) const { return points_[at(j)]; }
  RunResult& result(int j) { return results_[at(j)]; }
  std::span<const LockstepPoint<Arm, Observer>> points_;
  LockstepPlan plan_;
  std::vector<RunResult> results_;
  std::vector<State> final_state_;
  std::vector<SummaryAccumulator<Arm>> summaries_;
};

// Runs up to W points of one family (same_family, the same `options`) in lockstep, the lanes
// compiled as this translation unit is; returns each point's result, in order, as
// simulate(*point.loop, point.initial_state, options, *observer, stop) returns it (wall_time and
// steps_per_second the group's). Throws std::invalid_argument for loops not of one family or
// more than W of them.
template <int W, LockstepArm Arm, class Observer>
std::vector<RunResult> simulate_lockstep(std::span<const LockstepPoint<Arm, Observer>> points,
                                         const RunOptions& options,
                                         const std::atomic<bool>* stop = nullptr) {
  const auto wall_start = std::chrono::steady_clock::now();
  std::vector<const ClosedLoop<Arm>*> loops;
  std::vector<typename ClosedLoop<Arm>::State> initial;
  for (const auto& p : points) {
    loops.push_back(p.loop);
    initial.push_back(p.initial_state);
  }
  check_family<Arm>(loops, W);
  const LockstepPlan plan = LockstepPlan::of(options, stop);
  PointsHost<Arm, Observer> host(points, plan);
  lockstep_kernel<W, AIC_LANES_TARGET, Arm>(loops, initial, plan, host);
  return host.results(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
}

}  // namespace aic::simulation
