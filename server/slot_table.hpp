// The host's slot table (issue #31): who holds each slot, the join requests and their replies,
// the inputs taken through the gate, clients that are gone or quiet, rejoins and returns. What
// it decides goes out through the publisher (events, announcements) and the host's log.
#pragma once

#include <dds/dds.h>

#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "kenka/bots.hpp"
#include "kenka/match.hpp"
#include "protocol/kenka.h"
#include "protocol/topics.hpp"
#include "server/input_gate.hpp"
#include "server/match_host.hpp"

namespace kenka::server {

class Publisher;

struct Slot {
  std::string name;
  bool bot = false;
  BotKind kind = BotKind::Flier;
  bool joined = false, connected = false;
  std::uint64_t token = 0;
  std::string participant;
  double last_input_s = 0.0;
  bool heard = false;  // an input has come since it joined
};

class SlotTable {
 public:
  SlotTable(const HostSettings& set, const HostLog& log);
  ~SlotTable();
  SlotTable(const SlotTable&) = delete;
  SlotTable& operator=(const SlotTable&) = delete;

  // The join and input readers (the latter with the listener that hears of lost writers) and
  // the join replies' writer. The participant must go before this table does.
  void open(dds_entity_t participant, const net::Topics& topics);

  std::size_t size() const { return slots_.size(); }
  const Slot& operator[](std::size_t i) const { return slots_[i]; }
  int free_slots() const;
  std::uint64_t incarnation() const { return incarnation_; }
  const InputGate& gate() const { return gate_; }
  std::uint64_t malformed() const { return malformed_; }
  // Each player's input's age in ticks, as the last inputs() found it (-1: none yet).
  const std::vector<int>& input_age() const { return input_age_; }

  // What came in since the last tick, at `tick` in `phase`: join requests (answered, the new
  // players announced), inputs (offered to the gate; a disconnected player's brings it back),
  // lost writers and quiet players (disconnected).
  void handle_joins(Publisher& pub, kenka_net_MatchPhase phase, std::uint64_t tick,
                    const std::function<double()>& now_s);
  void take_inputs(Publisher& pub, kenka_net_MatchPhase phase, std::uint64_t tick, double t);
  void handle_lost(Publisher& pub, kenka_net_MatchPhase phase, std::uint64_t tick, double t);

  // The quiet clock starts with the match.
  void start_quiet_clock(const std::function<double()>& now_s);
  // The tick's inputs: a bot's from its state, a connected player's through the gate, a
  // disconnected one's hand held where it was.
  Inputs inputs(const Match& match);

 private:
  static void on_liveliness(dds_entity_t, const dds_liveliness_changed_status_t st, void* arg);
  static void on_matched(dds_entity_t, const dds_subscription_matched_status_t st, void* arg);
  std::string owner_of(dds_instance_handle_t h, dds_entity_t reader);
  void once(const std::string& key, const std::string& text);
  void disconnect(Publisher& pub, kenka_net_MatchPhase phase, std::uint64_t tick, int i, const std::string& why);

  const HostSettings& set_;
  const HostLog& log_;
  std::vector<Slot> slots_;
  InputGate gate_;
  std::mt19937_64 token_rng_;
  std::uint64_t incarnation_ = 0;
  std::vector<int> input_age_;
  std::uint64_t malformed_ = 0;

  dds_entity_t reply_w_ = 0, join_r_ = 0, input_r_ = 0;
  dds_listener_t* listener_ = nullptr;
  std::mutex lost_mutex_;
  std::vector<dds_instance_handle_t> lost_;  // input writers that died or left (DDS threads fill it)
  std::map<dds_instance_handle_t, std::string> writer_owner_;
  std::set<std::string> logged_once_;
  std::map<std::pair<std::string, std::uint64_t>, kenka_net_JoinReply> replies_;  // by participant, nonce
};

}  // namespace kenka::server
