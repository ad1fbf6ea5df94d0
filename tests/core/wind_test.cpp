// The wind's own step in the tick (step/advance_wind.cpp): computed ahead on a thread of its own
// (WindModel::run_ahead), it must give the state it gives in place, to the bit, whatever is
// done to the state between the ticks.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "kenka/bots.hpp"
#include "kenka/match.hpp"
#include "tests/fixture.hpp"

namespace kenka {
namespace {

Match gusty_match(std::uint64_t seed, bool ahead) {
  MatchConfig c;
  c.arena = load_arena(test::asset("arenas/meadow.arena"));
  c.seed = seed;
  c.wind_spinup_s = 2.0;
  c.gustiness = 0.2;
  for (const char* bot : {"fighter", "flier"}) {
    PlayerConfig p;
    p.line.length_m = 30.0;
    p.line.segments = 30;
    p.bot = bot;
    c.players.push_back(p);
  }
  Match m = make_match(c, test::aero());
  m.model.wind.run_ahead = ahead;
  return m;
}

// Steps `ticks` ticks with the bots; every tick must be free of engine errors. Returns the
// state hash after each; `from_ahead` counts the wind steps taken from the step computed ahead.
std::vector<std::uint64_t> play(Match& m, int ticks, int* from_ahead = nullptr) {
  std::vector<std::uint64_t> hashes;
  BotSettings settings;
  settings.seed = m.config.seed;
  for (int t = 0; t < ticks; ++t) {
    Inputs in;
    for (int i = 0; i < static_cast<int>(m.config.players.size()); ++i) {
      BotKind k;
      EXPECT_TRUE(parse_bot_kind(m.config.players[i].bot, k));
      in.players.push_back(bot_input(k, m.model, m.state, i, settings));
    }
    const StepReport r = step(m.model, m.state, in, m.workspace);
    EXPECT_TRUE(r.ok()) << r.errors.front();
    if (from_ahead) *from_ahead += r.wind_from_ahead;
    hashes.push_back(state_hash(m.state));
  }
  return hashes;
}

TEST(WindAhead, TheWindComputedAheadGivesTheStateOfTheWindInPlace) {
  Match in_place = gusty_match(5, false), ahead = gusty_match(5, true);
  const int ticks = 25 * in_place.model.wind.ticks_per_step + 5;  // 25 wind steps
  int used_in_place = 0, used_ahead = 0;
  const std::vector<std::uint64_t> a = play(in_place, ticks, &used_in_place), b = play(ahead, ticks, &used_ahead);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t t = 0; t < a.size(); ++t) ASSERT_EQ(a[t], b[t]) << "tick " << t;
  EXPECT_GT(ahead.state.wind.steps, 20u);
  // Every wind step but the first (nothing was computed ahead of it) came from the worker.
  EXPECT_EQ(used_in_place, 0);
  EXPECT_EQ(used_ahead, 25);
}

// kenka serve's way (issue #36): the worker at SCHED_IDLE, on a machine kept busy by a thread
// of the same match's priority beside it on every core; it still hands every step over, and
// the states are the in-place ones to the bit.
TEST(WindAhead, TheWindInIdleTimeGivesTheSameStateAndIsStillTaken) {
  Match in_place = gusty_match(6, false), idle = gusty_match(6, true);
  idle.model.wind.ahead_in_idle_time = true;
  std::atomic<bool> stop{false};
  std::vector<std::thread> busy;
  for (unsigned i = 0; i < std::max(1u, std::thread::hardware_concurrency()); ++i)
    busy.emplace_back([&] {
      while (!stop.load()) std::this_thread::sleep_for(std::chrono::microseconds(200));  // wakes often
    });
  const int ticks = 10 * in_place.model.wind.ticks_per_step + 5;
  int used = 0;
  const std::vector<std::uint64_t> a = play(in_place, ticks), b = play(idle, ticks, &used);
  stop.store(true);
  for (std::thread& t : busy) t.join();
  EXPECT_EQ(a, b);
  EXPECT_EQ(used, 10);
}

// A state rewound to an earlier tick (a snapshot restored), and two matches stepped in turn on
// the same thread: the step computed ahead is for another wind and must not be used.
TEST(WindAhead, ARewoundStateAndTwoMatchesInTurnGetTheirOwnWind) {
  const int every = gusty_match(1, false).model.wind.ticks_per_step;
  Match reference_a = gusty_match(1, false), reference_b = gusty_match(2, false);
  const std::vector<std::uint64_t> ref_a = play(reference_a, 10 * every), ref_b = play(reference_b, 10 * every);

  Match a = gusty_match(1, true), b = gusty_match(2, true);
  std::vector<std::uint64_t> got_a, got_b;
  for (int t = 0; t < 10 * every; t += every / 2) {  // half a wind period each in turn
    for (std::uint64_t h : play(a, every / 2)) got_a.push_back(h);
    for (std::uint64_t h : play(b, every / 2)) got_b.push_back(h);
  }
  EXPECT_EQ(got_a, ref_a);
  EXPECT_EQ(got_b, ref_b);

  // Rewind a to tick 3 wind periods + 1 and play it on again.
  Match rewound = gusty_match(1, true);
  play(rewound, 3 * every + 1);
  const State saved = rewound.state;
  play(rewound, 4 * every);
  rewound.state = saved;
  // The first wind step after the rewind is stepped in place (the one ahead was for tick 7
  // wind periods), the rest come from the worker again.
  int used_ahead = 0;
  const std::vector<std::uint64_t> first = play(rewound, every, &used_ahead);
  EXPECT_EQ(used_ahead, 0);
  const std::vector<std::uint64_t> rest = play(rewound, 6 * every - 1, &used_ahead);
  EXPECT_EQ(used_ahead, 5);
  std::vector<std::uint64_t> again = first;
  again.insert(again.end(), rest.begin(), rest.end());
  const std::vector<std::uint64_t> expected(ref_a.begin() + 3 * every + 1, ref_a.end());
  EXPECT_EQ(again, expected);
}

}  // namespace
}  // namespace kenka
