// The run loop calls the hooks a loop declares (loop_hooks.hpp), and refuses at compile time a
// loop whose declaration disagrees with its members: a misspelt `after_step` (the projection's
// clamp) is an error, not a hook silently skipped. Each check is a static_assert, so this file
// does not compile if one fails; the tests below only report that it compiled.
#include <gtest/gtest.h>

#include <cstdint>

#include "aic/model/planar2r.hpp"
#include "aic/simulation/run.hpp"

namespace {

using namespace aic;
using Arm = model::Planar2R;
using Loop = simulation::ClosedLoop<Arm>;
using Sampled = simulation::SampledLoop<Arm>;
using simulation::DeclaresItsHooks;
using simulation::LoopHooks;

// Loops with the types the run loop's constraints read and nothing but their hooks (the
// constraints are all that these checks instantiate).
template <LoopHooks Hooks>
struct Fake {
  using ArmModel = Arm;
  using State = Loop::State;
  using Signals = Loop::Signals;
  static constexpr LoopHooks kHooks = Hooks;
};
// A clamp after each step, declared and spelt right.
struct RightAfterStep : Fake<LoopHooks{.after_step = true}> {
  void after_step(State&) const {}
};
// Declared, but the member is misspelt.
struct MisspeltAfterStep : Fake<LoopHooks{.after_step = true}> {
  void after_stpe(State&) const {}
};
// The member is right, the declaration missing.
struct UndeclaredAfterStep : Fake<LoopHooks{}> {
  void after_step(State&) const {}
};
// No declaration at all.
struct Undeclared {
  using State = Loop::State;
  using Signals = Loop::Signals;
  void after_step(State&) const {}
};
// A start hook it does not declare.
struct UndeclaredStart : Fake<LoopHooks{.after_step = true}> {
  void after_step(State&) const {}
  void start() {}
};
// A sample hook it declares and lacks.
struct MissingBeforeStep : Fake<LoopHooks{.before_step = true}> {};

struct Observer {
  void sample(const Loop::State&, const Loop::Signals&) {}
  void progress(double) {}
};

template <class L>
concept Simulatable = requires(L& loop, Loop::State s, simulation::RunOptions o, Observer obs) {
  simulation::simulate(loop, s, o, obs);
};

// The shipped loops declare exactly the hooks they have, const or not.
static_assert(DeclaresItsHooks<Loop>);
static_assert(DeclaresItsHooks<const Loop>);
static_assert(DeclaresItsHooks<Sampled>);
static_assert(Loop::kHooks.after_step && !Loop::kHooks.before_step && !Loop::kHooks.start);
static_assert(Sampled::kHooks.start && Sampled::kHooks.before_step && !Sampled::kHooks.after_step);
static_assert(Simulatable<Loop> && Simulatable<const Loop> && Simulatable<Sampled>);
// A correct declaration is accepted, so the refusals below are the declarations'.
static_assert(DeclaresItsHooks<RightAfterStep> && Simulatable<RightAfterStep>);
// The refusals: by the concept, and so by simulate.
static_assert(!DeclaresItsHooks<MisspeltAfterStep> && !Simulatable<MisspeltAfterStep>);
static_assert(!DeclaresItsHooks<UndeclaredAfterStep> && !Simulatable<UndeclaredAfterStep>);
static_assert(!DeclaresItsHooks<Undeclared> && !Simulatable<Undeclared>);
static_assert(!DeclaresItsHooks<UndeclaredStart> && !Simulatable<UndeclaredStart>);
static_assert(!DeclaresItsHooks<MissingBeforeStep> && !Simulatable<MissingBeforeStep>);

TEST(LoopHooks, TheCompileTimeChecksOfThisFileHold) {
  // The static_asserts above are the test; at run time the declarations are what they say.
  EXPECT_TRUE(Loop::kHooks.after_step);
  EXPECT_TRUE(Sampled::kHooks.start);
}

}  // namespace
