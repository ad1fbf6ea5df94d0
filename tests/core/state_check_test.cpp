// The state check (kenka/state_check.hpp) refuses nothing the core makes: every tick of a
// match with bots that hook and cut, every keyframe of the golden replays (cut lines, wear,
// crossings), and lone flights with and without a wind grid. What it refuses is in
// replay_hostile_test.cpp, one doctored keyframe a problem.
#include "kenka/state_check.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "kenka/bots.hpp"
#include "kenka/replay.hpp"
#include "tests/fixture.hpp"

namespace kenka {
namespace {

TEST(StateCheck, EveryTickOfAMatchPasses) {
  Match m = make_match(test::short_match("pocket", {"chaos", "fighter", "chaos"}, 4.0), test::aero());
  ASSERT_EQ(state_problem(m.model, m.state), "");
  const BotKind kinds[3] = {BotKind::Chaos, BotKind::Fighter, BotKind::Chaos};
  while (!m.state.progress.over) {
    Inputs in;
    for (int i = 0; i < 3; ++i) in.players.push_back(bot_input(kinds[i], m.model, m.state, i, BotSettings{}));
    step(m.model, m.state, in, m.workspace);
    ASSERT_EQ(state_problem(m.model, m.state), "") << "tick " << m.state.tick;
  }
  // The match ran its course: more than a second, ended by a cut line, so the states checked
  // include the fight's (crossings, wear, a cut line's rest).
  EXPECT_GE(m.state.tick, 120u);
  EXPECT_TRUE(std::count(m.state.progress.down.begin(), m.state.progress.down.end(), 1) >= 1);
  EXPECT_TRUE(
      std::any_of(m.state.fliers.begin(), m.state.fliers.end(), [](const FlierState& f) { return f.line_cut; }));
}

TEST(StateCheck, EveryKeyframeOfTheGoldenReplaysPasses) {
  for (const char* name : {"pocket-chaos", "pocket-fighter-flier"}) {
    const Replay r = read_replay(std::string(KENKA_TEST_SOURCE_DIR) + "/replays/" + name + ".kenkarpl");
    std::string arena;
    const Match m = make_match(config_from_text(r.config_text, name, arena), test::aero());
    ASSERT_FALSE(r.keyframes.empty());
    for (const auto& [tick, bytes] : read_contents(r).keyframes) {
      EXPECT_EQ(state_problem(m.model, deserialize_state(bytes, name)), "") << name << " tick " << tick;
    }
  }
}

TEST(StateCheck, LoneFlightsPass) {
  FlyScenario sc;
  sc.design = test::design("yakko");
  sc.seconds = 2.0;
  Flight uniform = make_flight(sc, test::aero());
  test::fly_ticks(sc, uniform, 240);
  EXPECT_EQ(state_problem(uniform.model, uniform.state), "");
  sc.arena = load_arena(test::asset("arenas/pocket.arena"));
  sc.wind_spinup_s = 1.0;
  Flight over = make_flight(sc, test::aero());
  test::fly_ticks(sc, over, 240);
  EXPECT_EQ(state_problem(over.model, over.state), "");
}

}  // namespace
}  // namespace kenka
