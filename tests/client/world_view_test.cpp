// The client's world (issue #5): rebuilt from the announced config, filled from snapshots; an
// older snapshot than the last is ignored, a malformed one refused without changing anything;
// between two snapshots a kite is interpolated (halfway: the midpoint, and the slerp of the
// attitudes).
#include "client/world_view.hpp"

#include <gtest/gtest.h>

#include "kenka/replay.hpp"
#include "tests/fixture.hpp"

namespace kenka::client {
namespace {

// Two players on the pocket arena with 20 m lines; an empty bot name is a person.
MatchConfig two_players(const char* first, const char* second) {
  MatchConfig c;
  c.arena = load_arena(resolve_arena_path("pocket"));
  c.wind_spinup_s = 2.0;
  for (const char* bot : {first, second}) {
    PlayerConfig p;
    p.bot = bot;
    p.name = *bot ? "bot" : "a person";
    p.line.length_m = 20.0;
    p.line.segments = 20;
    c.players.push_back(p);
  }
  return c;
}

TEST(WorldView, FollowsTheSnapshotsAndInterpolatesBetweenThem) {
  const MatchConfig c = two_players("flier", "");
  Match host = make_match(c, test::aero());
  WorldView view(config_to_text(c, "pocket"), test::aero());
  ASSERT_EQ(view.players(), 2);
  const Vec3 origin = net::quantisation_origin(c.arena.size_m);
  net::SnapshotBuffers b;
  net::SnapshotPlan ss;  // every kite and chain each time
  ss.kites = {0, 1};
  Inputs none;
  none.players.resize(2);
  for (int t = 0; t < 120; ++t) step(host.model, host.state, none, host.workspace);
  ss.chains = net::chain_order(host.state);
  net::encode_snapshot("m", origin, host.state, {}, {}, Vec3::Zero(), 0.0, ss, b);
  EXPECT_EQ(view.apply(b.sample), "");
  const Vec3 a = host.state.fliers[0].kite.x;
  const std::uint64_t ta = host.state.tick;
  kenka_net_Snapshot old = b.sample;
  for (int t = 0; t < 12; ++t) step(host.model, host.state, none, host.workspace);
  net::encode_snapshot("m", origin, host.state, {}, {}, Vec3::Zero(), 0.0, ss, b);
  EXPECT_EQ(view.apply(b.sample), "");
  const Vec3 bpos = host.state.fliers[0].kite.x;
  EXPECT_EQ(view.state().tick, host.state.tick);
  EXPECT_LE((view.state().fliers[0].kite.x - bpos).norm(), 0.02);
  EXPECT_LE((view.state().fliers[1].line.x.back() - host.state.fliers[1].line.x.back()).norm(), 0.02);
  EXPECT_NEAR(view.state().fliers[1].line.length_m(), host.state.fliers[1].line.length_m(), 0.01);
  const net::KiteView mid = view.kite_at(0, 0.5 * (ta + host.state.tick));
  EXPECT_LE((mid.kite - 0.5 * (a + bpos)).norm(), 0.02);
  // An overtaken snapshot changes nothing; a malformed one is refused by name.
  (void)old;
  b.sample.tick -= 6;
  EXPECT_EQ(view.apply(b.sample), "");
  EXPECT_EQ(view.state().tick, host.state.tick);
  b.sample.tick += 20;
  b.kites[1].player = 0;
  EXPECT_NE(view.apply(b.sample).find("kites out of order"), std::string::npos);
  EXPECT_EQ(view.state().tick, host.state.tick);
}

// The client's world never steps, so nothing but the snapshots sizes the rules' per-player
// records: a score and a kite down sent by the host must show (they stayed 0 on the
// spectator's HUD while the host had scored a cut, issue #32).
TEST(WorldView, TheHostsScoreAndAKiteDownShowThoughTheClientNeverSteps) {
  const MatchConfig c = two_players("flier", "");
  Match host = make_match(c, test::aero());
  WorldView view(config_to_text(c, "pocket"), test::aero());
  ASSERT_TRUE(view.state().progress.score.empty()) << "the premise: a fresh world has no score yet";
  Inputs none;
  none.players.resize(2);
  for (int t = 0; t < 12; ++t) step(host.model, host.state, none, host.workspace);
  host.state.progress.score = {0.0, 2.5};  // as the rules leave them after a cut
  host.state.progress.down = {1, 0};
  net::SnapshotBuffers b;
  net::SnapshotPlan ss;
  ss.kites = {0, 1};
  net::encode_snapshot("m", net::quantisation_origin(c.arena.size_m), host.state, {}, {}, Vec3::Zero(), 0.0, ss, b);
  ASSERT_EQ(view.apply(b.sample), "");
  ASSERT_EQ(view.state().progress.score.size(), 2u);
  EXPECT_DOUBLE_EQ(view.state().progress.score[1], 2.5);
  EXPECT_DOUBLE_EQ(view.state().progress.score[0], 0.0);
  ASSERT_EQ(view.state().progress.down.size(), 2u);
  EXPECT_EQ(view.state().progress.down[0], 1);
  EXPECT_EQ(view.state().progress.down[1], 0);
}

// A player who joins after the config was announced is named by the host's joined event; the
// HUD reads the names from the world's config.
TEST(WorldView, AJoinedEventNamesThePlayerInTheWorldsConfig) {
  WorldView view(config_to_text(two_players("flier", ""), "pocket"), test::aero());
  view.name_player(1, "alice");
  EXPECT_EQ(view.config().players[1].name, "alice");
  EXPECT_EQ(view.model().ground_players.players[1].name, "alice");
  view.name_player(7, "nobody");  // out of range: ignored
  view.name_player(-1, "nobody");
  view.name_player(0, "");
  EXPECT_EQ(view.config().players[0].name, "bot");
}

TEST(WorldView, AKiteMissingFromASnapshotKeepsItsLastAndInterpolatesBetweenItsOwnSamples) {
  // A player's stream (docs/protocol.md) has its own kite in every snapshot, another's now and
  // then: that one is drawn from its own last two samples, not from snapshots it was not in.
  const MatchConfig c = two_players("flier", "flier");
  Match host = make_match(c, test::aero());
  WorldView view(config_to_text(c, "pocket"), test::aero());
  const Vec3 origin = net::quantisation_origin(c.arena.size_m);
  net::SnapshotBuffers b;
  Inputs none;
  none.players.resize(2);
  auto send = [&](std::vector<int> kites) {
    net::SnapshotPlan p;
    p.kites = std::move(kites);
    p.score = false;
    net::encode_snapshot("m", origin, host.state, {}, {}, Vec3::Zero(), 0.0, p, b);
    EXPECT_EQ(view.apply(b.sample), "");
  };
  for (int t = 0; t < 120; ++t) step(host.model, host.state, none, host.workspace);
  send({0, 1});
  const std::uint64_t t1 = host.state.tick;
  const Vec3 k1a = host.state.fliers[1].kite.x;
  for (int round = 0; round < 3; ++round) {
    for (int t = 0; t < 2; ++t) step(host.model, host.state, none, host.workspace);
    send({0});
  }
  EXPECT_EQ(view.kite_tick(1), t1);
  EXPECT_LE((view.state().fliers[1].kite.x - k1a).norm(), 0.02);  // held where it was last sent
  EXPECT_LE((view.state().fliers[0].kite.x - host.state.fliers[0].kite.x).norm(), 0.02);
  for (int t = 0; t < 2; ++t) step(host.model, host.state, none, host.workspace);
  send({0, 1});
  const Vec3 k1b = host.state.fliers[1].kite.x;
  const double mid = 0.5 * static_cast<double>(t1 + host.state.tick);
  EXPECT_LE((view.kite_at(1, mid).kite - 0.5 * (k1a + k1b)).norm(), 0.02);
  EXPECT_EQ(view.kite(1).player, 1);
}

}  // namespace
}  // namespace kenka::client
