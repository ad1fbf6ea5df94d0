// What the host sends (issue #31): the announcement, the match's events (and their lines in the
// host's log), each tick's snapshots (the public stream and each player's, planned within the
// budget) and each player's haptic feed.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "kenka/match.hpp"
#include "protocol/kenka.h"
#include "protocol/snapshot_codec.hpp"
#include "protocol/snapshot_planner.hpp"
#include "protocol/topics.hpp"
#include "server/match_host.hpp"
#include "server/slot_table.hpp"

namespace kenka::server {

class Publisher {
 public:
  using Clock = std::chrono::steady_clock;

  // Throws std::invalid_argument where the budget cannot carry a player's snapshots, or every
  // kite once a second to spectators.
  Publisher(const HostSettings& set, const Match& match, const SlotTable& slots, const HostLog& log);
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  // The announcement's, the events' and the public snapshots' writers, and each player's
  // snapshot and haptic writers in its own partition.
  void open(net::EntityScope& scope, const net::Topics& topics);

  // The config text announced: again at the start, with the players' names in it.
  void restate_config();
  // Each kite's picture that the config records and has not gone out yet (signed, once: the
  // topic keeps it for clients that come later). Returns the bytes written.
  std::size_t publish_textures();
  void announce(kenka_net_MatchPhase phase);
  // Signed and published; returns its seq.
  std::uint32_t event(std::uint64_t tick, kenka_net_EventKind kind, int player, int other, double height_m,
                      const std::string& text);
  // A step's events: logged, and published (a contact of the same two lines within a second
  // is the same contact).
  void report_events(const StepReport& r);
  // The tick's snapshots where due, each saying how long after `tick_began` it left.
  void send_snapshots(Clock::time_point tick_began);
  // Each player's haptic feed goes with its snapshots, but at once, not at their steady phase:
  // the client's force loop runs its own model of the line's end between feeds (issue #6).
  void send_feeds();

  // Spectators and other tools read the public stream, every kite in every snapshot: at most
  // 60 Hz, enough to watch, and less where every kite would not fit the budget.
  int public_hz() const { return public_hz_; }
  // Another participant announcing this match id (a second host, or a forger): each is warned
  // of once in the log and counted; clients stay with the host whose key they joined.
  // It also keeps what the other matches on the domain announce, for another_match().
  void watch_rivals();
  // Another match on the domain with a free slot, as a player would be told of it ("match
  // town-3f2a (casual, 3 of 8 slots free): kenka join --match town-3f2a"): one of this match's
  // label before others, then the one that starts soonest; empty where there is none.
  std::string another_match() const;
  // In the lobby: the most seconds until the match starts (-1: when its slots are full).
  void set_start_in(double s) { start_in_s_ = s; }
  std::uint64_t rival_hosts() const { return rivals_.size(); }
  std::uint64_t snapshots() const { return snapshots_; }
  std::uint64_t snapshot_payload_bytes() const { return snapshot_payload_bytes_; }
  // What went to each slot (its snapshots' payloads and its feeds) and to the public stream.
  const std::vector<std::uint64_t>& bytes_to_player() const { return bytes_to_player_; }
  std::uint64_t public_bytes() const { return public_bytes_; }

 private:
  void check_budget();
  // Bytes a snapshot may take in a player's stream: the budget less the haptic feed beside it.
  std::size_t player_budget_bytes() const;
  std::size_t public_budget_bytes() const;

  const HostSettings& set_;
  const Match& match_;
  const SlotTable& slots_;
  const HostLog& log_;
  int public_hz_ = 60;
  Vec3 origin_;
  std::string config_text_;  // as announced; the players' names go in at the start
  std::uint32_t event_seq_ = 0;
  std::map<std::pair<int, int>, std::uint64_t> last_contact_;
  std::uint64_t snapshots_ = 0, snapshot_payload_bytes_ = 0, public_bytes_ = 0;
  std::vector<std::uint64_t> bytes_to_player_;

  dds_entity_t ann_w_ = 0, ann_r_ = 0, snap_w_ = 0, event_w_ = 0, texture_w_ = 0;
  std::map<std::string, std::uint64_t> textures_out_;  // kite -> the picture's hash, as written
  std::string own_guid_;
  std::set<std::string> rivals_;
  struct OtherMatch {
    std::string id, label, arena;
    kenka_net_MatchPhase phase = kenka_net_LOBBY;
    int slots = 0, free = 0;
    double start_in_s = -1.0;
  };
  std::map<dds_instance_handle_t, OtherMatch> others_;  // by the announcement's instance
  double start_in_s_ = -1.0;
  std::vector<dds_entity_t> haptic_w_, player_snap_w_;
  net::SnapshotBuffers snap_;
  net::Bytes scratch_;
  net::SnapshotPlanner public_plan_{-1, 60};
  std::vector<net::SnapshotPlanner> player_plan_;
};

}  // namespace kenka::server
