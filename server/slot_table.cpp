#include "server/slot_table.hpp"

#include <algorithm>
#include <cstring>

#include "protocol/dds_util.hpp"
#include "protocol/secure_mode.hpp"
#include "protocol/wire_auth.hpp"
#include "server/player_name.hpp"
#include "server/publisher.hpp"

namespace kenka::server {

namespace {

bool all_zero(const std::uint8_t* p, std::size_t n) {
  return std::all_of(p, p + n, [](std::uint8_t b) { return b == 0; });
}

}  // namespace

SlotTable::SlotTable(const HostSettings& set, const HostLog& log)
    : set_(set),
      log_(log),
      gate_(static_cast<int>(set.config.players.size()), set.tick_hz),
      host_key_(net::SigningKey::generate()),
      host_kx_(net::KxKey::generate()) {
  for (const PlayerConfig& p : set_.config.players) {
    Slot sl;
    sl.name = p.name;
    sl.bot = !p.bot.empty();
    if (sl.bot) {
      parse_bot_kind(p.bot, sl.kind);
      sl.joined = sl.connected = true;
    }
    slots_.push_back(sl);
  }
  input_age_.assign(slots_.size(), -1);
  takes_input_ = std::make_unique<std::atomic<bool>[]>(slots_.size());
  for (std::size_t i = 0; i < slots_.size(); ++i) takes_input_[i].store(!slots_[i].bot);
  incarnation_ = net::random_u64();
}

std::string SlotTable::elsewhere(const Publisher& pub) const {
  const std::string other = pub.another_match();
  return other.empty() ? std::string() : "; try " + other;
}

std::vector<int> SlotTable::fill_with_bots(const std::vector<std::string>& kinds, Publisher& pub, std::uint64_t tick) {
  std::vector<int> filled;
  for (std::size_t i = 0; i < slots_.size() && !kinds.empty(); ++i) {
    Slot& s = slots_[i];
    if (s.joined) continue;
    const std::string& kind = kinds[filled.size() % kinds.size()];
    if (!parse_bot_kind(kind, s.kind)) continue;  // the rotation's entries are checked at start
    takes_input_[i].store(false);
    s.bot = true;
    s.joined = s.connected = true;
    s.name = kind + " " + std::to_string(i + 1);
    filled.push_back(static_cast<int>(i));
    log_("joined: " + s.name + " as player " + std::to_string(i) + " (the host's bot, for a free slot)",
         Json{{"event", "joined"}, {"player", i}, {"name", s.name}, {"kind", "host_bot"}, {"tick", tick}});
    pub.event(tick, kenka_net_JOINED, static_cast<int>(i), -1, 0.0, s.name);
  }
  return filled;
}

SlotTable::~SlotTable() {
  if (listener_) dds_delete_listener(listener_);
  if (join_listener_) dds_delete_listener(join_listener_);
}

void SlotTable::on_liveliness(dds_entity_t, const dds_liveliness_changed_status_t st, void* arg) {
  if (st.not_alive_count_change > 0 || st.alive_count_change < 0) {
    auto* self = static_cast<SlotTable*>(arg);
    std::lock_guard<std::mutex> g(self->lost_mutex_);
    self->lost_.push_back(st.last_publication_handle);
  }
}

void SlotTable::on_matched(dds_entity_t, const dds_subscription_matched_status_t st, void* arg) {
  if (st.current_count_change < 0) {
    auto* self = static_cast<SlotTable*>(arg);
    std::lock_guard<std::mutex> g(self->lost_mutex_);
    self->lost_.push_back(st.last_publication_handle);
  }
}

void SlotTable::on_requester_gone(dds_entity_t, const dds_subscription_matched_status_t st, void* arg) {
  if (st.current_count_change < 0) {
    auto* self = static_cast<SlotTable*>(arg);
    std::lock_guard<std::mutex> g(self->lost_mutex_);
    self->lost_requesters_.push_back(st.last_publication_handle);
  }
}

// Runs on DDS's receive threads, before a sample makes an instance in the reader: only this
// match's samples, and for inputs only its players' keys, get in. It reads what never changes.
bool SlotTable::ours(const void* sample, void* arg) {
  const auto* self = static_cast<const SlotTable*>(arg);
  // Both topics' samples start with their match id (the first member of either struct).
  const char* id = static_cast<const char*>(sample);
  return std::strncmp(id, self->set_.match_id.c_str(), sizeof(kenka_net_PlayerInput{}.match_id)) == 0;
}

void SlotTable::open(net::EntityScope& scope, const net::Topics& topics) {
  static_assert(offsetof(kenka_net_PlayerInput, match_id) == 0 && offsetof(kenka_net_JoinRequest, match_id) == 0);
  reply_w_ = net::make_writer(scope.publisher(), topics.join_reply, net::QosKind::Join);
  dds_topic_filter join_filter{};
  join_filter.mode = DDS_TOPIC_FILTER_SAMPLE_ARG;
  join_filter.f.sample_arg = [](const void* sample, void* arg) -> bool {
    if (ours(sample, arg)) return true;
    ++static_cast<const SlotTable*>(arg)->filtered_joins_;
    return false;
  };
  join_filter.arg = this;
  net::check(dds_set_topic_filter_extended(topics.join_request, &join_filter), "filtering the join requests");
  join_listener_ = dds_create_listener(this);
  dds_lset_subscription_matched(join_listener_, on_requester_gone);
  // Secure mode: the requests and inputs come in each client's own partition, named after its
  // certificate, which its permissions let it write in and no other.
  secure_ = !set_.secure_dir.empty();
  const dds_entity_t from = secure_ ? scope.subscriber_in(net::from_partitions(set_.match_id)) : scope.subscriber();
  join_r_ = net::make_reader(from, topics.join_request, net::QosKind::JoinRequestReader, join_listener_);
  // Inputs: this match's, and a player id within its slots (a stranger's 200 made-up keys
  // never become instances). The filter function is plain C: a lambda without captures.
  dds_topic_filter input_filter{};
  input_filter.mode = DDS_TOPIC_FILTER_SAMPLE_ARG;
  input_filter.f.sample_arg = [](const void* sample, void* arg) -> bool {
    const auto* self = static_cast<const SlotTable*>(arg);
    const auto* s = static_cast<const kenka_net_PlayerInput*>(sample);
    if (ours(sample, arg) && s->player >= 0 && s->player < static_cast<int>(self->slots_.size()) &&
        self->takes_input_[s->player].load())
      return true;
    ++self->filtered_inputs_;
    return false;
  };
  input_filter.arg = this;
  net::check(dds_set_topic_filter_extended(topics.input, &input_filter), "filtering the inputs");
  listener_ = dds_create_listener(this);
  dds_lset_liveliness_changed(listener_, on_liveliness);
  dds_lset_subscription_matched(listener_, on_matched);
  input_r_ = net::make_reader(from, topics.input, net::QosKind::InputReader, listener_);
  offers_.open(from, topics.kite_offer, set_.match_id);
}

int SlotTable::free_slots() const {
  return static_cast<int>(std::count_if(slots_.begin(), slots_.end(), [](const Slot& s) { return !s.joined; }));
}

void SlotTable::once(const std::string& key, const std::string& text) {
  if (logged_once_.insert(key).second) {
    ++malformed_;
    log_("ignored: " + text, Json{{"event", "ignored"}, {"why", text}});
  }
}

void SlotTable::note_once(const std::string& key, const std::string& text, const Json& json) {
  if (logged_once_.size() > 4096) return;  // a stranger that varies its keys does not grow the log without end
  if (logged_once_.insert(key).second) log_(text, json);
}

std::string SlotTable::owner_of(dds_instance_handle_t h, dds_entity_t reader) {
  auto it = writer_owner_.find(h);
  if (it != writer_owner_.end()) return it->second;
  dds_guid_t g;
  if (!net::writer_participant(reader, h, g)) return std::string();
  return writer_owner_[h] = net::guid_text(g);
}

std::string SlotTable::name_of_writer(dds_instance_handle_t h, dds_entity_t reader) {
  if (!secure_) return std::string();
  const auto key = std::make_pair(reader, h);
  if (auto it = writer_name_.find(key); it != writer_name_.end()) return it->second;
  std::string name;
  if (dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(reader, h)) {
    uint32_t n = 0;
    char** parts = nullptr;
    if (e->qos && dds_qget_partition(e->qos, &n, &parts)) {
      if (n == 1) name = net::name_of_from_partition(set_.match_id, parts[0]);
      for (uint32_t i = 0; i < n; ++i) dds_free(parts[i]);
      dds_free(parts);
    }
    dds_builtintopic_free_endpoint(e);
  }
  if (writer_name_.size() < kMaxRequesters) writer_name_[key] = name;
  return name;
}

bool SlotTable::join_allowed(const std::string& who, double now) {
  auto it = requesters_.find(who);
  if (it == requesters_.end()) {
    if (requesters_.size() >= kMaxRequesters) return false;
    it = requesters_.emplace(who, Bucket{kJoinBurst, now}).first;
  }
  Bucket& b = it->second;
  b.tokens = std::min(kJoinBurst, b.tokens + (now - b.at_s) * kJoinsPerSecond);
  b.at_s = now;
  if (b.tokens < 1.0) return false;
  b.tokens -= 1.0;
  return true;
}

void SlotTable::prune(double now) {
  while (!reply_order_.empty() &&
         (now - reply_order_.front().first > kReplyLife_s || reply_order_.size() > kMaxReplies)) {
    if (replies_.erase(reply_order_.front().second)) ++joins_.replies_pruned;
    reply_order_.pop_front();
  }
  for (auto it = challenges_.begin(); it != challenges_.end();) {
    it = now - it->second.issued_s > kChallengeLife_s ? challenges_.erase(it) : std::next(it);
  }
  for (auto it = requesters_.begin(); it != requesters_.end();) {
    // Full again and quiet: nothing to remember.
    it = now - it->second.at_s > kJoinBurst / kJoinsPerSecond ? requesters_.erase(it) : std::next(it);
  }
}

kenka_net_JoinReply SlotTable::answer(Publisher& pub, kenka_net_MatchPhase phase, std::uint64_t tick,
                                      const kenka_net_JoinRequest& r, const std::string& who,
                                      const std::string& cert_name, double now) {
  kenka_net_JoinReply reply{};
  net::put(reply.match_id, set_.match_id);
  reply.nonce = r.nonce;
  reply.incarnation = incarnation_;
  reply.player = -1;
  reply.answer = kenka_net_JOIN_REFUSED;
  std::memcpy(reply.client_kx_key, r.client_kx_key, sizeof reply.client_kx_key);
  const SaneName sane = sanitise_name(std::string_view(r.name, strnlen(r.name, sizeof r.name)));
  if (sane.changed) ++joins_.names_sanitised;
  const std::string& name = sane.name;
  const std::string kind(r.client_kind, strnlen(r.client_kind, sizeof r.client_kind));
  const net::PublicKey identity = net::key_of(r.client_sign_key);
  std::string why;
  int player = -1;
  OwnKite own;
  bool has_own = false;
  if (r.protocol != kenka_net_kProtocolVersion) {
    why = "protocol " + std::to_string(r.protocol) + "; this host speaks " + std::to_string(kenka_net_kProtocolVersion);
  } else if (!net::authentic(r, identity, scratch_)) {
    ++joins_.bad_proof;
    why = "the request's signature does not verify under the key it presents";
  } else if (r.incarnation != incarnation_) {
    why = "the request is for another run of this host (it restarted): look for the match again";
  } else if (secure_ && cert_name.empty()) {
    why = "in secure mode a request must come in its certificate's own partition";
  } else if (phase == kenka_net_OVER || phase == kenka_net_CLOSING) {
    why = "the match is over";
  } else if (kind == "spectator") {
    if (spectators_.count(who) == 0 && seated_ >= set_.max_spectators) {
      ++joins_.spectators_refused;
      why = "the match has all the spectators it takes (" + std::to_string(set_.max_spectators) + ")";
    } else {
      if (spectators_[who]++ == 0) ++seated_;
      ++joins_.spectators;
      reply.answer = kenka_net_JOIN_ACCEPTED;
    }
  } else if (r.rejoin_player >= 0) {
    const int p = r.rejoin_player;
    if (p >= static_cast<int>(slots_.size()) || slots_[p].bot || !slots_[p].joined || slots_[p].identity != identity) {
      why = "no player " + std::to_string(p) + " joined with that key";
    } else if (all_zero(r.challenge, sizeof r.challenge)) {
      // Prove it: sign this, from this participant, within kChallengeLife_s.
      if (challenges_.size() >= kMaxChallenges && !challenges_.count(who)) {
        auto oldest = std::min_element(challenges_.begin(), challenges_.end(), [](const auto& a, const auto& b) {
          return a.second.issued_s < b.second.issued_s;
        });
        challenges_.erase(oldest);
      }
      Challenge& c = challenges_[who];
      c.player = p;
      c.issued_s = now;
      net::random_bytes(c.bytes.data(), c.bytes.size());
      std::memcpy(reply.challenge, c.bytes.data(), sizeof reply.challenge);
      reply.answer = kenka_net_JOIN_CHALLENGE;
      ++joins_.challenges;
    } else {
      auto it = challenges_.find(who);
      if (it == challenges_.end() || it->second.player != p ||
          std::memcmp(it->second.bytes.data(), r.challenge, sizeof r.challenge) != 0 ||
          now - it->second.issued_s > kChallengeLife_s) {
        why = "that challenge is not the one this host gave this client, or it is older than 10 s: ask again";
      } else {
        challenges_.erase(it);  // once
        player = p;
      }
    }
  } else if (kind != "player" && kind != "bot") {
    why = "unknown client kind '" + kind + "' (player, bot, spectator)";
  } else if (name.empty()) {
    why = "a player needs a name (of printable characters)";
  } else if (draining_) {
    why = "the server is draining (it is going down): it takes no new players" + elsewhere(pub);
  } else {
    for (int i = 0; i < static_cast<int>(slots_.size()); ++i) {
      if (slots_[i].joined && !slots_[i].bot && slots_[i].identity == identity) {
        why = "that key already holds player " + std::to_string(i) + ": rejoin it (kenka join --rejoin " +
              set_.match_id + ")";
        break;
      }
    }
    for (int i = 0; why.empty() && i < static_cast<int>(slots_.size()); ++i) {
      if (!slots_[i].joined) {
        player = i;
        break;
      }
    }
    if (why.empty() && player < 0)
      why = "the match is full (" + std::to_string(slots_.size()) +
            " slots); a player who was in it takes their kite back with kenka join --rejoin " + set_.match_id +
            elsewhere(pub);
    // A kite of its own: the match builds its world at the start, so only in the lobby.
    if (why.empty() && r.kite_offer != 0) {
      why = !set_.own_kites            ? "your kite: this match flies only its own kites: join without --kite"
            : phase != kenka_net_LOBBY ? "the match has started and its kites are fixed: join without --kite"
                                       : offers_.claim(identity, r.kite_offer, own);
      if (why.empty()) has_own = true;
      if (!why.empty()) player = -1;
    }
  }
  if (player >= 0) {
    const net::Session session = net::host_session(host_kx_, net::key_of(r.client_kx_key));
    if (!session.valid) {
      why = "the request's X25519 key is not one a session can be agreed with";
      player = -1;
    } else {
      Slot& s = slots_[player];
      const bool rejoin = s.joined;
      const bool takeover = rejoin && s.connected && s.participant != who;
      const std::string before = s.participant;
      if (!rejoin) {
        s.name = name;
        s.own_kite = has_own;
        s.kite = std::move(own);
      }
      s.identity = identity;
      s.session = session;
      s.joined = s.connected = true;
      s.heard = false;
      s.participant = who;
      s.identity_name = cert_name;
      s.last_input_s = now;
      gate_.bind(player, who, session.rx);
      reply.answer = kenka_net_JOIN_ACCEPTED;
      reply.player = static_cast<std::int16_t>(player);
      ++joins_.accepted;
      if (rejoin) ++joins_.rejoins;
      if (takeover) ++joins_.takeovers;
      const char* what = takeover ? "taken over" : rejoin ? "rejoined" : "joined";
      std::string text =
          std::string(what) + ": " + s.name + " as player " + std::to_string(player) + (kind == "bot" ? " (bot)" : "");
      if (takeover)
        text += ", by a rejoin with its key from participant " + who.substr(0, 12) + " while its client at " +
                before.substr(0, 12) + " was still connected (that one no longer counts)";
      log_(text, Json{{"event", takeover ? "taken_over"
                                : rejoin ? "rejoined"
                                         : "joined"},
                      {"player", player},
                      {"name", s.name},
                      {"kind", kind},
                      {"tick", tick}});
      reply.event_seq = pub.event(tick, takeover ? kenka_net_TAKEN_OVER : kenka_net_JOINED, player, -1, 0.0, s.name);
      pub.announce(phase);
    }
  }
  if (reply.answer == kenka_net_JOIN_REFUSED) {
    ++joins_.refused;
    net::put(reply.reason, why);
    note_once(who + "refused" + why, "refused: " + (name.empty() ? std::string("a client") : name) + ": " + why,
              Json{{"event", "refused"}, {"name", name}, {"why", why}});
  }
  return reply;
}

void SlotTable::handle_joins(Publisher& pub, kenka_net_MatchPhase phase, std::uint64_t tick,
                             const std::function<double()>& now_s) {
  const double now = now_s();
  prune(now);
  offers_.take(now);  // before the requests that claim them
  {
    std::vector<dds_instance_handle_t> gone;
    {
      std::lock_guard<std::mutex> g(lost_mutex_);
      gone.swap(lost_requesters_);
    }
    for (dds_instance_handle_t h : gone) {
      auto it = requester_owner_.find(h);
      if (it == requester_owner_.end()) continue;
      if (auto sp = spectators_.find(it->second); sp != spectators_.end()) {
        spectators_.erase(sp);
        --seated_;
      }
      requester_owner_.erase(it);
    }
  }
  void* samples[16] = {nullptr};
  dds_sample_info_t infos[16];
  int budget = kJoinsPerTick;
  while (budget > 0) {
    const dds_return_t n = dds_take(join_r_, samples, infos, 16, 16);
    if (n <= 0) break;
    budget -= n;
    for (int k = 0; k < n; ++k) {
      if (!infos[k].valid_data) continue;
      const auto* r = static_cast<const kenka_net_JoinRequest*>(samples[k]);
      if (std::strncmp(r->match_id, set_.match_id.c_str(), sizeof r->match_id) != 0) continue;  // another match's
      ++joins_.requests;
      auto known = requester_owner_.find(infos[k].publication_handle);
      std::string who;
      if (known != requester_owner_.end()) {
        who = known->second;
      } else {
        dds_guid_t g;
        if (!net::writer_participant(join_r_, infos[k].publication_handle, g)) continue;
        who = net::guid_text(g);
        if (requester_owner_.size() < kMaxRequesters) requester_owner_[infos[k].publication_handle] = who;
      }
      // A stranger's flood costs it its own requests (no reply, no signature checked), not
      // the host's tick or anyone else's join.
      if (!join_allowed(who, now)) {
        ++joins_.flood;
        note_once(who + "join flood",
                  "ignored: join requests from participant " + who.substr(0, 12) + " faster than " +
                      std::to_string(static_cast<int>(kJoinsPerSecond)) +
                      " a second (counted, not answered; said once)",
                  Json{{"event", "ignored"}, {"why", "join flood"}, {"participant", who}});
        continue;
      }
      const auto key = std::make_pair(who, r->nonce);
      if (auto it = replies_.find(key); it != replies_.end()) {  // a repeated request: the same answer
        net::check(dds_write(reply_w_, &it->second.reply), "writing a join reply");
        continue;
      }
      kenka_net_JoinReply reply =
          answer(pub, phase, tick, *r, who, name_of_writer(infos[k].publication_handle, join_r_), now);
      net::seal(reply, host_key_, scratch_);
      replies_[key] = Reply{reply, now};
      reply_order_.emplace_back(now, key);
      net::check(dds_write(reply_w_, &reply), "writing a join reply");
    }
    dds_return_loan(join_r_, samples, n);
  }
}

void SlotTable::disconnect(Publisher& pub, kenka_net_MatchPhase phase, std::uint64_t tick, int i,
                           const std::string& why) {
  Slot& s = slots_[i];
  if (!s.connected) return;
  s.connected = false;
  log_("left: " + s.name + " (" + why + ")",
       Json{{"event", "left"}, {"player", i}, {"name", s.name}, {"why", why}, {"tick", tick}});
  pub.event(tick, kenka_net_LEFT, i, -1, 0.0, why);
  pub.announce(phase);
}

void SlotTable::take_inputs(Publisher& pub, kenka_net_MatchPhase phase, std::uint64_t tick, double t) {
  void* samples[64] = {nullptr};
  dds_sample_info_t infos[64];
  int budget = 4096;  // samples a tick at most: a flood waits in DDS, the tick does not
  while (budget > 0) {
    const dds_return_t n = dds_take(input_r_, samples, infos, 64, 64);
    if (n <= 0) break;
    budget -= n;
    for (int k = 0; k < n; ++k) {
      if (!infos[k].valid_data) continue;
      const auto* s = static_cast<const kenka_net_PlayerInput*>(samples[k]);
      if (std::strncmp(s->match_id, set_.match_id.c_str(), sizeof s->match_id) != 0) continue;
      const std::string who = owner_of(infos[k].publication_handle, input_r_);
      // Secure mode: only from the certificate the player joined under (its own partition).
      if (secure_ && s->player >= 0 && s->player < static_cast<int>(slots_.size()) &&
          name_of_writer(infos[k].publication_handle, input_r_) != slots_[s->player].identity_name) {
        once(who + "cert", "input for player " + std::to_string(s->player) +
                               " from another certificate than it joined under (participant " + who.substr(0, 12) +
                               "; said once)");
        continue;
      }
      const Offer offer = gate_.offer(*s, who, tick, t);
      if (offer.accepted) {
        const int p = s->player;
        slots_[p].last_input_s = t;
        slots_[p].heard = true;
        if (!slots_[p].connected && slots_[p].joined) {
          slots_[p].connected = true;
          log_("back: " + slots_[p].name, Json{{"event", "back"}, {"player", p}});
          pub.event(tick, kenka_net_JOINED, p, -1, 0.0, slots_[p].name);
          pub.announce(phase);
        }
      }
      const char* why = offer.refused;
      if (why) {
        once(who + why, std::string(why) + " (player " + std::to_string(s->player) + ", from participant " +
                            who.substr(0, 12) + "; counted, not applied; said once)");
      }
    }
    dds_return_loan(input_r_, samples, n);
  }
}

void SlotTable::handle_lost(Publisher& pub, kenka_net_MatchPhase phase, std::uint64_t tick, double t) {
  std::vector<dds_instance_handle_t> gone;
  {
    std::lock_guard<std::mutex> g(lost_mutex_);
    gone.swap(lost_);
  }
  for (dds_instance_handle_t h : gone) {
    auto it = writer_owner_.find(h);
    if (it == writer_owner_.end()) continue;
    for (int i = 0; i < static_cast<int>(slots_.size()); ++i) {
      if (!slots_[i].bot && slots_[i].participant == it->second) disconnect(pub, phase, tick, i, "its client is gone");
    }
  }
  // A client that stops sending without going away (stalled, or its lease not yet out); one
  // that has not sent yet gets longer (it may still be building its copy of the world).
  for (int i = 0; i < static_cast<int>(slots_.size()); ++i) {
    const double quiet_s = slots_[i].heard ? 2.0 : 10.0;
    if (!slots_[i].bot && slots_[i].connected && phase == kenka_net_RUNNING && t - slots_[i].last_input_s > quiet_s) {
      disconnect(pub, phase, tick, i, slots_[i].heard ? "no input for 2 s" : "no input in the 10 s after joining");
    }
  }
}

void SlotTable::start_quiet_clock(const std::function<double()>& now_s) {
  for (Slot& sl : slots_) sl.last_input_s = now_s();
}

Inputs SlotTable::inputs(const Match& match) {
  Inputs in;
  BotSettings bs;
  bs.seed = set_.config.seed;
  for (int i = 0; i < static_cast<int>(slots_.size()); ++i) {
    const Slot& s = slots_[i];
    if (s.bot) {
      in.players.push_back(bot_input(s.kind, match.model, match.state, i, bs));
      input_age_[i] = 0;
    } else if (s.connected) {
      in.players.push_back(gate_.input_for(i, match.state.tick, input_age_[i]));
    } else {
      // Nobody at the device: the hand stays where it was, nobody walks or reels.
      PlayerInput hold;
      hold.workspace_m = match.state.players[i].workspace_m;
      in.players.push_back(hold);
    }
  }
  gate_.forget_before(match.state.tick);
  return in;
}

}  // namespace kenka::server
