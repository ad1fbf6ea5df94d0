// A client of a match host (issues #5 and #33): finds the match, binds to the participant and
// key that announce it, joins it (player, bot or spectator) with its own keys, keeps a
// WorldView from the snapshots, reads the events and its haptic feed, and sends its player's
// inputs, each sample repeating the last few frames and MACed under the session key. What does
// not come from the bound host, or does not verify, is dropped and counted. It notices a host
// that is gone, and a takeover of its player by a rejoin with its key.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "client/tick_clock.hpp"
#include "client/world_view.hpp"
#include "kenka/fight.hpp"
#include "protocol/dds_util.hpp"
#include "protocol/keys.hpp"
#include "protocol/secure_mode.hpp"
#include "protocol/topics.hpp"

namespace kenka::client {

struct ClientSettings {
  std::string match_id;  // empty: the only match announced
  bool any = false;      // the one with a free slot that starts soonest (kenka join --any)
  std::string label;     // with `any`: only matches of this label
  std::string name = "player";
  std::string kind = "player";  // player, bot or spectator
  int domain = 0;
  double find_timeout_s = 10.0;  // for the announcement and the join reply
  // The key this client proves itself by (a rejoin's: the one its player joined with); made
  // anew where not given.
  bool has_identity = false;
  net::SigningKey identity;
  int rejoin_player = -1;
  std::string host_key;        // a fingerprint to pin the host to; empty: the one that announces
  net::SecureIdentity secure;  // secure mode (DDS Security): the identity folder; empty: off
  // A running match's host that sends no snapshot for this long counts as gone (a host whose
  // DDS participant is gone counts at once).
  double host_silence_s = 3.0;
  // How long before the host's tick that takes it each input is sent (play_loop.cpp). A tick
  // or more: each input goes as soon as the snapshot before it has come.
  double input_lead_s = 0.003;
  // A kite of the player's own (kenka join --kite): its name, the .kite text and its picture's
  // PNG bytes. Empty design: the slot's kite.
  std::string kite_name, kite_design, kite_picture;
};

struct ClientEvent {
  std::uint32_t seq = 0;
  std::uint64_t tick = 0;
  kenka_net_EventKind kind = kenka_net_START;
  int player = -1, other = -1;
  double height_m = 0.0;
  std::string text;
};

struct HapticSample {
  std::uint64_t tick = 0;
  double tension_n = 0.0, stiffness_n_m = 0.0;
  Vec3 direction = Vec3::UnitZ();
  bool valid = false;
  std::uint64_t input_tick = 0;  // the newest of this player's inputs the host had applied
  double transit_ms = 0.0;       // from the host's write to this client's take
};

class MatchClient {
 public:
  using Clock = std::chrono::steady_clock;

  MatchClient(ClientSettings settings, const AeroTable& aero);
  ~MatchClient();
  MatchClient(const MatchClient&) = delete;
  MatchClient& operator=(const MatchClient&) = delete;

  // Finds the match and joins it. Throws NetError naming why not (no match announced, several
  // and no id given, refused and the host's reason, no reply).
  void join();

  // Sleeps until a snapshot or event arrives, or `timeout_s` has passed.
  void wait(double timeout_s);

  // Takes what has arrived. Returns false once the match is over, its host has closed,
  // restarted or gone, or this client's player was taken over (`why` says which).
  bool poll();
  // New events since the last call, in order.
  std::vector<ClientEvent> take_events();

  // Sends the input for `tick` (the last few go along).
  void send(const PlayerInput& input, std::uint64_t tick);
  // The tick the host is about to step, by its schedule as the snapshots show it, or
  // `by_arrival`, counted on from the newest snapshot's arrival.
  std::uint64_t host_tick_estimate(bool by_arrival = false) const;
  // The tick an input sent now is for (play_loop.cpp).
  std::uint64_t input_tick() const;
  // When to send the input for the host's next tick: the input lead before that tick begins (by
  // the snapshots' arrivals, tick_clock.hpp); now where no snapshot has come yet.
  Clock::time_point input_due() const { return tick_clock_.due(Clock::now(), input_lead_s()); }
  // --input-lead, and what inputs that missed their tick have added to it.
  double input_lead_s() const { return tick_clock_.lead_s(set_.input_lead_s); }
  // Inputs that reached the host after their tick began.
  std::uint64_t late_inputs() const { return tick_clock_.late_inputs(); }
  // The tick to show the world at: one snapshot interval behind the host, so that kites are
  // interpolated between two snapshots rather than held at the newest.
  double display_tick() const {
    return static_cast<double>(host_tick_estimate()) - tick_hz_ / static_cast<double>(snapshot_hz_);
  }

  int player() const { return player_; }
  // The host's key's fingerprint, and this client's identity (what a rejoin needs).
  std::string host_key() const { return net::fingerprint(host_sign_); }
  const net::SigningKey& identity() const { return identity_; }
  std::uint64_t incarnation() const { return incarnation_; }
  bool host_gone() const { return host_gone_; }
  bool taken_over() const { return taken_over_; }
  // Samples dropped: from a participant other than the bound host, or not verifying (a MAC or
  // signature), by topic; and other hosts' announcements of this match.
  struct Dropped {
    std::uint64_t foreign = 0, forged = 0, feeds = 0, rival_announcements = 0;
  };
  const Dropped& dropped() const { return dropped_; }
  const std::string& match_id() const { return match_id_; }
  int tick_hz() const { return tick_hz_; }
  int snapshot_hz() const { return snapshot_hz_; }
  const WorldView& world() const { return *world_; }
  WorldView& world() { return *world_; }
  const HapticSample& haptic() const { return haptic_; }
  // How many haptic feeds have arrived (a new one when this changes).
  std::uint64_t haptic_feeds() const { return haptic_feeds_; }
  const std::string& why_over() const { return why_; }
  std::uint64_t rejected_snapshots() const { return rejected_snapshots_; }
  bool running() const { return phase_ == kenka_net_RUNNING; }
  kenka_net_MatchPhase phase() const { return phase_; }
  // From the host's newest announcement: the slots still free, and the match's length.
  int free_slots() const { return free_slots_; }
  // Which slots no one has taken yet, by player (empty until an announcement came).
  const std::vector<bool>& slot_free() const { return slot_free_; }
  double match_s() const { return match_s_; }
  // For tools that speak the protocol beyond this class (the tests' rogue client): MACs a
  // sample under this client's session key.
  void seal(kenka_net_PlayerInput& sample);
  dds_entity_t participant() const { return participant_.get(); }
  const net::Topics& topics() const { return topics_; }

  // Input-to-snapshot latency: for each input tick sent, the time until a snapshot showed the
  // host had applied it (ms).
  const std::vector<double>& latencies_ms() const { return latencies_ms_; }
  // Bytes of snapshot payload received, and how many.
  std::uint64_t snapshot_bytes() const { return snapshot_bytes_; }
  // Bytes of haptic feed payload received (a player's stream has both within its budget).
  std::uint64_t haptic_bytes() const { return haptic_bytes_; }
  // Rises each time the world's kites or their pictures change (a player joined with a kite of
  // their own, a picture came): a view draws its designs again then.
  std::uint64_t world_generation() const { return world_generation_; }
  // The kites' pictures received from the host, and their bytes.
  std::size_t pictures() const { return pictures_.size(); }
  std::uint64_t picture_bytes() const { return picture_bytes_; }
  // Bytes this client sent as its kite's offer (design and picture), 0 with none.
  std::uint64_t offer_bytes() const { return offer_bytes_; }
  // How long join() took (finding the match, building the world, the offer, the reply), and
  // from its end to the first snapshot (-1: none yet): what a kite of one's own costs a join.
  double join_s() const { return join_s_; }
  double first_snapshot_s() const { return first_snapshot_s_; }

 private:
  bool find_match();
  // Whether the sample's writer belongs to the bound host's participant.
  bool from_host(dds_entity_t reader, const dds_sample_info_t& info);
  void check_host_alive();
  // A kite of its own: offered, and waited on until the host's reader has it. Returns the
  // offer's serial for the join request.
  std::uint64_t offer_kite();
  void take_pictures();
  ClientSettings set_;
  const AeroTable& aero_;
  net::Owned participant_;
  net::Topics topics_;
  dds_entity_t waitset_ = 0;
  dds_entity_t from_ = 0;  // the participant, or in secure mode the publisher of this client's partition
  dds_entity_t ann_r_ = 0, req_w_ = 0, reply_r_ = 0, input_w_ = 0, snap_r_ = 0, event_r_ = 0, haptic_r_ = 0,
               texture_r_ = 0, offer_w_ = 0;
  std::map<std::string, std::string> pictures_;  // kite -> PNG, as the host sent them
  std::uint64_t world_generation_ = 0, picture_bytes_ = 0, offer_bytes_ = 0;
  Clock::time_point joined_at_{};
  double join_s_ = 0.0, first_snapshot_s_ = -1.0;
  std::string match_id_, config_text_, why_;
  std::uint64_t incarnation_ = 0;
  net::SigningKey identity_;
  net::KxKey kx_;
  net::Session session_;
  net::PublicKey host_sign_{}, host_kx_{};
  std::string host_guid_;
  dds_instance_handle_t host_ann_ = 0;
  std::map<std::pair<dds_entity_t, dds_instance_handle_t>, bool> writer_is_host_;
  std::uint32_t join_seq_ = 0;
  bool host_gone_ = false, taken_over_ = false, rival_seen_ = false;
  Clock::time_point last_alive_check_{}, running_since_{};
  Dropped dropped_;
  net::Bytes scratch_;
  int player_ = -1, tick_hz_ = 120, snapshot_hz_ = 60;
  kenka_net_MatchPhase phase_ = kenka_net_LOBBY;
  int free_slots_ = 0;
  std::vector<bool> slot_free_;
  double match_s_ = 0.0;
  std::unique_ptr<WorldView> world_;
  std::vector<ClientEvent> events_;
  std::uint32_t next_event_ = 0;
  std::vector<ClientEvent> early_;  // events that came ahead of one missing before them
  HapticSample haptic_;
  std::uint64_t haptic_feeds_ = 0;
  std::deque<kenka_net_InputFrame> sent_;
  std::deque<std::pair<std::uint64_t, Clock::time_point>> pending_;  // input tick, sent at
  std::uint64_t serial_ = 0;
  std::uint64_t last_snapshot_tick_ = 0;
  Clock::time_point last_snapshot_at_;
  TickClock tick_clock_;
  std::vector<double> latencies_ms_;
  std::uint64_t snapshot_bytes_ = 0, haptic_bytes_ = 0, rejected_snapshots_ = 0;
};

}  // namespace kenka::client
