// Matches (issue #4): the players on the ground (Box2D), a deterministic world, the rules'
// events, and bots that keep to valid inputs.
#include "kenka/match.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "kenka/bots.hpp"
#include "tests/fixture.hpp"

namespace kenka {
namespace {

MatchConfig two_players(const std::string& a, const std::string& b, std::uint64_t seed) {
  MatchConfig c;
  c.arena = load_arena(test::asset("arenas/meadow.arena"));
  c.seed = seed;
  c.wind_spinup_s = 5.0;
  for (const std::string& bot : {a, b}) {
    PlayerConfig p;
    p.line.length_m = 30.0;
    p.line.segments = 30;
    p.bot = bot;
    c.players.push_back(p);
  }
  return c;
}

// Plays `seconds` of the match with its bots; every tick must be free of engine errors.
void play(Match& m, double seconds, std::vector<MatchEvent>* events = nullptr, bool past_the_end = false) {
  std::vector<BotKind> kinds;
  for (const auto& p : m.config.players) {
    BotKind k;
    ASSERT_TRUE(parse_bot_kind(p.bot, k)) << p.bot;
    kinds.push_back(k);
  }
  BotSettings settings;
  settings.seed = m.config.seed;
  const auto ticks = static_cast<int>(seconds / m.model.dt_s);
  for (int t = 0; t < ticks && (past_the_end || !m.state.progress.over); ++t) {
    Inputs in;
    for (int i = 0; i < static_cast<int>(kinds.size()); ++i)
      in.players.push_back(bot_input(kinds[i], m.model, m.state, i, settings));
    const StepReport r = step(m.model, m.state, in, m.workspace);
    ASSERT_TRUE(r.ok()) << r.errors.front();
    ASSERT_EQ(r.rejected_inputs, 0);
    if (events) events->insert(events->end(), r.events.begin(), r.events.end());
  }
}

TEST(Match, PlayersDoNotOverlapEachOtherOrBuildingsAndKeepToTheirTopSpeed) {
  // Two players run at each other at twice their top speed, and into a building.
  MatchConfig c = two_players("flier", "flier", 1);
  c.arena.buildings.push_back({Vec2(10, 40), Vec2(14, 60), 10.0});
  Match m = make_match(c, test::aero());
  m.state.players[0].x = Vec2(20, 48);
  m.state.players[1].x = Vec2(20, 52);
  const double radius = m.model.ground_players.players[0].radius_m,
               top = m.model.ground_players.players[0].top_speed_m_s;
  for (int t = 0; t < 240; ++t) {
    Inputs in;
    in.players.resize(2);
    in.players[0].walk_m_s = Vec2(-3.0, 12.0).normalized() * 12.0;  // toward the other and the building
    in.players[1].walk_m_s = Vec2(-3.0, -12.0).normalized() * 12.0;
    const StepReport r = step(m.model, m.state, in, m.workspace);
    ASSERT_TRUE(r.ok());
    // Box2D lets bodies overlap by up to its linear slop (0.005 m) while it resolves contacts.
    EXPECT_GT((m.state.players[0].x - m.state.players[1].x).norm(), 2 * radius - 0.011) << "tick " << t;
    for (const PlayerState& p : m.state.players) {
      EXPECT_LE(p.v.norm(), top + 1e-3);
      EXPECT_GT(p.x.x(), 14.0 + radius - 0.011) << "in the building";
    }
  }
}

TEST(Match, BadInputsAreRejectedAndCounted) {
  Match m = make_match(two_players("flier", "flier", 1), test::aero());
  Inputs in;
  in.players.resize(2);
  in.players[0].workspace_m = Vec3(std::nan(""), 0, 0);
  in.players[1].walk_m_s = Vec2(100.0, 0.0);
  const Vec2 before = m.state.players[1].x;
  const StepReport r = step(m.model, m.state, in, m.workspace);
  EXPECT_EQ(r.rejected_inputs, 2);
  EXPECT_LT((m.state.players[1].x - before).norm(), 1e-9);
  EXPECT_TRUE(m.state.players[0].workspace_m.allFinite());
}

TEST(Match, SameMatchSameHashOnOneOrTwoThreads) {
  std::uint64_t hash[2];
  for (int threads = 1; threads <= 2; ++threads) {
    MatchConfig c = two_players("fighter", "flier", 3);
    Match m = make_match(c, test::aero());
    m.model.wind.solver.threads = threads;
    play(m, 10.0);
    hash[threads - 1] = state_hash(m.state);
  }
  EXPECT_EQ(hash[0], hash[1]);
}

TEST(Match, TheRulesAnnounceTheStartAndEndOnTheClock) {
  MatchConfig c = two_players("flier", "flier", 2);
  c.rules.match_s = 12.0;
  Match m = make_match(c, test::aero());
  std::vector<MatchEvent> events;
  play(m, 20.0, &events);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.front().kind, EventKind::Start);
  EXPECT_EQ(events.back().kind, EventKind::End);
  EXPECT_NEAR(events.back().tick * m.model.dt_s, 12.0, 0.02);
  EXPECT_TRUE(m.state.progress.over);
  // Both kites still flying at the end: each scores for being among the last flying? Only
  // when one kite (or team) is left; here two are, so nobody does.
  EXPECT_EQ(m.state.progress.score[0], 0.0);
}

TEST(Match, ChaosBotsSendOnlyValidInputsAndBreakNothing) {
  // A short run for every build; the ten minutes issue #4 asks for are the trial
  // ChaosTrial.TenMinutesOfChaosBreakNothing (tests/trials/, release only).
  MatchConfig c = two_players("chaos", "chaos", 5);
  c.players.push_back(c.players[0]);
  c.rules.match_s = 600.0;
  Match m = make_match(c, test::aero());
  play(m, 30.0, nullptr, true);  // on past kites down and the match's end
  for (const FlierState& f : m.state.fliers) EXPECT_LT(max_strain(f.line), test::kMaxLineStrain);
}

// The report's strain (what a retry and a host's log go by) must be each line's as the tick
// leaves it, whatever moved the lines after their projection (contacts, the ground), on ticks
// with contacts and without, until the first cut or kite down changes the lines after the report.
TEST(Match, TheReportedStrainIsTheLinesAsTheTickLeavesIt) {
  MatchConfig c = two_players("fighter", "flier", 2);
  c.players.push_back(c.players[0]);
  c.players.push_back(c.players[1]);
  Match m = make_match(c, test::aero());
  std::vector<BotKind> kinds = {BotKind::Fighter, BotKind::Flier, BotKind::Fighter, BotKind::Flier};
  BotSettings settings;
  int with_contacts = 0, without = 0;
  for (int t = 0; t < 3600; ++t) {
    Inputs in;
    for (int i = 0; i < 4; ++i) in.players.push_back(bot_input(kinds[i], m.model, m.state, i, settings));
    const StepReport r = step(m.model, m.state, in, m.workspace);
    ASSERT_TRUE(r.ok()) << r.errors.front();
    bool changed = false;
    for (const MatchEvent& e : r.events) changed = changed || e.kind == EventKind::Cut || e.kind == EventKind::KiteDown;
    if (changed) break;
    double worst = 0.0;
    for (const FlierState& f : m.state.fliers) worst = std::max(worst, max_strain(f.line));
    ASSERT_EQ(r.max_line_strain, worst) << "tick " << t;
    (r.line_contacts + r.kite_contacts > 0 ? with_contacts : without) += 1;
  }
  EXPECT_GT(with_contacts, 0) << "the fighters should have met the others' lines";
  EXPECT_GT(without, 0);
}

}  // namespace
}  // namespace kenka
