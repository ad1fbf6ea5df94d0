// Snapshots (issue #5, docs/protocol.md): quantised to 2 cm, 5 cm/s and a unit quaternion's
// smallest three in 1/(32767 sqrt 2) (Fiedler, "Snapshot Compression", gafferongames.com 2015),
// a decoded world is within half a unit of the host's; a chain's sent nodes (every k-th and the
// last) come back within half its offsets' unit of where they are; the byte count is CDR's, as
// DDS serialises it; a malformed snapshot is refused with a message naming what is wrong.
#include "protocol/snapshot_codec.hpp"

#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>

#include <cstring>
#include <type_traits>

#include "kenka/match.hpp"
#include "protocol/dds_util.hpp"
#include "protocol/topics.hpp"
#include "tests/fixture.hpp"

namespace kenka::net {
namespace {

// The size Cyclone gives a snapshot it serialised: written and taken back as CDR within one
// participant (local delivery; nothing leaves the process), on a domain no test host uses.
template <typename T>
std::size_t cdr_size(const T& s) {
  use_loopback_config_unless_set();
  Owned p(make_participant(230));
  const Topics t = make_topics(p.get());
  const bool snap = std::is_same_v<T, kenka_net_Snapshot>;
  const dds_entity_t r = make_reader(p.get(), snap ? t.snapshot : t.haptic, snap ? QosKind::Snapshot : QosKind::Haptic);
  const dds_entity_t w = make_writer(p.get(), snap ? t.snapshot : t.haptic, snap ? QosKind::Snapshot : QosKind::Haptic);
  check(dds_write(w, &s), "writing");
  struct ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  if (dds_takecdr(r, &sd, 1, &info, 0) != 1) return 0;
  const std::size_t n = ddsi_serdata_size(sd);
  ddsi_serdata_unref(sd);
  return n;
}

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
  for (int t = 0; t < 240; ++t) step(m.model, m.state, none, m.workspace);
  return m;
}

SnapshotPlan everything(const State& s) {
  SnapshotPlan p;
  for (int i = 0; i < static_cast<int>(s.fliers.size()); ++i) p.kites.push_back(i);
  p.chains = chain_order(s);
  return p;
}

TEST(SnapshotCodec, TheDecodedWorldIsTheHostsWithinTheQuantisation) {
  Match m = pocket();
  const Vec3 origin = quantisation_origin(m.config.arena.size_m);
  SnapshotBuffers b;
  SnapshotPlan plan;
  plan.kites = {0, 2};
  plan.chains = {{0, 0}, {0, 2}};
  const Vec3 wind(5.123, -1.26, 0.41);
  encode_snapshot("m", origin, m.state, {0, 3, -1}, {true, true, false}, wind, 99.0, plan, b, 8);
  const SnapshotView v = decode_snapshot(b.sample, origin, 3);
  EXPECT_EQ(v.tick, m.state.tick);
  EXPECT_LE((v.wind_m_s - wind).cwiseAbs().maxCoeff(), 0.025 + 1e-9);  // 5 cm/s units, rounded
  EXPECT_EQ(v.clock_s, 99.0f);
  ASSERT_EQ(v.kites.size(), 2u);
  EXPECT_EQ(v.kite_of(1), nullptr);
  for (int i : {0, 2}) {
    const FlierState& f = m.state.fliers[i];
    const KiteView& k = *v.kite_of(i);
    EXPECT_LE((k.kite - f.kite.x).cwiseAbs().maxCoeff(), 0.01 + 1e-9);
    EXPECT_LE((k.hand - f.hand).cwiseAbs().maxCoeff(), 0.01 + 1e-9);
    EXPECT_LE((k.kite_v - f.kite.v).cwiseAbs().maxCoeff(), 0.025 + 1e-9);
    // Three components each within 1/(2 * 32767 sqrt 2), the fourth from them: well under 1e-4 rad.
    EXPECT_LT(k.attitude.angularDistance(f.kite.q), 1e-4);
    EXPECT_NEAR(k.line_m, f.line.length_m(), 0.005 + 1e-9);
    EXPECT_NEAR(k.tension_n, hand_tension_n(f), 0.005 + 1e-9);
  }
  EXPECT_EQ(v.kite_of(0)->input_age, 0);
  EXPECT_EQ(v.kite_of(2)->input_age, -1);
  EXPECT_FALSE(v.kite_of(2)->connected);
  ASSERT_EQ(v.score.size(), 3u);
  // Player 0's line, every 3rd of its 21 nodes (at most 8), and its first tail.
  ASSERT_EQ(v.chains.size(), 2u);
  EXPECT_EQ(v.chains[0].player, 0);
  EXPECT_EQ(v.chains[0].chain, 0);
  EXPECT_EQ(v.chains[1].chain, 2);
  const ChainState& line = m.state.fliers[0].line;
  EXPECT_EQ(v.chains[0].nodes, static_cast<int>(line.x.size()));
  ASSERT_EQ(v.chains[0].points.size(), 8u);
  for (std::size_t j = 0; j < 7; ++j) {
    // The ends within 1 cm per axis; the nodes between within 1 cm of the chord offset's unit
    // (2 cm times 2^scale) and the ends' error carried along the chord.
    const double tol = j == 0 ? 0.01 : 0.01 + 0.01 * std::ldexp(1.0, b.chains[0].scale);
    EXPECT_LE((v.chains[0].points[j] - line.x[3 * j]).cwiseAbs().maxCoeff(), tol + 1e-9) << "node " << 3 * j;
  }
  EXPECT_LE((v.chains[0].points.back() - line.x.back()).cwiseAbs().maxCoeff(), 0.01 + 1e-9);
  // Every sent chain's shape, at its finest unit that holds it.
  encode_snapshot("m", origin, m.state, {}, {}, Vec3::Zero(), 0.0, everything(m.state), b);
  const SnapshotView all = decode_snapshot(b.sample, origin, 3);
  ASSERT_EQ(all.chains.size(), chain_order(m.state).size());
  for (std::size_t c = 0; c < all.chains.size(); ++c) {
    const ChainState& ch = chain_of(m.state, chain_order(m.state)[c]);
    EXPECT_LE((all.chains[c].points.back() - ch.x.back()).cwiseAbs().maxCoeff(), 0.01 + 1e-9);
    if (b.chains[c].scale > 0) {
      // A finer unit would not have held the largest offset.
      int biggest = 0;
      for (std::uint32_t j = 0; j < b.chains[c].bend._length; ++j)
        biggest = std::max(biggest, std::abs(static_cast<int>(static_cast<std::int8_t>(b.chains[c].bend._buffer[j]))));
      EXPECT_GT(biggest, 63) << "chain " << c;
    }
  }
}

TEST(SnapshotCodec, TheHapticFeedIsCountedAsDdsSerialisesIt) {
  kenka_net_HapticFeed h{};
  h.player = 3;
  EXPECT_EQ(haptic_feed_bytes(), cdr_size(h));
  EXPECT_EQ(haptic_feed_bytes(), 60u);  // 68 before its MAC: the match id it no longer carries paid for it
}

TEST(SnapshotCodec, ThePayloadIsCountedAsDdsSerialisesIt) {
  // Cyclone's own serialiser is the second method: dds_stream_write_sample through the topic's
  // sertype gives the serialised size; ours must match it to the byte.
  Match m = pocket();
  const Vec3 origin = quantisation_origin(m.config.arena.size_m);
  SnapshotBuffers b;
  for (const char* id : {"m", "meadow-1a2b", "a-match-id-of-thirty-two-chars!!"}) {
    SnapshotPlan plan = everything(m.state);
    for (int variant = 0; variant < 3; ++variant) {
      if (variant == 1) plan.score = false;
      if (variant == 2) plan.kites = {1};
      encode_snapshot(id, origin, m.state, {}, {}, Vec3::Zero(), 0.0, plan, b);
      // The auth as each stream carries it: a player's MAC, the public stream's signature.
      const int viewer = variant == 2 ? 1 : -1;
      std::vector<std::uint8_t> auth(snapshot_auth_bytes(viewer), 0xa5);
      b.sample.auth._buffer = auth.data();
      b.sample.auth._length = b.sample.auth._maximum = static_cast<std::uint32_t>(auth.size());
      b.sample.auth._release = false;
      EXPECT_EQ(snapshot_payload_bytes(b.sample), cdr_size(b.sample)) << id << " variant " << variant;
      EXPECT_LE(
          snapshot_payload_bytes(b.sample),
          snapshot_head_bytes(std::strlen(id), b.sample.score._length, auth.size()) +
              b.sample.kites._length * kKiteSnapBytes + [&] {
                std::size_t c = 0;
                for (const ChainRef& r : plan.chains)
                  c += chain_snap_bytes(static_cast<int>(chain_of(m.state, r).x.size()));
                return c;
              }());
    }
  }
}

TEST(SnapshotCodec, MalformedSnapshotsAreRefusedNamingTheProblem) {
  Match m = pocket();
  const Vec3 origin = quantisation_origin(m.config.arena.size_m);
  SnapshotBuffers b;
  encode_snapshot("m", origin, m.state, {}, {}, Vec3::Zero(), 0.0, everything(m.state), b);
  auto error = [&](int players) {
    try {
      decode_snapshot(b.sample, origin, players);
    } catch (const NetError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error(3), "");
  EXPECT_NE(error(4).find("3 scores for a match of 4 players"), std::string::npos);
  b.sample.score._length = 0;  // unchanged: no scores
  EXPECT_NE(error(2).find("a kite of player 2 in a match of 2 players"), std::string::npos);
  b.sample.score._length = 3;
  const kenka_net_KiteSnap kept = b.kites[1];
  for (auto& q : b.kites[1].attitude) q = 32767;  // three components of 1/sqrt 2: no unit quaternion
  EXPECT_NE(error(3).find("kite 1's attitude is not a unit quaternion"), std::string::npos);
  b.kites[1] = kept;
  b.kites[1].player = 0;
  EXPECT_NE(error(3).find("kites out of order (player 0)"), std::string::npos);
  b.kites[1] = kept;
  const std::uint32_t bend = b.chains[0].bend._length;
  b.chains[0].bend._length = 5;
  EXPECT_NE(error(3).find("in threes"), std::string::npos);
  b.chains[0].bend._length = bend;
  b.chains[0].scale = 16;
  EXPECT_NE(error(3).find("scale 16 is beyond 15"), std::string::npos);
  b.chains[0].scale = 0;
  b.chains[0].nodes = 2;
  EXPECT_NE(error(3).find("more points than it has nodes"), std::string::npos);
  b.chains[0].nodes = 21;
  b.chains[0].player = 9;
  EXPECT_NE(error(3).find("player 9, who does not exist"), std::string::npos);
}

TEST(SnapshotCodec, PositionsBeyondTheRangeSaturateAndSaySo) {
  Match m = pocket();
  m.state.fliers[1].kite.x = Vec3(1e4, 0, 50);  // a kite blown 10 km off
  const Vec3 origin = quantisation_origin(m.config.arena.size_m);
  SnapshotBuffers b;
  encode_snapshot("m", origin, m.state, {}, {}, Vec3::Zero(), 0.0, everything(m.state), b);
  const SnapshotView v = decode_snapshot(b.sample, origin, 3);
  EXPECT_TRUE(v.kites[1].saturated);
  EXPECT_FALSE(v.kites[0].saturated);
  EXPECT_NEAR(v.kites[1].kite.x(), origin.x() + 32767 * 0.02, 1e-9);
}

}  // namespace
}  // namespace kenka::net
