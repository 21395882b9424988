#pragma once
// The optional hooks of a closed loop that the run loop (`simulate`, run.hpp) calls. Each loop
// declares the ones it has in `static constexpr LoopHooks kHooks`, and `simulate` calls exactly
// those: a declared hook that is missing or misspelt does not compile, and neither does a loop
// that has a hook it does not declare, or no declaration at all (DeclaresItsHooks, the
// constraint of `simulate`). So a hook cannot be skipped silently, as a projection's clamp
// would be if `after_step` were misspelt and the run loop only asked whether it exists.

#include <concepts>
#include <cstdint>
#include <type_traits>

namespace aic::simulation {

struct LoopHooks {
  bool start = false;        // start(): before the first step, the loop's discrete state reset
  bool before_step = false;  // before_step(step, t, state): a sampled loop's read/update/write
  bool after_step = false;   // after_step(state): after each step's finiteness check
};

// LoopRef: the loop as `simulate` holds it (const or not). Its declaration matches its members.
template <class LoopRef>
concept DeclaresItsHooks = requires {
  { std::remove_const_t<LoopRef>::kHooks } -> std::convertible_to<LoopHooks>;
}
&&(std::remove_const_t<LoopRef>::kHooks.start == requires(LoopRef & loop) { loop.start(); }) &&
    (std::remove_const_t<LoopRef>::kHooks.before_step ==
     requires(LoopRef & loop, typename std::remove_const_t<LoopRef>::State& s) {
       loop.before_step(std::int64_t{0}, 0.0, s);
     }) &&
    (std::remove_const_t<LoopRef>::kHooks.after_step ==
     requires(LoopRef & loop, typename std::remove_const_t<LoopRef>::State& s) {
       loop.after_step(s);
     });

}  // namespace aic::simulation
