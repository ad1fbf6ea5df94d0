// A client's copy of the world (issue #5): the host's Model rebuilt from the announced config,
// and a State filled in from the snapshots (kites every snapshot, the chains' shapes as they
// come), enough for a bot to decide or a person to see. Between two snapshots the kites are
// interpolated for display.
#pragma once

#include <cstdint>
#include <string>

#include "kenka/match.hpp"
#include "snapshot_codec.hpp"

namespace kenka::net {

class WorldView {
 public:
  // Throws ReplayError (config text) or AssetError when this machine's assets differ.
  WorldView(const std::string& config_text, const AeroTable& aero);

  // Applies a snapshot newer than the last; returns "" or why it was rejected (nothing changes).
  std::string apply(const kenka_net_Snapshot& s);

  const Model& model() const { return match_.model; }
  const State& state() const { return match_.state; }
  State& state() { return match_.state; }
  const MatchConfig& config() const { return match_.config; }
  const std::string& arena_ref() const { return arena_ref_; }
  int players() const { return static_cast<int>(match_.state.fliers.size()); }
  bool has_snapshot() const { return snapshots_ > 0; }
  std::uint64_t snapshots() const { return snapshots_; }
  const SnapshotView& last() const { return last_; }

  // Player i's kite at `tick` (fractional), interpolated between the last two snapshots
  // (position and velocity linearly, attitude by slerp), held at the ends.
  KiteView kite_at(int player, double tick) const;

 private:
  Match match_;
  std::string arena_ref_;
  Vec3 origin_;
  SnapshotView prev_, last_;
  std::uint64_t snapshots_ = 0;
};

}  // namespace kenka::net
