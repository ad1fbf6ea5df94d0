// A client's copy of the world (issue #5): the host's Model rebuilt from the announced config,
// and a State filled in from the snapshots (each kite and chain as it comes: a player's stream
// has its own kite in every snapshot, the rest in turn), enough for a bot to decide or a person
// to see. Between two of its samples a kite is interpolated for display.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "kenka/match.hpp"
#include "protocol/snapshot_codec.hpp"

namespace kenka::client {

class WorldView {
 public:
  // Throws ReplayError (config text) or AssetError when this machine's assets differ.
  WorldView(const std::string& config_text, const AeroTable& aero);

  // The host's config again: where its kites differ from this world's (a player joined with a
  // kite of their own), the world is made again from it (names kept, no snapshot yet) and true
  // is returned. Throws as the constructor does.
  bool adopt(const std::string& config_text);
  // The kites' pictures the host sent, by kite: each that is the one the config records goes
  // into it (the others wait for a config that records them). True if any did.
  bool attach_pictures(const std::map<std::string, std::string>& by_kite);

  // Applies a snapshot newer than the last; returns "" or why it was rejected (nothing changes).
  std::string apply(const kenka_net_Snapshot& s);
  // A player's name as the host's joined event says it (the config announced before they
  // joined has a placeholder); out-of-range players are ignored.
  void name_player(int player, const std::string& name);

  const Model& model() const { return match_.model; }
  const State& state() const { return match_.state; }
  State& state() { return match_.state; }
  const MatchConfig& config() const { return match_.config; }
  const std::string& arena_ref() const { return arena_ref_; }
  int players() const { return static_cast<int>(match_.state.fliers.size()); }
  bool has_snapshot() const { return snapshots_ > 0; }
  std::uint64_t snapshots() const { return snapshots_; }
  const net::SnapshotView& last() const { return last_; }
  // Player i's kite as last sent (a default KiteView until one came), and the tick it is of.
  const net::KiteView& kite(int player) const { return tracks_.at(player).last; }
  std::uint64_t kite_tick(int player) const { return tracks_.at(player).last_tick; }

  // Player i's kite at `tick` (fractional), interpolated between its last two samples
  // (position and velocity linearly, attitude by slerp), held at the ends.
  net::KiteView kite_at(int player, double tick) const;

 private:
  void make(MatchConfig c, const AeroTable& aero);
  Match match_;
  const AeroTable* aero_ = nullptr;
  std::string arena_ref_;
  Vec3 origin_;
  struct Track {
    net::KiteView prev, last;
    std::uint64_t prev_tick = 0, last_tick = 0;
    bool have = false;
  };
  std::vector<Track> tracks_;
  net::SnapshotView last_;
  std::uint64_t snapshots_ = 0;
};

}  // namespace kenka::client
