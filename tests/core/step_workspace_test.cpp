// The step's workspace (step_workspace.hpp): what it holds is scratch, never state. A fresh
// workspace every tick, one workspace shared by two matches stepped in turn, and a copied match
// all give the bits of a match stepped in its own workspace; and once the buffers have grown, a
// tick allocates nothing but its report.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "kenka/bots.hpp"
#include "kenka/match.hpp"
#include "tests/fixture.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

// Counts the allocations made while g_counting is set (the whole test binary allocates through
// these; they only count). Not under AddressSanitizer, whose own operator new checks every
// delete against its new for the whole binary: there the count is not taken.
#if defined(__SANITIZE_ADDRESS__)
#define KENKA_COUNTS_ALLOCATIONS 0
#else
#define KENKA_COUNTS_ALLOCATIONS 1
void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
#endif

namespace kenka {
namespace {

// Two bots on the meadow with its wind grid, the contacts and the rules: every stage runs.
Match small_match(std::uint64_t seed) {
  MatchConfig c = standard_match(2, seed);
  c.rules.match_s = 600.0;
  return make_match(c, test::aero());
}

Inputs bots(const Match& m) {
  Inputs in;
  BotSettings settings;
  settings.seed = m.config.seed;
  for (int i = 0; i < static_cast<int>(m.config.players.size()); ++i) {
    BotKind k;
    parse_bot_kind(m.config.players[i].bot, k);
    in.players.push_back(bot_input(k, m.model, m.state, i, settings));
  }
  return in;
}

void run(Match& m, StepWorkspace& ws, int ticks) {
  for (int t = 0; t < ticks; ++t) {
    const StepReport r = step(m.model, m.state, bots(m), ws);
    ASSERT_TRUE(r.ok()) << r.errors.front();
  }
}

constexpr int kTicks = 360;  // 3 s: the wind steps 90 times, the kites launch

TEST(StepWorkspace, AFreshWorkspaceEveryTickGivesTheSameBits) {
  Match held = small_match(1);
  Match fresh = held;  // a copy: its workspace is its own, empty
  run(held, held.workspace, kTicks);
  for (int t = 0; t < kTicks; ++t) {
    const StepReport r = step(fresh.model, fresh.state, bots(fresh));  // a workspace made for the tick
    ASSERT_TRUE(r.ok()) << r.errors.front();
  }
  EXPECT_EQ(state_hash(held.state), state_hash(fresh.state));
}

TEST(StepWorkspace, OneWorkspaceServesTwoMatchesInTurn) {
  Match a = small_match(1), b = small_match(2);
  Match a_shared = a, b_shared = b;
  run(a, a.workspace, kTicks);
  run(b, b.workspace, kTicks);
  ASSERT_NE(state_hash(a.state), state_hash(b.state));
  StepWorkspace shared;  // the caches and the wind's worker see the two matches alternate
  for (int t = 0; t < kTicks; ++t) {
    run(a_shared, shared, 1);
    run(b_shared, shared, 1);
  }
  EXPECT_EQ(state_hash(a.state), state_hash(a_shared.state));
  EXPECT_EQ(state_hash(b.state), state_hash(b_shared.state));
}

TEST(StepWorkspace, ACopiedMatchStepsApartFromItsOriginal) {
  Match m = small_match(3);
  run(m, m.workspace, 120);
  Match copy = m;
  run(m, m.workspace, 120);
  run(copy, copy.workspace, 120);
  EXPECT_EQ(state_hash(m.state), state_hash(copy.state));
}

// What a flight's tick allocates once its buffers have grown: the report's per-flier list of
// projection iterations (the report is the caller's, one a tick) and nothing else. (The fliers'
// wear records had been set aside in a vector of the tick's own.)
TEST(StepWorkspace, AFlightsTickAllocatesOnlyItsReport) {
  if (!KENKA_COUNTS_ALLOCATIONS) GTEST_SKIP() << "AddressSanitizer replaces operator new: allocations not counted";
  FlyScenario sc;
  sc.design = test::design("rokkaku");  // bowed spars and tails: every stage of a flier
  sc.seed = 3;
  Flight f = make_flight(sc, test::aero());
  test::fly_ticks(sc, f, 600);
  long worst = 0;
  for (int t = 0; t < 240; ++t) {
    const Inputs in = fly_inputs(sc, f, f.state.tick);
    g_allocations = 0;
    g_counting = true;
    const StepReport r = step(f.model, f.state, in, f.workspace);
    g_counting = false;
    ASSERT_TRUE(r.ok());
    worst = std::max(worst, g_allocations.load());
  }
  EXPECT_LE(worst, 1) << "allocations in one tick";
}

}  // namespace
}  // namespace kenka
