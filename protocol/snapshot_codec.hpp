// The world in a snapshot and back: quantised kites, the chains' shapes as offsets from their
// chords (docs/protocol.md). Which kites and chains a snapshot carries is a SnapshotPlan
// (snapshot_planner.hpp). Encoding reads the host's State; decoding gives plain values and
// rejects a malformed sample with a message naming what is wrong.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kenka/math.hpp"
#include "kenka/world.hpp"
#include "protocol/kenka.h"

namespace kenka::net {

// Positions are quantised about the arena's centre on the ground.
Vec3 quantisation_origin(const Vec3& arena_size_m);

// The chains of the world: per player its line, the remnant after a cut, its tails.
struct ChainRef {
  int player = 0, chain = 0;
  auto operator<=>(const ChainRef&) const = default;
};
std::vector<ChainRef> chain_order(const State& state);
const ChainState& chain_of(const State& state, const ChainRef& ref);

// What one snapshot carries.
struct SnapshotPlan {
  std::vector<int> kites;  // players, ascending
  std::vector<ChainRef> chains;
  bool score = true;  // every player's points (else the sequence is empty)
};

constexpr int kMaxChainPoints = 17;  // nodes sent per chain at most (every k-th and the last)

// What stays allocated between snapshots; `sample` points into the vectors.
struct SnapshotBuffers {
  std::vector<kenka_net_KiteSnap> kites;
  std::vector<kenka_net_ChainSnap> chains;
  std::vector<std::vector<std::uint8_t>> bends;
  std::vector<std::int16_t> score;
  std::vector<std::uint8_t> auth, scratch;  // the MAC or signature, and the bytes it covers
  kenka_net_Snapshot sample{};
};

// Fills `out.sample` with what `plan` names. `input_age[i]`: ticks since player i's newest input
// was applied (-1: none yet); `connected[i]`.
void encode_snapshot(const std::string& match_id, const Vec3& origin, const State& state,
                     const std::vector<int>& input_age, const std::vector<bool>& connected, const Vec3& wind_m_s,
                     double clock_s, const SnapshotPlan& plan, SnapshotBuffers& out, int max_points = kMaxChainPoints);

struct KiteView {
  int player = 0;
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
  std::vector<double> score;    // empty: unchanged
  std::vector<KiteView> kites;  // by player, ascending; not every player's
  std::vector<ChainView> chains;
  const KiteView* kite_of(int player) const;  // nullptr when this snapshot has none
};

// Throws NetError naming the problem (a kite or chain of a player that does not exist or comes
// twice, a score that is not one per player, a bend not in threes, an attitude that is not a
// unit quaternion, a non-finite number).
SnapshotView decode_snapshot(const kenka_net_Snapshot& s, const Vec3& origin, int players);

// Bytes of the snapshot's serialised payload (XCDR1, as DDS sends it), for the bandwidth figures.
std::size_t snapshot_payload_bytes(const kenka_net_Snapshot& s);

// Bytes of a HapticFeed's payload (XCDR1).
std::size_t haptic_feed_bytes();

// Upper bounds on what the parts of a snapshot add to its payload, for planning within a byte
// budget: the fixed part with `score` entries and `auth_bytes` of MAC or signature, one kite (35
// bytes and a pad), one chain of `nodes` nodes.
std::size_t snapshot_head_bytes(std::size_t match_id_chars, std::size_t score, std::size_t auth_bytes);
// A player's stream carries a MAC, the public one the host's signature (docs/protocol.md).
constexpr std::size_t snapshot_auth_bytes(int viewer) {
  return viewer >= 0 ? kenka_net_kStreamMacBytes : kenka_net_kSignatureBytes;
}
constexpr std::size_t kKiteSnapBytes = 36;
std::size_t chain_snap_bytes(int nodes, int max_points = kMaxChainPoints);

}  // namespace kenka::net
