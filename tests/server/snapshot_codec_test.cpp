// Snapshots (issue #5, docs/protocol.md): quantised to 2 cm, 5 cm/s and 1/32767 of a unit
// quaternion, a decoded world is within half a unit of the host's; the chains come a few a
// snapshot, in turn, every node of a chain sent or every k-th with its last; a malformed
// snapshot is refused with a message naming what is wrong.
#include "snapshot_codec.hpp"

#include <gtest/gtest.h>

#include "dds_util.hpp"
#include "fixture.hpp"
#include "kenka/match.hpp"

namespace kenka::net {
namespace {

Match pocket() {
  MatchConfig c;
  c.arena = load_arena(resolve_arena_path("pocket"));
  c.wind_spinup_s = 2.0;
  for (const char* bot : {"fighter", "flier", "flier"}) {
    PlayerConfig p;
    p.bot = bot;
    p.line.length_m = 20.0;
    p.line.segments = 20;
    c.players.push_back(p);
  }
  Match m = make_match(c, test::aero());
  Inputs none;
  none.players.resize(3);
  for (int t = 0; t < 240; ++t) step(m.model, m.state, none);
  return m;
}

TEST(SnapshotCodec, TheDecodedWorldIsTheHostsWithinTheQuantisation) {
  Match m = pocket();
  const Vec3 origin = quantisation_origin(m.config.arena.size_m);
  SnapshotBuffers b;
  std::size_t cursor = 0;
  SnapshotSettings ss;
  ss.chains_per_snapshot = 2;
  ss.max_points = 8;
  encode_snapshot("m", origin, m.state, {0, 3, -1}, {true, true, false}, Vec3(5, 0, 0), 99.0, ss, cursor, b);
  const SnapshotView v = decode_snapshot(b.sample, origin, 3);
  EXPECT_EQ(v.tick, m.state.tick);
  for (int i = 0; i < 3; ++i) {
    const FlierState& f = m.state.fliers[i];
    EXPECT_LE((v.kites[i].kite - f.kite.x).cwiseAbs().maxCoeff(), 0.01 + 1e-9);
    EXPECT_LE((v.kites[i].hand - f.hand).cwiseAbs().maxCoeff(), 0.01 + 1e-9);
    EXPECT_LE((v.kites[i].kite_v - f.kite.v).cwiseAbs().maxCoeff(), 0.025 + 1e-9);
    EXPECT_LT(v.kites[i].attitude.angularDistance(f.kite.q), 2e-4);
    EXPECT_NEAR(v.kites[i].line_m, f.line.length_m(), 0.005 + 1e-9);
    EXPECT_NEAR(v.kites[i].tension_n, hand_tension_n(f), 0.005 + 1e-9);
  }
  EXPECT_EQ(v.kites[0].input_age, 0);
  EXPECT_EQ(v.kites[2].input_age, -1);
  EXPECT_FALSE(v.kites[2].connected);
  // Two chains this time: player 0's line, then its first tail; every 3rd node and the last.
  ASSERT_EQ(v.chains.size(), 2u);
  EXPECT_EQ(v.chains[0].player, 0);
  EXPECT_EQ(v.chains[0].chain, 0);
  const ChainState& line = m.state.fliers[0].line;
  EXPECT_EQ(v.chains[0].nodes, static_cast<int>(line.x.size()));
  ASSERT_LE(v.chains[0].points.size(), 8u);
  EXPECT_LE((v.chains[0].points.front() - line.x.front()).norm(), 0.02);
  EXPECT_LE((v.chains[0].points.back() - line.x.back()).norm(), 0.02);
  // The turn moves on: all chains come round.
  const std::size_t chains = chain_order(m.state).size();
  std::size_t seen = 2;
  while (seen < chains) {
    encode_snapshot("m", origin, m.state, {}, {}, Vec3::Zero(), 0.0, ss, cursor, b);
    seen += b.chains.size();
  }
  EXPECT_EQ(cursor, seen % chains);
}

TEST(SnapshotCodec, MalformedSnapshotsAreRefusedNamingTheProblem) {
  Match m = pocket();
  const Vec3 origin = quantisation_origin(m.config.arena.size_m);
  SnapshotBuffers b;
  std::size_t cursor = 0;
  encode_snapshot("m", origin, m.state, {}, {}, Vec3::Zero(), 0.0, SnapshotSettings{}, cursor, b);
  auto error = [&](int players) {
    try {
      decode_snapshot(b.sample, origin, players);
    } catch (const NetError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error(4).find("3 kites for a match of 4 players"), std::string::npos);
  const kenka_net_KiteSnap kept = b.kites[1];
  for (auto& q : b.kites[1].attitude) q = 0;
  EXPECT_NE(error(3).find("kite 1's attitude is not a unit quaternion"), std::string::npos);
  b.kites[1] = kept;
  b.chains[0].points._length = 5;
  EXPECT_NE(error(3).find("in threes"), std::string::npos);
  b.chains[0].points._length = 6;
  b.chains[0].player = 9;
  EXPECT_NE(error(3).find("player 9, who does not exist"), std::string::npos);
}

TEST(SnapshotCodec, PositionsBeyondTheRangeSaturateAndSaySo) {
  Match m = pocket();
  m.state.fliers[1].kite.x = Vec3(1e4, 0, 50);  // a kite blown 10 km off
  const Vec3 origin = quantisation_origin(m.config.arena.size_m);
  SnapshotBuffers b;
  std::size_t cursor = 0;
  encode_snapshot("m", origin, m.state, {}, {}, Vec3::Zero(), 0.0, SnapshotSettings{}, cursor, b);
  const SnapshotView v = decode_snapshot(b.sample, origin, 3);
  EXPECT_TRUE(v.kites[1].saturated);
  EXPECT_FALSE(v.kites[0].saturated);
  EXPECT_NEAR(v.kites[1].kite.x(), origin.x() + 32767 * 0.02, 1e-9);
}

}  // namespace
}  // namespace kenka::net
