// The world in a snapshot and back: quantised kites every snapshot, the chains' shapes a few at
// a time (docs/protocol.md). Encoding reads the host's State; decoding gives plain values and
// rejects a malformed sample with a message naming what is wrong.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kenka.h"
#include "kenka/math.hpp"
#include "kenka/world.hpp"

namespace kenka::net {

// Positions are quantised about the arena's centre on the ground.
Vec3 quantisation_origin(const Vec3& arena_size_m);

// What stays allocated between snapshots; `sample` points into the vectors.
struct SnapshotBuffers {
  std::vector<kenka_net_KiteSnap> kites;
  std::vector<kenka_net_ChainSnap> chains;
  std::vector<std::vector<std::int16_t>> points;
  std::vector<std::int16_t> score;
  kenka_net_Snapshot sample{};
};

struct SnapshotSettings {
  int chains_per_snapshot = 2;  // chain shapes sent per snapshot, in turn
  int max_points = 17;          // nodes sent per chain at most (every k-th and the last)
};

// The chains of the world in the order they take turns: per player its line, the remnant after
// a cut, its tails.
struct ChainRef {
  int player = 0, chain = 0;
};
std::vector<ChainRef> chain_order(const State& state);

// Fills `out.sample` for `state`. `input_age[i]`: ticks since player i's newest input was
// applied (-1: none yet); `connected[i]`; `cursor` is where the chains' turn starts and is
// moved on.
void encode_snapshot(const std::string& match_id, const Vec3& origin, const State& state,
                     const std::vector<int>& input_age, const std::vector<bool>& connected, const Vec3& wind_m_s,
                     double clock_s, const SnapshotSettings& settings, std::size_t& cursor, SnapshotBuffers& out);

struct KiteView {
  Vec2 body = Vec2::Zero();
  Vec3 hand = Vec3::Zero(), kite = Vec3::Zero(), kite_v = Vec3::Zero();
  Quat attitude = Quat::Identity();
  double line_m = 0.0, tension_n = 0.0;
  bool cut = false, down = false, connected = false, saturated = false;
  int input_age = -1;
};
struct ChainView {
  int player = 0, chain = 0, nodes = 0;
  std::vector<Vec3> points;
};
struct SnapshotView {
  std::uint64_t tick = 0;
  Vec3 wind_m_s = Vec3::Zero();
  double clock_s = 0.0;
  std::vector<double> score;
  std::vector<KiteView> kites;
  std::vector<ChainView> chains;
};

// Throws NetError naming the problem (a wrong player count, a chain of a player that does not
// exist, points not in threes, a non-unit attitude, a non-finite number).
SnapshotView decode_snapshot(const kenka_net_Snapshot& s, const Vec3& origin, int players);

// Bytes of the snapshot's serialised payload (CDR, as DDS sends it), for the bandwidth figures.
std::size_t snapshot_payload_bytes(const kenka_net_Snapshot& s);

}  // namespace kenka::net
