// The host's slot table (issues #31 and #33): who holds each slot, the join requests and their
// replies, the inputs taken through the gate, clients that are gone or quiet, rejoins (by a
// challenge signed with the key the player joined with) and takeovers. It holds the match's
// host keys and each player's session keys. What it decides goes out through the publisher
// (events, announcements) and the host's log.
#pragma once

#include <dds/dds.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "kenka/bots.hpp"
#include "kenka/match.hpp"
#include "protocol/dds_util.hpp"
#include "protocol/kenka.h"
#include "protocol/keys.hpp"
#include "protocol/topics.hpp"
#include "server/input_gate.hpp"
#include "server/kite_offers.hpp"
#include "server/match_host.hpp"

namespace kenka::server {

class Publisher;

struct Slot {
  std::string name;
  bool bot = false;
  BotKind kind = BotKind::Flier;
  bool joined = false, connected = false;
  net::PublicKey identity{};  // the Ed25519 key it joined with: a rejoin must prove it
  net::Session session;       // agreed at its join: rx MACs its inputs, tx its stream
  std::string participant;
  std::string identity_name;  // secure mode: the certificate's name it joined under
  double last_input_s = 0.0;
  bool heard = false;     // an input has come since it joined
  bool own_kite = false;  // it joined with a kite of its own (kenka join --kite), in `kite`
  OwnKite kite;
};

// What the join requests came to, for the host's JSON result.
struct JoinCounters {
  std::uint64_t requests = 0, accepted = 0, refused = 0, flood = 0, bad_proof = 0, challenges = 0, rejoins = 0,
                takeovers = 0, spectators = 0, spectators_refused = 0, names_sanitised = 0, replies_pruned = 0;
};

class SlotTable {
 public:
  SlotTable(const HostSettings& set, const HostLog& log);
  ~SlotTable();
  SlotTable(const SlotTable&) = delete;
  SlotTable& operator=(const SlotTable&) = delete;

  // The join and input readers (filtered to this match's samples, and to its players' keys, so
  // that a stranger cannot fill them with instances) with the listeners that hear of lost
  // writers, and the join replies' writer, all in `scope`, which must go before this table does.
  void open(net::EntityScope& scope, const net::Topics& topics);

  std::size_t size() const { return slots_.size(); }
  const Slot& operator[](std::size_t i) const { return slots_[i]; }
  int free_slots() const;
  std::uint64_t incarnation() const { return incarnation_; }
  const net::SigningKey& host_key() const { return host_key_; }
  const net::KxKey& host_kx() const { return host_kx_; }
  const InputGate& gate() const { return gate_; }
  const JoinCounters& joins() const { return joins_; }
  const OfferCounters& kite_offers() const { return offers_.counters(); }
  std::uint64_t malformed() const { return malformed_; }
  // Samples the topic filters kept out: another match's, or inputs for a player id this match
  // has no (human) slot for.
  std::uint64_t filtered_inputs() const { return filtered_inputs_.load(); }
  std::uint64_t filtered_joins() const { return filtered_joins_.load(); }
  // Each player's input's age in ticks, as the last inputs() found it (-1: none yet).
  const std::vector<int>& input_age() const { return input_age_; }

  // What came in since the last tick, at `tick` in `phase`: join requests (answered, the new
  // players announced), inputs (offered to the gate; a disconnected player's brings it back),
  // lost writers and quiet players (disconnected).
  void handle_joins(Publisher& pub, kenka_net_MatchPhase phase, std::uint64_t tick,
                    const std::function<double()>& now_s);
  void take_inputs(Publisher& pub, kenka_net_MatchPhase phase, std::uint64_t tick, double t);
  void handle_lost(Publisher& pub, kenka_net_MatchPhase phase, std::uint64_t tick, double t);

  // No new players from now (kenka serve's drain); a rejoin still gets its kite back.
  void set_draining() { draining_ = true; }
  // The host's own bots of `kinds` (repeated as needed) take every free slot; returns the slots.
  std::vector<int> fill_with_bots(const std::vector<std::string>& kinds, Publisher& pub, std::uint64_t tick);

  // The quiet clock starts with the match.
  void start_quiet_clock(const std::function<double()>& now_s);
  // The tick's inputs: a bot's from its state, a connected player's through the gate, a
  // disconnected one's hand held where it was.
  Inputs inputs(const Match& match);

  // The limits on what strangers can make the host do (docs/protocol.md, "Trust").
  static constexpr double kJoinsPerSecond = 4.0;  // per participant, after a burst of
  static constexpr double kJoinBurst = 8.0;
  static constexpr int kJoinsPerTick = 256;  // taken from DDS a tick; the rest wait there
  static constexpr std::size_t kMaxChallenges = 64;
  static constexpr double kChallengeLife_s = 10.0;
  static constexpr std::size_t kMaxReplies = 4096;
  static constexpr double kReplyLife_s = 30.0;  // a repeated request within it gets the same reply
  static constexpr std::size_t kMaxRequesters = 1024;

 private:
  static void on_liveliness(dds_entity_t, const dds_liveliness_changed_status_t st, void* arg);
  static void on_matched(dds_entity_t, const dds_subscription_matched_status_t st, void* arg);
  static void on_requester_gone(dds_entity_t, const dds_subscription_matched_status_t st, void* arg);
  static bool ours(const void* sample, void* arg);
  std::string owner_of(dds_instance_handle_t h, dds_entity_t reader);
  // Secure mode: the certificate's name whose partition the writer writes in (DDS Security's
  // permissions let a participant write only in its own); empty in the default mode.
  std::string name_of_writer(dds_instance_handle_t h, dds_entity_t reader);
  void once(const std::string& key, const std::string& text);
  void note_once(const std::string& key, const std::string& text, const Json& json);
  void disconnect(Publisher& pub, kenka_net_MatchPhase phase, std::uint64_t tick, int i, const std::string& why);
  // One request from `who`: the reply (JOIN_ACCEPTED, JOIN_REFUSED or JOIN_CHALLENGE).
  kenka_net_JoinReply answer(Publisher& pub, kenka_net_MatchPhase phase, std::uint64_t tick,
                             const kenka_net_JoinRequest& r, const std::string& who, const std::string& cert_name,
                             double now);
  bool join_allowed(const std::string& who, double now);
  // "; try match X ..." where another match on the domain has a free slot, else empty.
  std::string elsewhere(const Publisher& pub) const;
  void prune(double now);

  const HostSettings& set_;
  const HostLog& log_;
  std::vector<Slot> slots_;
  InputGate gate_;
  net::SigningKey host_key_;
  net::KxKey host_kx_;
  std::uint64_t incarnation_ = 0;
  std::vector<int> input_age_;
  std::uint64_t malformed_ = 0;
  mutable std::atomic<std::uint64_t> filtered_inputs_{0}, filtered_joins_{0};  // DDS threads count them
  JoinCounters joins_;
  KiteOffers offers_;
  net::Bytes scratch_;

  dds_entity_t reply_w_ = 0, join_r_ = 0, input_r_ = 0;
  dds_listener_t* listener_ = nullptr;
  dds_listener_t* join_listener_ = nullptr;
  std::mutex lost_mutex_;
  std::vector<dds_instance_handle_t> lost_;             // input writers that died or left (DDS threads fill it)
  std::vector<dds_instance_handle_t> lost_requesters_;  // join-request writers likewise
  std::map<dds_instance_handle_t, std::string> writer_owner_, requester_owner_;
  std::map<std::pair<dds_entity_t, dds_instance_handle_t>, std::string> writer_name_;
  bool secure_ = false;
  bool draining_ = false;
  std::unique_ptr<std::atomic<bool>[]> takes_input_;  // a human's slot: the input filter, on DDS's threads, reads it
  std::set<std::string> logged_once_;

  struct Challenge {
    int player = -1;
    std::array<std::uint8_t, 32> bytes{};
    double issued_s = 0.0;
  };
  std::map<std::string, Challenge> challenges_;  // by participant
  struct Bucket {
    double tokens = kJoinBurst, at_s = 0.0;
  };
  std::map<std::string, Bucket> requesters_;  // by participant
  struct Reply {
    kenka_net_JoinReply reply;
    double at_s;
  };
  std::map<std::pair<std::string, std::uint64_t>, Reply> replies_;  // by participant, nonce
  std::deque<std::pair<double, std::pair<std::string, std::uint64_t>>> reply_order_;
  std::map<std::string, int> spectators_;  // seats by participant
  int seated_ = 0;
};

}  // namespace kenka::server
