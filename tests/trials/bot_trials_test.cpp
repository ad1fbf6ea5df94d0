// The bots' trials (issue #4): whole seeded matches, minutes of match time each, so they carry
// the ctest label `trials` and the sanitizer preset leaves them out (they would take an hour
// there); the release preset runs them. Each match fails on any engine error.
#include <gtest/gtest.h>

#include <algorithm>

#include "kenka/bots.hpp"
#include "kenka/match.hpp"
#include "tests/fixture.hpp"

namespace kenka {
namespace {

MatchConfig trial(const std::vector<std::string>& bots, std::uint64_t seed, double seconds) {
  MatchConfig c;
  c.arena = load_arena(test::asset("arenas/meadow.arena"));
  c.seed = seed;
  c.gustiness = 0.15;  // open country near the ground, sigma_u / U ~0.15-0.2
  c.rules.match_s = seconds;
  for (const std::string& bot : bots) {
    PlayerConfig p;
    p.bot = bot;
    p.line.length_m = 50.0;
    p.line.segments = 50;
    c.players.push_back(p);
  }
  return c;
}

class FlierTrial : public testing::TestWithParam<int> {};

TEST_P(FlierTrial, TheFlierKeepsItsKiteAloftThroughTheGusts) {
  // Two fliers, a 3-minute match in gusty wind: each kite must be up (not down, its centre more
  // than 5 m above the ground) at least 95 % of the ticks.
  Match m = make_match(trial({"flier", "flier"}, static_cast<std::uint64_t>(GetParam()), 180.0), test::aero());
  long up[2] = {0, 0}, ticks = 0;
  while (!m.state.progress.over) {
    Inputs in;
    for (int i = 0; i < 2; ++i) in.players.push_back(bot_input(BotKind::Flier, m.model, m.state, i, BotSettings{}));
    const StepReport r = step(m.model, m.state, in, m.workspace);
    ASSERT_TRUE(r.ok()) << r.errors.front();
    ++ticks;
    for (int i = 0; i < 2; ++i) up[i] += !m.state.progress.down[i] && m.state.fliers[i].kite.x.z() > 5.0;
  }
  for (int i = 0; i < 2; ++i) EXPECT_GE(up[i], 0.95 * ticks) << "flier " << i << " seed " << GetParam();
}
INSTANTIATE_TEST_SUITE_P(TenSeeds, FlierTrial, testing::Range(1, 11));

TEST(FighterTrial, AFighterCutsAFlierInSixOfTenMatches) {
  // A fighter with a glass-coated line against a flier with a plain one, ten seeded 3-minute
  // matches: the flier's line must be cut, by the fighter, in at least six.
  int cuts = 0;
  std::string log;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    MatchConfig c = trial({"fighter", "flier"}, seed, 180.0);
    c.players[0].line.abrasiveness = 1.0;
    c.players[1].line.abrasiveness = 0.0;
    Match m = make_match(c, test::aero());
    BotSettings settings;
    bool cut = false;
    while (!m.state.progress.over) {
      Inputs in;
      in.players.push_back(bot_input(BotKind::Fighter, m.model, m.state, 0, settings));
      in.players.push_back(bot_input(BotKind::Flier, m.model, m.state, 1, settings));
      const StepReport r = step(m.model, m.state, in, m.workspace);
      ASSERT_TRUE(r.ok()) << r.errors.front();
      for (const MatchEvent& e : r.events) cut = cut || (e.kind == EventKind::Cut && e.player == 1 && e.other == 0);
    }
    cuts += cut;
    log += " " + std::to_string(seed) + (cut ? ":cut" : ":-");
  }
  RecordProperty("flier_cut_in", log);
  EXPECT_GE(cuts, 6) << log;
}

TEST(StandardMatchTrial, ItsFirstHundredSecondsStayWithinTheStepsBudget) {
  // The benchmark's match (match.hpp) at 8 kites, for two things it once spent most of its
  // time on. A flier is cut in its first seconds and its kite and line come down; lying
  // crumpled on the ground, a segment of the line stayed stretched at 1.75e-4 (over the line's
  // 1e-6 tolerance), its row held at its bound by the solve, and each of the flier's
  // projections ran all twelve iterations from the match's 90th second on without moving it:
  // 48 a tick (the substep's own and the ground's, two substeps). An iteration that starts as
  // stretched as the one before ends them (fast_projection.cpp): over seconds 90-100 the fliers
  // down with a cut line may not average half that budget. And from the 70th second five lines
  // hang hooked round each other; the projection and the contacts taken in turn left them
  // stretched 5-8e-3 after every round, and 883 of the 1200 ticks of seconds 80-90 were run
  // again with finer substeps (2134 of the 3600 of seconds 70-100). The rounds' joint step of
  // the lines and their contacts (joint_projection.cpp) takes them back within the retries'
  // bound: over seconds 70-100 at most one tick in twenty may be run again. Every line stays
  // within the 1 % it is held to (issue #2).
  Match m = make_match(standard_match(8, 1), test::aero());
  m.model.wind.solver.threads = 1;
  std::vector<BotKind> kinds;
  for (const PlayerConfig& p : m.config.players) {
    BotKind k;
    ASSERT_TRUE(parse_bot_kind(p.bot, k));
    kinds.push_back(k);
  }
  const BotSettings settings;
  std::vector<long> iterations(kinds.size(), 0);
  std::vector<std::uint8_t> down_and_cut(kinds.size(), 0);
  long ticks = 0, tangle_ticks = 0, refined = 0;
  double worst = 0.0;
  for (int t = 0; t < 100 * 120; ++t) {
    if (t == 90 * 120) {
      for (std::size_t i = 0; i < kinds.size(); ++i) {
        down_and_cut[i] = m.state.fliers[i].line_cut && m.state.progress.down[i];
      }
    }
    Inputs in;
    for (std::size_t i = 0; i < kinds.size(); ++i) {
      in.players.push_back(bot_input(kinds[i], m.model, m.state, static_cast<int>(i), settings));
    }
    const StepReport r = step(m.model, m.state, in, m.workspace);
    ASSERT_TRUE(r.ok()) << r.errors.front();
    ASSERT_EQ(r.projection_iterations.size(), kinds.size());
    if (t < 70 * 120) continue;
    ++tangle_ticks;
    refined += r.refined_ticks > 0 ? 1 : 0;
    worst = std::max(worst, r.max_line_strain);
    if (t < 90 * 120) continue;
    ++ticks;
    for (std::size_t i = 0; i < kinds.size(); ++i) iterations[i] += r.projection_iterations[i];
  }
  // The fliers cut and down by then, whose lines lie on the ground: the situation the first
  // half is for (those still flying project again in the contacts' rounds and their ticks'
  // retries).
  ASSERT_GE(std::count(down_and_cut.begin(), down_and_cut.end(), 1), 1);
  const int budget = m.model.projection.max_iterations * 2 * m.model.substeps;  // two projections a substep
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    if (!down_and_cut[i]) continue;
    EXPECT_LT(static_cast<double>(iterations[i]) / ticks, 0.5 * budget) << "flier " << i;
  }
  EXPECT_LE(refined, tangle_ticks / 20) << "ticks run again over seconds 70-100";
  EXPECT_LE(worst, 1e-2);
}

TEST(ChaosTrial, TenMinutesOfChaosBreakNothing) {
  // Three chaos bots and a flier for 10 minutes of match time (on past kites down and the
  // match's end): no engine error, no non-finite number, every line within its strain bound.
  Match m = make_match(trial({"chaos", "chaos", "chaos", "flier"}, 11, 600.0), test::aero());
  BotSettings settings;
  settings.seed = 11;
  const BotKind kinds[4] = {BotKind::Chaos, BotKind::Chaos, BotKind::Chaos, BotKind::Flier};
  const auto ticks = static_cast<int>(600.0 / m.model.dt_s);
  for (int t = 0; t < ticks; ++t) {
    Inputs in;
    for (int i = 0; i < 4; ++i) in.players.push_back(bot_input(kinds[i], m.model, m.state, i, settings));
    const StepReport r = step(m.model, m.state, in, m.workspace);
    ASSERT_TRUE(r.ok()) << r.errors.front();
    ASSERT_EQ(r.rejected_inputs, 0) << "a chaos bot sent an invalid input at tick " << t;
    ASSERT_LT(r.max_line_strain, test::kMaxLineStrain) << "tick " << t;
  }
  for (const FlierState& f : m.state.fliers) {
    EXPECT_TRUE(f.kite.x.allFinite());
    for (const Vec3& p : f.line.x) ASSERT_TRUE(p.allFinite());
  }
}

}  // namespace
}  // namespace kenka
