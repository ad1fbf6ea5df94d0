#include "server/slot_table.hpp"

#include <algorithm>
#include <cstring>

#include "protocol/dds_util.hpp"
#include "server/publisher.hpp"

namespace kenka::server {

SlotTable::SlotTable(const HostSettings& set, const HostLog& log)
    : set_(set),
      log_(log),
      gate_(static_cast<int>(set.config.players.size()), set.tick_hz),
      token_rng_(std::random_device{}()) {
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
  incarnation_ = token_rng_();
}

SlotTable::~SlotTable() {
  if (listener_) dds_delete_listener(listener_);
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

void SlotTable::open(dds_entity_t participant, const net::Topics& topics) {
  reply_w_ = net::make_writer(participant, topics.join_reply, net::QosKind::Join);
  join_r_ = net::make_reader(participant, topics.join_request, net::QosKind::Join);
  listener_ = dds_create_listener(this);
  dds_lset_liveliness_changed(listener_, on_liveliness);
  dds_lset_subscription_matched(listener_, on_matched);
  input_r_ = net::make_reader(participant, topics.input, net::QosKind::InputReader, listener_);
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

std::string SlotTable::owner_of(dds_instance_handle_t h, dds_entity_t reader) {
  auto it = writer_owner_.find(h);
  if (it != writer_owner_.end()) return it->second;
  dds_guid_t g;
  if (!net::writer_participant(reader, h, g)) return std::string();
  return writer_owner_[h] = net::guid_text(g);
}

void SlotTable::handle_joins(Publisher& pub, kenka_net_MatchPhase phase, std::uint64_t tick,
                             const std::function<double()>& now_s) {
  void* samples[16] = {nullptr};
  dds_sample_info_t infos[16];
  for (;;) {
    const dds_return_t n = dds_take(join_r_, samples, infos, 16, 16);
    if (n <= 0) break;
    for (int k = 0; k < n; ++k) {
      if (!infos[k].valid_data) continue;
      const auto* r = static_cast<const kenka_net_JoinRequest*>(samples[k]);
      if (std::strncmp(r->match_id, set_.match_id.c_str(), sizeof r->match_id) != 0) continue;  // another match's
      dds_guid_t g;
      if (!net::writer_participant(join_r_, infos[k].publication_handle, g)) continue;
      const std::string who = net::guid_text(g);
      const auto key = std::make_pair(who, r->nonce);
      if (auto it = replies_.find(key); it != replies_.end()) {  // a repeated request: the same answer
        net::check(dds_write(reply_w_, &it->second), "writing a join reply");
        continue;
      }
      kenka_net_JoinReply reply{};
      net::put(reply.match_id, set_.match_id);
      reply.nonce = r->nonce;
      reply.incarnation = incarnation_;
      reply.player = -1;
      std::string name(r->name, strnlen(r->name, sizeof r->name));
      // A name goes into the replay's config text, a line with fields split at '|'.
      for (char& ch : name) {
        if (ch == '|' || static_cast<unsigned char>(ch) < 0x20) ch = '_';
      }
      const std::string kind(r->client_kind, strnlen(r->client_kind, sizeof r->client_kind));
      std::string why;
      int player = -1;
      if (r->protocol != kenka_net_kProtocolVersion) {
        why = "protocol " + std::to_string(r->protocol) + "; this host speaks " +
              std::to_string(kenka_net_kProtocolVersion);
      } else if (phase == kenka_net_OVER || phase == kenka_net_CLOSING) {
        why = "the match is over";
      } else if (kind == "spectator") {
        reply.accepted = true;
      } else if (r->rejoin_token != 0) {
        const int p = r->rejoin_player;
        if (p < 0 || p >= static_cast<int>(slots_.size()) || slots_[p].bot || !slots_[p].joined ||
            slots_[p].token != r->rejoin_token) {
          why = "no player " + std::to_string(p) + " with that token";
        } else {
          player = p;
        }
      } else if (kind != "player" && kind != "bot") {
        why = "unknown client kind '" + kind + "' (player, bot, spectator)";
      } else if (name.empty()) {
        why = "a player needs a name";
      } else {
        for (int i = 0; i < static_cast<int>(slots_.size()); ++i) {
          if (!slots_[i].joined) {
            player = i;
            break;
          }
        }
        if (player < 0) why = "the match is full (" + std::to_string(slots_.size()) + " slots)";
      }
      if (player >= 0) {
        Slot& s = slots_[player];
        const bool rejoin = s.joined;
        if (!rejoin) {
          s.token = token_rng_() | 1u;  // never 0 (0 asks for a new slot)
          s.name = name;
        }
        s.joined = s.connected = true;
        s.heard = false;
        s.participant = who;
        s.last_input_s = now_s();
        gate_.bind(player, who, s.token);
        reply.accepted = true;
        reply.player = static_cast<std::int16_t>(player);
        reply.token = s.token;
        log_((rejoin ? "rejoined: " : "joined: ") + s.name + " as player " + std::to_string(player) +
                 (kind == "bot" ? " (bot)" : ""),
             Json{{"event", rejoin ? "rejoined" : "joined"},
                  {"player", player},
                  {"name", s.name},
                  {"kind", kind},
                  {"tick", tick}});
        pub.event(tick, kenka_net_JOINED, player, -1, 0.0, s.name);
        pub.announce(phase);
      } else if (!reply.accepted) {
        net::put(reply.reason, why);
        log_("refused: " + (name.empty() ? std::string("a client") : name) + ": " + why,
             Json{{"event", "refused"}, {"name", name}, {"why", why}});
      }
      replies_[key] = reply;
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
      std::vector<GateFrame> frames(s->frames._length);
      for (std::uint32_t j = 0; j < s->frames._length; ++j) {
        const kenka_net_InputFrame& f = s->frames._buffer[j];
        GateFrame& g = frames[j];
        g.tick = f.tick;
        std::memcpy(g.workspace_m, f.workspace_m, sizeof g.workspace_m);
        g.reel_rate_m_s = f.reel_rate_m_s;
        std::memcpy(g.walk_m_s, f.walk_m_s, sizeof g.walk_m_s);
        g.buttons = f.buttons;
      }
      const Offer offer = gate_.offer(s->player, who, s->token, frames, tick, t);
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
