// The client's world (issue #5): rebuilt from the announced config, filled from snapshots; an
// older snapshot than the last is ignored, a malformed one refused without changing anything;
// between two snapshots a kite is interpolated (halfway: the midpoint, and the slerp of the
// attitudes).
#include "world_view.hpp"

#include <gtest/gtest.h>

#include "fixture.hpp"
#include "kenka/replay.hpp"

namespace kenka::net {
namespace {

TEST(WorldView, FollowsTheSnapshotsAndInterpolatesBetweenThem) {
  MatchConfig c;
  c.arena = load_arena(resolve_arena_path("pocket"));
  c.wind_spinup_s = 2.0;
  for (const char* bot : {"flier", ""}) {
    PlayerConfig p;
    p.bot = bot;
    p.name = *bot ? "bot" : "a person";
    p.line.length_m = 20.0;
    p.line.segments = 20;
    c.players.push_back(p);
  }
  Match host = make_match(c, test::aero());
  WorldView view(config_to_text(c, "pocket"), test::aero());
  ASSERT_EQ(view.players(), 2);
  const Vec3 origin = quantisation_origin(c.arena.size_m);
  SnapshotBuffers b;
  std::size_t cursor = 0;
  SnapshotSettings ss;
  ss.chains_per_snapshot = 16;  // every chain each time
  Inputs none;
  none.players.resize(2);
  for (int t = 0; t < 120; ++t) step(host.model, host.state, none);
  encode_snapshot("m", origin, host.state, {}, {}, Vec3::Zero(), 0.0, ss, cursor, b);
  EXPECT_EQ(view.apply(b.sample), "");
  const Vec3 a = host.state.fliers[0].kite.x;
  const std::uint64_t ta = host.state.tick;
  kenka_net_Snapshot old = b.sample;
  for (int t = 0; t < 12; ++t) step(host.model, host.state, none);
  encode_snapshot("m", origin, host.state, {}, {}, Vec3::Zero(), 0.0, ss, cursor, b);
  EXPECT_EQ(view.apply(b.sample), "");
  const Vec3 bpos = host.state.fliers[0].kite.x;
  EXPECT_EQ(view.state().tick, host.state.tick);
  EXPECT_LE((view.state().fliers[0].kite.x - bpos).norm(), 0.02);
  EXPECT_LE((view.state().fliers[1].line.x.back() - host.state.fliers[1].line.x.back()).norm(), 0.02);
  EXPECT_NEAR(view.state().fliers[1].line.length_m(), host.state.fliers[1].line.length_m(), 0.01);
  const KiteView mid = view.kite_at(0, 0.5 * (ta + host.state.tick));
  EXPECT_LE((mid.kite - 0.5 * (a + bpos)).norm(), 0.02);
  // An overtaken snapshot changes nothing; a malformed one is refused by name.
  (void)old;
  b.sample.tick -= 6;
  EXPECT_EQ(view.apply(b.sample), "");
  EXPECT_EQ(view.state().tick, host.state.tick);
  b.sample.tick += 20;
  b.sample.kites._length = 1;
  EXPECT_NE(view.apply(b.sample).find("1 kites for a match of 2 players"), std::string::npos);
  EXPECT_EQ(view.state().tick, host.state.tick);
}

}  // namespace
}  // namespace kenka::net
