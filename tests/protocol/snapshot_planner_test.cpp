// A client's snapshots within its budget (issue #5: at most 256 kbit/s a client; docs/protocol.md):
// every snapshot fits the bytes it may take, counted as DDS serialises it; a player's own kite
// goes in every one (its input-to-snapshot latency is one snapshot), the public stream has every
// kite in every one; nothing else waits long, the lines less than the tails (Fiedler's priority
// accumulator, "State Synchronization", gafferongames.com 2015); the score goes when it changes.
#include "protocol/snapshot_planner.hpp"

#include <gtest/gtest.h>

#include <map>

#include "kenka/match.hpp"
#include "kenka/segment_distance.hpp"
#include "tests/fixture.hpp"

namespace kenka::net {
namespace {

Match eight_players() {
  MatchConfig c;
  c.arena = load_arena(resolve_arena_path("meadow"));
  c.wind_spinup_s = 0.0;
  for (int i = 0; i < 8; ++i) {
    PlayerConfig p;
    p.bot = "flier";
    p.kite = i % 2 ? "rokkaku" : "rectangle";  // with tails and without
    p.line.length_m = 50.0;
    p.line.segments = 50;
    c.players.push_back(p);
  }
  return make_match(c, test::aero());
}

struct Waits {
  int longest_kite = 0, longest_line = 0, longest_chain = 0;
  std::size_t most_bytes = 0;
  double mean_bytes = 0.0;
  bool own_kite_always = true;
};

// Plans and encodes `n` snapshots of one stream and measures how long each thing waited.
Waits run(const Match& m, int viewer, std::size_t budget, int n) {
  const Vec3 origin = quantisation_origin(m.config.arena.size_m);
  SnapshotPlanner planner(viewer, 120);
  SnapshotBuffers b;
  std::map<ChainRef, int> chain_last;
  std::vector<int> kite_last(m.state.fliers.size(), -1);
  Waits w;
  const std::string id = "meadow-1a2b";
  for (int s = 0; s < n; ++s) {
    const SnapshotPlan plan = planner.next(m.state, id.size(), budget);
    encode_snapshot(id, origin, m.state, {}, {}, Vec3::Zero(), 0.0, plan, b);
    const std::size_t bytes = snapshot_payload_bytes(b.sample);
    w.most_bytes = std::max(w.most_bytes, bytes);
    w.mean_bytes += static_cast<double>(bytes) / n;
    bool own = viewer < 0;
    for (int k : plan.kites) {
      if (s > 0) w.longest_kite = std::max(w.longest_kite, s - kite_last[k]);
      kite_last[k] = s;
      own = own || k == viewer;
    }
    w.own_kite_always = w.own_kite_always && own;
    for (const ChainRef& r : plan.chains) {
      const auto it = chain_last.find(r);
      const int since = s - (it == chain_last.end() ? -1 : it->second);
      (r.chain == 0 ? w.longest_line : w.longest_chain) =
          std::max(r.chain == 0 ? w.longest_line : w.longest_chain, since);
      chain_last[r] = s;
    }
  }
  for (int k = 0; k < static_cast<int>(kite_last.size()); ++k)
    w.longest_kite = std::max(w.longest_kite, n - kite_last[k]);
  for (const ChainRef& r : chain_order(m.state)) {
    EXPECT_TRUE(chain_last.count(r)) << "chain " << r.player << "." << r.chain << " never went";
    const int since = n - (chain_last.count(r) ? chain_last[r] : -1);
    (r.chain == 0 ? w.longest_line : w.longest_chain) =
        std::max(r.chain == 0 ? w.longest_line : w.longest_chain, since);
  }
  return w;
}

TEST(SnapshotPlanner, APlayersStreamAt120HzStaysWithin256KbitPerSecond) {
  const Match m = eight_players();
  // 256 kbit/s at 120 snapshots a second, less the haptic feed sent beside each.
  const std::size_t budget = 256000 / 8 / 120 - haptic_feed_bytes();
  ASSERT_GE(budget, SnapshotPlanner::min_budget_bytes(8, 3, 11));
  const Waits w = run(m, 3, budget, 1200);
  EXPECT_LE(w.most_bytes, budget);
  EXPECT_GT(w.mean_bytes, 0.85 * budget);  // the budget is used, not wasted
  EXPECT_TRUE(w.own_kite_always);
  // 206 bytes a snapshot: the head (with its 8-byte MAC) and the own kite take 109, about two
  // more kites or a line. In the meadow's line-up (players 7.5 m apart, player 3 fourth) the
  // others weigh 2.4 (7.5 m off) down to 1.05 (30 m). Measured: each kite within 12 snapshots
  // (100 ms: the farthest), each line within 18, a tail within 58 (before the MACs, with a
  // 198-byte budget and a head 12 bytes shorter: 14, 17, 52; the greedy packing's waits do not
  // follow the room left smoothly).
  EXPECT_LE(w.longest_kite, 12);
  EXPECT_LE(w.longest_line, 18);
  EXPECT_LE(w.longest_chain, 58);
  // At 60 Hz (465 bytes), measured: each other kite within 4 snapshots (67 ms), each line
  // within 5, a tail within 12.
  const Waits w60 = run(m, 3, 256000 / 8 / 60 - haptic_feed_bytes(), 600);
  EXPECT_LE(w60.longest_kite, 4);
  EXPECT_LE(w60.longest_line, 5);
  EXPECT_LE(w60.longest_chain, 12);
  std::printf("at 60 Hz: %.0f B mean; kites every %d, lines every %d, tails every %d\n", w60.mean_bytes,
              w60.longest_kite, w60.longest_line, w60.longest_chain);
  std::printf(
      "player stream: %.0f B mean, %zu B most of %zu; kites every %d, lines every %d, tails every %d snapshots at "
      "most\n",
      w.mean_bytes, w.most_bytes, budget, w.longest_kite, w.longest_line, w.longest_chain);
}

TEST(SnapshotPlanner, ThePublicStreamHasEveryKiteInEverySnapshot) {
  const Match m = eight_players();
  const std::size_t budget = 256000 / 8 / 60;
  const Waits w = run(m, -1, budget, 600);
  EXPECT_LE(w.most_bytes, budget);
  EXPECT_EQ(w.longest_kite, 1);
  EXPECT_LE(w.longest_line, 12);
}

TEST(SnapshotPlanner, AtTheSmallestBudgetNothingWaitsForever) {
  const Match m = eight_players();
  for (int viewer : {-1, 5}) {
    const std::size_t budget = SnapshotPlanner::min_budget_bytes(8, viewer, 11);
    const Waits w = run(m, viewer, budget, 2000);
    EXPECT_LE(w.most_bytes, budget);
    EXPECT_TRUE(w.own_kite_always);
    // One thing beside what must go: 7 kites and 12 chains (weights 1, 1 and 1/4) take turns.
    EXPECT_LE(w.longest_line, 80) << "viewer " << viewer;
    EXPECT_LE(w.longest_chain, 200) << "viewer " << viewer;
  }
}

TEST(SnapshotPlanner, ALineNearThePlayersOwnComesMoreOften) {
  // Player 5's line crosses player 3's; the others fly 200 m away. In 3's stream 5's kite and
  // line weigh 1 + 3 = 4 times what a far one does, so they come about 4 times as often.
  Match m = eight_players();
  for (int i = 0; i < 8; ++i) {
    FlierState& f = m.state.fliers[i];
    const Vec3 shift = i == 3 || i == 5 ? Vec3::Zero() : Vec3(0, 200, 0);
    f.hand += shift;
    f.kite.x += shift;
  }
  FlierState& five = m.state.fliers[5];
  const FlierState& three = m.state.fliers[3];
  five.hand = three.hand + Vec3(10, 0, 0);
  five.kite.x = three.kite.x + Vec3(-10, 0, 0);
  ASSERT_LT(closest_points(three.hand, three.kite.x, five.hand, five.kite.x).distance, 1.0);
  SnapshotPlanner planner(3, 120);
  const std::size_t budget = 256000 / 8 / 120 - haptic_feed_bytes();
  std::map<ChainRef, int> sent;
  std::vector<int> kites(8, 0);
  for (int s = 0; s < 1200; ++s) {
    const SnapshotPlan p = planner.next(m.state, 11, budget);
    for (int k : p.kites) ++kites[k];
    for (const ChainRef& r : p.chains) ++sent[r];
  }
  const int near_line = sent[ChainRef{5, 0}], far_line = sent[ChainRef{6, 0}], own_line = sent[ChainRef{3, 0}];
  const double line_ratio = static_cast<double>(near_line) / far_line;
  const double kite_ratio = static_cast<double>(kites[5]) / kites[6];
  std::printf("near against far: line %d against %d snapshots, kite %d against %d; own line %d\n", near_line, far_line,
              kites[5], kites[6], own_line);
  EXPECT_GT(line_ratio, 2.5);
  EXPECT_LT(line_ratio, 5.0);
  EXPECT_GT(kite_ratio, 2.5);
  EXPECT_LT(kite_ratio, 5.0);
  EXPECT_EQ(kites[3], 1200);
  // The player's own line weighs as much as the nearest other: here one that touches it.
  EXPECT_GT(static_cast<double>(own_line) / far_line, 2.5);
}

TEST(SnapshotPlanner, TheScoreGoesWhenItChangesAndNowAndThen) {
  Match m = eight_players();
  m.state.progress.score.assign(8, 0.0);  // as the rules keep it once the match runs
  SnapshotPlanner planner(0, 10);
  int with_score = 0;
  for (int s = 0; s < 30; ++s) with_score += planner.next(m.state, 1, 10000).score;
  EXPECT_EQ(with_score, 3);  // the first, then every 10th: 0, 10, 20
  m.state.progress.score[4] += 1.0;
  EXPECT_TRUE(planner.next(m.state, 1, 10000).score);
  EXPECT_FALSE(planner.next(m.state, 1, 10000).score);
}

}  // namespace
}  // namespace kenka::net
