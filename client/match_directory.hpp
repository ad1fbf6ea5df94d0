// The matches announced on a domain, by any host (issue #36): what `kenka list` shows and what
// `kenka join --any` picks from. Each announcement's signature is checked against the key it
// carries (an announcement that does not verify is dropped and counted); the host's name and
// addresses come from its DDS participant's discovery data, which Cyclone fills in
// (__Hostname, __NetworkAddresses), and are what that participant says of itself.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "protocol/kenka.h"
#include "protocol/keys.hpp"

namespace kenka::client {

struct ListedMatch {
  std::string id, label, arena, host_name, host_address, host_key;  // host_key: its fingerprint
  std::string participant;                                          // the announcer's GUID
  kenka_net_MatchPhase phase = kenka_net_LOBBY;
  std::uint32_t protocol = 0;
  int slots = 0, free_slots = 0, humans = 0, bots = 0;
  double match_s = 0.0, played_s = 0.0;
  double start_in_s = -1.0;  // in the lobby: the most seconds to its start; -1 when it fills
  double age_s = 0.0;        // since the announcement was written (the host writes one a second)
  // What a player is shown of it: "lobby", "running", ...
  const char* phase_name() const;
  // In the lobby: its start; running: what is left of its clock.
  double time_left_s() const;
};

class MatchDirectory {
 public:
  // Readers of the announcements and of the participants' discovery data on `participant`.
  explicit MatchDirectory(dds_entity_t participant);
  // Takes what has come in since the last poll.
  void poll();
  // The matches now, by id (a match two hosts announce: each). Matches that are over or closing
  // stay listed until their host's writer goes.
  std::vector<ListedMatch> matches() const;
  std::uint64_t unsigned_dropped() const { return unsigned_; }

 private:
  dds_entity_t ann_r_ = 0, part_r_ = 0;
  struct Host {
    std::string name, addresses;
  };
  std::map<std::string, Host> hosts_;  // by participant GUID
  struct Entry {
    ListedMatch m;
    std::int64_t written_ns = 0;
  };
  std::map<dds_instance_handle_t, Entry> entries_;  // by announcement instance
  std::uint64_t unsigned_ = 0;
  net::Bytes scratch_;
};

// The match `kenka join --any` takes: of this protocol, with a free slot, not over, and with
// `label` where one is given; of those the one that starts soonest: running (a free slot there
// plays at once), then the lobby whose start is nearest, then lobbies that start when full,
// fewest free slots first (the nearest to full). Returns nullptr where none will do.
const ListedMatch* soonest_free(const std::vector<ListedMatch>& matches, const std::string& label);

}  // namespace kenka::client
