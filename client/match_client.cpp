#include "client/match_client.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>
#include <thread>
#include <type_traits>

#include "client/match_directory.hpp"
#include "protocol/wire_auth.hpp"

namespace kenka::client {

namespace {

template <typename T, typename F>
void take_all(dds_entity_t reader, F&& each) {
  void* samples[32] = {nullptr};
  dds_sample_info_t infos[32];
  for (;;) {
    const dds_return_t n = dds_take(reader, samples, infos, 32, 32);
    if (n <= 0) return;
    for (int k = 0; k < n; ++k) {
      if (!infos[k].valid_data) continue;
      if constexpr (std::is_invocable_v<F, const T&, const dds_sample_info_t&>)
        each(*static_cast<const T*>(samples[k]), infos[k]);
      else
        each(*static_cast<const T*>(samples[k]));
    }
    dds_return_loan(reader, samples, n);
  }
}

std::string text_of(const char* s, std::size_t n) {
  return std::string(s, strnlen(s, n));
}

}  // namespace

MatchClient::MatchClient(ClientSettings settings, const AeroTable& aero) : set_(std::move(settings)), aero_(aero) {
  participant_ = net::Owned(net::make_participant(set_.domain, set_.secure.dir));
  topics_ = net::make_topics(participant_.get(), set_.kind != "spectator");
  ann_r_ = net::make_reader(participant_.get(), topics_.announcement, net::QosKind::Announcement);
  reply_r_ = net::make_reader(participant_.get(), topics_.join_reply, net::QosKind::Join);
  snap_r_ = net::make_reader(participant_.get(), topics_.snapshot, net::QosKind::Snapshot);
  event_r_ = net::make_reader(participant_.get(), topics_.event, net::QosKind::Event);
  texture_r_ = net::make_reader(participant_.get(), topics_.kite_texture, net::QosKind::KiteTexture);
  waitset_ = net::check(dds_create_waitset(participant_.get()), "creating a waitset");
  for (dds_entity_t r : {snap_r_, event_r_, ann_r_}) {
    const dds_entity_t cond = net::check(dds_create_readcondition(r, DDS_ANY_STATE), "creating a read condition");
    net::check(dds_waitset_attach(waitset_, cond, r), "attaching a read condition");
  }
}

void MatchClient::wait(double timeout_s) {
  dds_waitset_wait(waitset_, nullptr, 0, static_cast<dds_duration_t>(std::max(0.0, timeout_s) * 1e9));
}

MatchClient::~MatchClient() {
  participant_.reset();
}

bool MatchClient::from_host(dds_entity_t reader, const dds_sample_info_t& info) {
  const auto key = std::make_pair(reader, info.publication_handle);
  auto it = writer_is_host_.find(key);
  if (it != writer_is_host_.end()) return it->second;
  dds_guid_t g;
  const bool host = net::writer_participant(reader, info.publication_handle, g) && net::guid_text(g) == host_guid_;
  if (writer_is_host_.size() < 4096) writer_is_host_[key] = host;
  return host;
}

void MatchClient::check_host_alive() {
  const auto now = Clock::now();
  if (now - last_alive_check_ < std::chrono::milliseconds(250)) return;
  last_alive_check_ = now;
  // The host's announcement writer goes with its participant (killed: when its lease runs out).
  dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(ann_r_, host_ann_);
  if (!e) {
    host_gone_ = true;
    why_ = rival_seen_ ? "the host is gone, and another host (another key) now announces the match: it restarted?"
                       : "the host is gone (its DDS participant left or stopped answering)";
    return;
  }
  dds_builtintopic_free_endpoint(e);
  const auto since = std::max(last_snapshot_at_, running_since_);
  if (phase_ == kenka_net_RUNNING && running_since_ != Clock::time_point{} &&
      std::chrono::duration<double>(now - since).count() > set_.host_silence_s) {
    host_gone_ = true;
    char text[96];
    std::snprintf(text, sizeof text, "the host is gone (no snapshot from it for %.0f s)", set_.host_silence_s);
    why_ = text;
  }
}

bool MatchClient::find_match() {
  struct Seen {
    kenka_net_MatchPhase phase;
    std::uint64_t incarnation;
    std::uint32_t protocol;
    std::string config;
    int tick_hz, snapshot_hz;
    net::PublicKey sign, kx;
    dds_instance_handle_t writer;
    client::ListedMatch listed;  // for --any
  };
  // By match, then by the announcing participant: two hosts may claim one match id.
  std::map<std::string, std::map<std::string, Seen>> seen;
  std::uint64_t unsigned_seen = 0, unpinned = 0;
  std::set<dds_instance_handle_t> writers;  // every announcer heard from, whatever it said
  const auto t0 = Clock::now();
  Clock::time_point first{};
  const auto list = [&](const std::map<std::string, std::map<std::string, Seen>>& m) {
    std::string names;
    for (const auto& [id, hosts] : m) names += (names.empty() ? "" : ", ") + id;
    return names;
  };
  for (;;) {
    take_all<kenka_net_Announcement>(ann_r_, [&](const kenka_net_Announcement& a, const dds_sample_info_t& info) {
      writers.insert(info.publication_handle);
      const net::PublicKey sign = net::key_of(a.host_sign_key);
      if (a.protocol == kenka_net_kProtocolVersion && !net::authentic(a, sign, scratch_)) {
        ++unsigned_seen;
        return;
      }
      if (!set_.host_key.empty() && !net::fingerprint_matches(set_.host_key, sign)) {
        ++unpinned;
        return;
      }
      dds_guid_t g;
      if (!net::writer_participant(ann_r_, info.publication_handle, g)) return;
      Seen s{a.phase,
             a.incarnation,
             a.protocol,
             a.config ? a.config : "",
             a.tick_hz,
             a.snapshot_hz,
             sign,
             net::key_of(a.host_kx_key),
             info.publication_handle,
             {}};
      s.listed.id = text_of(a.match_id, sizeof a.match_id);
      s.listed.protocol = a.protocol;
      s.listed.label = net::printable_text(a.label);
      s.listed.phase = a.phase;
      s.listed.slots = a.slots;
      s.listed.free_slots = std::min<int>(a.free_slots, a.slots);
      s.listed.start_in_s = a.start_in_s;
      seen[text_of(a.match_id, sizeof a.match_id)][net::guid_text(g)] = s;
    });
    const double waited = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!seen.empty() && first == Clock::time_point{}) first = Clock::now();
    std::string pick;
    // Give other hosts' announcements a moment to arrive before taking the only one (or the
    // only host of the one named): every announcer matched so far has been heard from, or
    // 1.5 s have passed since the first (one still being discovered may not show as matched).
    const double since_first = std::chrono::duration<double>(Clock::now() - first).count();
    dds_subscription_matched_status_t matched{};
    dds_get_subscription_matched_status(ann_r_, &matched);
    const bool settled = !seen.empty() && since_first > 0.3 &&
                         (writers.size() >= static_cast<std::size_t>(matched.current_count) || since_first > 1.5);
    if (!set_.match_id.empty()) {
      if (seen.count(set_.match_id) && settled) pick = set_.match_id;
    } else if (set_.any) {
      // Of the matches one host announces (a match two claim is passed over), the soonest.
      std::vector<client::ListedMatch> open;
      for (const auto& [id, hosts] : seen)
        if (hosts.size() == 1) open.push_back(hosts.begin()->second.listed);
      if (settled)
        if (const client::ListedMatch* m = client::soonest_free(open, set_.label)) pick = m->id;
    } else if (settled) {
      if (seen.size() > 1)
        throw net::NetError("several matches are announced (" + list(seen) + "): say which with --match");
      pick = seen.begin()->first;
    }
    if (!pick.empty()) {
      const auto& hosts = seen[pick];
      if (hosts.size() > 1) {
        std::string keys;
        for (const auto& [guid, h] : hosts) keys += (keys.empty() ? "" : ", ") + net::fingerprint(h.sign);
        throw net::NetError("match " + pick + " is announced by " + std::to_string(hosts.size()) + " hosts (keys " +
                            keys + "): pin the one you mean with --host-key");
      }
      const auto& [guid, s] = *hosts.begin();
      if (s.protocol != kenka_net_kProtocolVersion) {
        throw net::NetError("match " + pick + " speaks protocol " + std::to_string(s.protocol) +
                            "; this client speaks " + std::to_string(kenka_net_kProtocolVersion));
      }
      match_id_ = pick;
      host_guid_ = guid;
      host_sign_ = s.sign;
      host_kx_ = s.kx;
      host_ann_ = s.writer;
      incarnation_ = s.incarnation;
      config_text_ = s.config;
      phase_ = s.phase;
      tick_hz_ = std::max(1, s.tick_hz);
      tick_clock_.set_tick_hz(tick_hz_);
      snapshot_hz_ = std::max(1, s.snapshot_hz);
      if (phase_ == kenka_net_RUNNING) running_since_ = Clock::now();
      return true;
    }
    if (waited > set_.find_timeout_s) {
      std::string also;
      if (unpinned) also = " (announcements under other keys than --host-key " + set_.host_key + " were passed over)";
      if (unsigned_seen)
        also += " (" + std::to_string(unsigned_seen) + " announcements whose signature did not verify were dropped)";
      if (set_.any) {
        throw net::NetError("no match with a free slot" + (set_.label.empty() ? "" : " labelled " + set_.label) +
                            " on domain " + std::to_string(set_.domain) + " within " +
                            std::to_string(static_cast<int>(set_.find_timeout_s)) + " s" +
                            (seen.empty() ? std::string() : " (announced: " + list(seen) + ")") + also);
      }
      if (!set_.match_id.empty() && !seen.empty()) {
        throw net::NetError("no match '" + set_.match_id + "' on domain " + std::to_string(set_.domain) +
                            " (announced: " + list(seen) + ")" + also);
      }
      throw net::NetError("no match announced on domain " + std::to_string(set_.domain) + " within " +
                          std::to_string(static_cast<int>(set_.find_timeout_s)) +
                          " s (is `kenka host` running there?)" + also);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

void MatchClient::join() {
  const auto began = Clock::now();
  find_match();
  // The world first (it takes a moment: the wind spins up), so that a player is ready to play
  // when the host counts it in.
  world_ = std::make_unique<WorldView>(config_text_, aero_);
  identity_ = set_.has_identity ? set_.identity : net::SigningKey::generate();
  // Secure mode: requests and inputs go in this client's own partition, named after its
  // certificate (its permissions allow no other); the default partition otherwise.
  from_ = participant_.get();
  if (set_.secure.on()) {
    dds_qos_t* q = dds_create_qos();
    const std::string part = net::from_partition(match_id_, set_.secure.name);
    dds_qset_partition1(q, part.c_str());
    from_ = net::check(dds_create_publisher(participant_.get(), q, nullptr), "creating this client's publisher");
    dds_delete_qos(q);
  }
  req_w_ = net::make_writer(from_, topics_.join_request, net::QosKind::Join);
  kx_ = net::KxKey::generate();
  kenka_net_JoinRequest req{};
  net::put(req.match_id, match_id_);
  req.nonce = net::random_u64();
  req.protocol = kenka_net_kProtocolVersion;
  net::put(req.name, set_.name);
  net::put(req.client_kind, set_.kind);
  req.incarnation = incarnation_;
  net::put_key(req.client_sign_key, identity_.public_key);
  net::put_key(req.client_kx_key, kx_.public_key);
  req.rejoin_player = static_cast<std::int16_t>(set_.rejoin_player);
  if (!set_.kite_design.empty() && set_.rejoin_player < 0) req.kite_offer = offer_kite();
  net::seal(req, identity_, scratch_);
  // The host's reader may not have matched ours yet: wait for the match, then ask (again now
  // and then; the host answers a repeated request with the same reply). A rejoin is asked a
  // challenge first, and answers it with a new request.
  const auto t0 = Clock::now();
  auto asked = Clock::time_point{};
  bool challenged = false;
  for (;;) {
    dds_publication_matched_status_t st;
    dds_get_publication_matched_status(req_w_, &st);
    if (st.current_count > 0 && Clock::now() - asked > std::chrono::seconds(1)) {
      net::check(dds_write(req_w_, &req), "sending the join request");
      asked = Clock::now();
    }
    bool got = false, again = false;
    take_all<kenka_net_JoinReply>(reply_r_, [&](const kenka_net_JoinReply& r, const dds_sample_info_t& info) {
      if (got || again || r.nonce != req.nonce || text_of(r.match_id, sizeof r.match_id) != match_id_) return;
      // Only the bound host's, signed by its key, for the key this request presented.
      if (!from_host(reply_r_, info)) {
        ++dropped_.foreign;
        return;
      }
      if (!net::authentic(r, host_sign_, scratch_) ||
          std::memcmp(r.client_kx_key, req.client_kx_key, sizeof req.client_kx_key) != 0) {
        ++dropped_.forged;
        return;
      }
      if (r.answer == kenka_net_JOIN_CHALLENGE && set_.rejoin_player >= 0 && !challenged) {
        challenged = true;
        again = true;
        std::memcpy(req.challenge, r.challenge, sizeof req.challenge);
        req.nonce = net::random_u64();
        net::seal(req, identity_, scratch_);
        return;
      }
      got = true;
      if (r.answer != kenka_net_JOIN_ACCEPTED) {
        why_ = text_of(r.reason, sizeof r.reason);
        if (why_.empty()) why_ = "no reason given";
        return;
      }
      player_ = r.player;
      join_seq_ = r.event_seq;
    });
    if (again) {
      net::check(dds_write(req_w_, &req), "answering the host's challenge");
      asked = Clock::now();
      continue;
    }
    if (got) break;
    if (std::chrono::duration<double>(Clock::now() - t0).count() > set_.find_timeout_s) {
      throw net::NetError("no reply from the host of match " + match_id_ + " within " +
                          std::to_string(static_cast<int>(set_.find_timeout_s)) + " s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // Every reply to every client comes to this reader: it is not needed any more. The request
  // writer stays: the host counts a spectator's seat by it.
  dds_delete(reply_r_);
  reply_r_ = 0;
  if (!why_.empty()) throw net::NetError("match " + match_id_ + " refused to let us join: " + why_);
  if (player_ >= 0) {
    session_ = net::client_session(kx_, host_kx_);
    if (!session_.valid) throw net::NetError("the host's X25519 key is not one a session can be agreed with");
    input_w_ = net::make_writer(from_, topics_.input, net::QosKind::InputWriter);
    const std::string part = net::player_partition(match_id_, player_);
    dds_qos_t* q = dds_create_qos();
    dds_qset_partition1(q, part.c_str());
    const dds_entity_t sub = net::check(dds_create_subscriber(participant_.get(), q, nullptr), "creating a subscriber");
    dds_delete_qos(q);
    haptic_r_ = net::make_reader(sub, topics_.haptic, net::QosKind::Haptic);
    // A player's snapshots come in its own stream, within its budget (docs/protocol.md): the
    // public one is not needed any more.
    const dds_entity_t own = net::make_reader(sub, topics_.snapshot, net::QosKind::Snapshot);
    const dds_entity_t cond = net::check(dds_create_readcondition(own, DDS_ANY_STATE), "creating a read condition");
    net::check(dds_waitset_attach(waitset_, cond, own), "attaching a read condition");
    dds_delete(snap_r_);
    snap_r_ = own;
  }
  last_snapshot_at_ = joined_at_ = Clock::now();
  join_s_ = std::chrono::duration<double>(joined_at_ - began).count();
}

std::uint64_t MatchClient::offer_kite() {
  if (set_.kite_design.size() > kenka_net_kMaxDesignBytes)
    throw net::NetError("your kite's design is " + std::to_string(set_.kite_design.size()) +
                        " bytes; the protocol carries at most " + std::to_string(kenka_net_kMaxDesignBytes));
  if (set_.kite_picture.size() > kenka_net_kMaxPictureBytes)
    throw net::NetError("your kite's picture is " + std::to_string(set_.kite_picture.size()) +
                        " bytes; a match takes at most " + std::to_string(kenka_net_kMaxPictureBytes));
  if (set_.kite_name.size() >= sizeof(kenka_net_KiteOffer{}.kite))
    throw net::NetError("your kite's name is longer than 63 bytes");
  offer_w_ = net::make_writer(from_, topics_.kite_offer, net::QosKind::KiteOffer);
  auto offer = std::make_unique<kenka_net_KiteOffer>();  // 16 kB of design: not on the stack
  net::put(offer->match_id, match_id_);
  net::put_key(offer->client_sign_key, identity_.public_key);
  offer->serial = net::random_u64() | 1;  // never 0, which asks for no kite
  net::put(offer->kite, set_.kite_name);
  std::memcpy(offer->design, set_.kite_design.data(), set_.kite_design.size());
  offer->picture._buffer = reinterpret_cast<std::uint8_t*>(set_.kite_picture.data());
  offer->picture._length = offer->picture._maximum = static_cast<std::uint32_t>(set_.kite_picture.size());
  offer->picture._release = false;
  net::seal(*offer, identity_, scratch_);
  // The host's reader first, then the offer, acknowledged: the request that names it comes
  // after, and the host takes offers before requests.
  const auto t0 = Clock::now();
  for (;;) {
    dds_publication_matched_status_t st;
    dds_get_publication_matched_status(offer_w_, &st);
    if (st.current_count > 0) break;
    if (Clock::now() - t0 > std::chrono::duration<double>(set_.find_timeout_s))
      throw net::NetError("the host of match " + match_id_ + " takes no kite offers (is it older than this client?)");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  net::check(dds_write(offer_w_, offer.get()), "sending your kite");
  if (dds_wait_for_acks(offer_w_, static_cast<dds_duration_t>(set_.find_timeout_s * 1e9)) != DDS_RETCODE_OK)
    throw net::NetError("the host did not take your kite within " +
                        std::to_string(static_cast<int>(set_.find_timeout_s)) + " s");
  offer_bytes_ = set_.kite_design.size() + set_.kite_picture.size();
  return offer->serial;
}

void MatchClient::take_pictures() {
  bool fresh = false;
  take_all<kenka_net_KiteTexture>(texture_r_, [&](const kenka_net_KiteTexture& t, const dds_sample_info_t& info) {
    if (text_of(t.match_id, sizeof t.match_id) != match_id_) return;
    if (!from_host(texture_r_, info)) {
      ++dropped_.foreign;
      return;
    }
    if (t.picture._length > kenka_net_kMaxPictureBytes || (t.picture._length && !t.picture._buffer) ||
        !net::authentic(t, host_sign_, scratch_)) {
      ++dropped_.forged;
      return;
    }
    std::string& png = pictures_[text_of(t.kite, sizeof t.kite)];
    png.assign(reinterpret_cast<const char*>(t.picture._buffer), t.picture._length);
    picture_bytes_ += png.size();
    fresh = true;
  });
  if (fresh && world_ && world_->attach_pictures(pictures_)) ++world_generation_;
}

bool MatchClient::poll() {
  take_all<kenka_net_Announcement>(ann_r_, [&](const kenka_net_Announcement& a, const dds_sample_info_t& info) {
    if (text_of(a.match_id, sizeof a.match_id) != match_id_) return;
    if (!from_host(ann_r_, info)) {
      // Another host, or a forger, under this match's id: this client stays with its own.
      ++dropped_.rival_announcements;
      rival_seen_ = true;
      return;
    }
    if (!net::authentic(a, host_sign_, scratch_)) {
      ++dropped_.forged;
      return;
    }
    if (a.phase == kenka_net_RUNNING && phase_ != kenka_net_RUNNING) running_since_ = Clock::now();
    phase_ = a.phase;
    // A player who joined with a kite of their own changes the match's kites (in the lobby):
    // the world is made again with them.
    if (world_ && a.config && config_text_ != a.config) {
      config_text_ = a.config;
      try {
        if (world_->adopt(config_text_)) {
          world_->attach_pictures(pictures_);
          ++world_generation_;
        }
      } catch (const std::exception&) {
        ++dropped_.forged;  // signed by the host, yet not a config this client can build
      }
    }
    free_slots_ = a.free_slots;
    match_s_ = a.match_s;
    // The roster names the players who joined before this client did, as their events would.
    slot_free_.assign(a.players._length, false);
    for (std::uint32_t i = 0; world_ && i < a.players._length; ++i) {
      const std::string name = text_of(a.players._buffer[i].name, sizeof a.players._buffer[i].name);
      if (!name.empty()) world_->name_player(static_cast<int>(i), name);
      slot_free_[i] = name.empty();
    }
  });
  take_pictures();
  take_all<kenka_net_Snapshot>(snap_r_, [&](const kenka_net_Snapshot& s, const dds_sample_info_t& info) {
    if (text_of(s.match_id, sizeof s.match_id) != match_id_) return;
    if (!from_host(snap_r_, info)) {
      ++dropped_.foreign;
      return;
    }
    const bool ok =
        player_ >= 0 ? net::authentic_mac(s, session_.rx, scratch_) : net::authentic_signature(s, host_sign_, scratch_);
    if (!ok) {
      ++dropped_.forged;
      return;
    }
    const std::string bad = world_->apply(s);
    if (!bad.empty()) {
      ++rejected_snapshots_;
      return;
    }
    if (snapshot_bytes_ == 0) first_snapshot_s_ = std::chrono::duration<double>(Clock::now() - joined_at_).count();
    snapshot_bytes_ += net::snapshot_payload_bytes(s);
    if (s.tick > last_snapshot_tick_) {
      last_snapshot_tick_ = s.tick;
      last_snapshot_at_ = Clock::now();
      tick_clock_.add(last_snapshot_at_, s.sent_us, s.tick);
    }
    const net::KiteView* own = player_ >= 0 ? world_->last().kite_of(player_) : nullptr;
    if (own && world_->last().tick == s.tick) {
      const int age = own->input_age;
      if (age >= 0 && s.tick >= 1u + age) {
        const std::uint64_t applied = s.tick - 1 - age;
        const auto now = Clock::now();
        // The step that made this snapshot was for tick - 1: if an input was sent for it, did it
        // come in time?
        const bool sent_for_it =
            std::any_of(pending_.begin(), pending_.end(), [&](const auto& p) { return p.first == s.tick - 1; });
        if (sent_for_it) tick_clock_.note_input(applied >= s.tick - 1, now);
        while (!pending_.empty() && pending_.front().first <= applied) {
          latencies_ms_.push_back(std::chrono::duration<double, std::milli>(now - pending_.front().second).count());
          pending_.pop_front();
        }
      }
    }
  });
  take_all<kenka_net_MatchEvent>(event_r_, [&](const kenka_net_MatchEvent& e, const dds_sample_info_t& info) {
    if (text_of(e.match_id, sizeof e.match_id) != match_id_) return;
    if (!from_host(event_r_, info)) {
      ++dropped_.foreign;
      return;
    }
    if (!net::authentic(e, host_sign_, scratch_)) {
      ++dropped_.forged;
      return;
    }
    ClientEvent c{e.seq, e.tick, e.kind, e.player, e.other, e.height_m, text_of(e.text, sizeof e.text)};
    early_.push_back(c);
  });
  std::sort(early_.begin(), early_.end(), [](const ClientEvent& a, const ClientEvent& b) { return a.seq < b.seq; });
  while (!early_.empty() && early_.front().seq <= next_event_) {
    if (early_.front().seq == next_event_) {
      const ClientEvent& e = early_.front();
      if ((e.kind == kenka_net_JOINED || e.kind == kenka_net_TAKEN_OVER) && world_)
        world_->name_player(e.player, e.text);
      // A rejoin with this client's key, after this client's own join: its player is not its own any more.
      if (e.kind == kenka_net_TAKEN_OVER && player_ >= 0 && e.player == player_ && e.seq > join_seq_ && !taken_over_) {
        taken_over_ = true;
        char text[160];
        std::snprintf(text, sizeof text,
                      "your kite was taken over at %.1f s by a rejoin with your key from another process",
                      static_cast<double>(e.tick) / tick_hz_);
        why_ = text;
      }
      events_.push_back(e);
      ++next_event_;
    }
    early_.erase(early_.begin());
  }
  if (haptic_r_) {
    take_all<kenka_net_HapticFeed>(haptic_r_, [&](const kenka_net_HapticFeed& h, const dds_sample_info_t& info) {
      if (h.player != player_ || (haptic_.valid && h.tick <= haptic_.tick)) return;
      // A feed drives a force device in someone's hand: only the host's, under the session key.
      if (!from_host(haptic_r_, info) || !net::authentic(h, match_id_, session_.rx, scratch_)) {
        ++dropped_.feeds;
        return;
      }
      haptic_ = {h.tick, h.tension_n, h.stiffness_n_m, Vec3(h.direction[0], h.direction[1], h.direction[2]), true,
                 h.input_tick,
                 // Writer's clock to ours: meaningful where both run on one machine (the bench).
                 1e-6 * static_cast<double>(dds_time() - info.source_timestamp)};
      ++haptic_feeds_;
      haptic_bytes_ += net::haptic_feed_bytes();
    });
  }
  if (taken_over_) return false;
  if (phase_ == kenka_net_OVER) {
    why_ = "the match is over";
    return false;
  }
  if (phase_ == kenka_net_CLOSING) {
    why_ = "the host closed the match";
    return false;
  }
  check_host_alive();
  return !host_gone_;
}

std::vector<ClientEvent> MatchClient::take_events() {
  std::vector<ClientEvent> out;
  out.swap(events_);
  return out;
}

void MatchClient::send(const PlayerInput& in, std::uint64_t tick) {
  if (player_ < 0 || !input_w_) return;
  kenka_net_InputFrame f{};
  f.tick = tick;
  for (int a = 0; a < 3; ++a) f.workspace_m[a] = static_cast<float>(in.workspace_m[a]);
  f.reel_rate_m_s = static_cast<float>(in.reel_rate_m_s);
  f.walk_m_s[0] = static_cast<float>(in.walk_m_s.x());
  f.walk_m_s[1] = static_cast<float>(in.walk_m_s.y());
  f.buttons = in.buttons;
  if (!sent_.empty() && sent_.front().tick == tick) sent_.pop_front();
  sent_.push_front(f);
  while (sent_.size() > 4) sent_.pop_back();
  std::vector<kenka_net_InputFrame> frames(sent_.begin(), sent_.end());
  kenka_net_PlayerInput s{};
  net::put(s.match_id, match_id_);
  s.player = static_cast<std::int16_t>(player_);
  s.serial = ++serial_;
  s.frames._buffer = frames.data();
  s.frames._length = s.frames._maximum = static_cast<std::uint32_t>(frames.size());
  s.frames._release = false;
  net::seal(s, session_.tx, scratch_);
  net::check(dds_write(input_w_, &s), "sending an input");
  pending_.emplace_back(tick, Clock::now());
  while (pending_.size() > 1000) pending_.pop_front();
}

void MatchClient::seal(kenka_net_PlayerInput& sample) {
  net::seal(sample, session_.tx, scratch_);
}

std::uint64_t MatchClient::host_tick_estimate(bool by_arrival) const {
  // By the host's schedule (tick_clock.hpp), or counted on from the newest snapshot's arrival;
  // no further than two snapshots' worth past the newest: a host that falls behind its clock is
  // not run ahead of (its frames would be refused as far ahead).
  const auto now = Clock::now();
  const double most = 2.0 * tick_hz_ / snapshot_hz_;
  double ahead = std::chrono::duration<double>(now - last_snapshot_at_).count() * tick_hz_;
  if (!by_arrival && tick_clock_.known()) {
    ahead = static_cast<double>(tick_clock_.next_tick(now)) - static_cast<double>(last_snapshot_tick_);
  }
  return last_snapshot_tick_ + static_cast<std::uint64_t>(std::clamp(ahead, 0.0, most));
}

std::uint64_t MatchClient::input_tick() const {
  // Within a tick's lead, by the schedule: by the arrival, a snapshot that left late (a long
  // step) would have the next input tagged for the tick before, the last one's tag, and not
  // sent. With a lead of a tick or more each input answers the snapshot before it: by the
  // arrival, so that it goes as that snapshot comes.
  return host_tick_estimate(input_lead_s() >= 1.0 / tick_hz_);
}

}  // namespace kenka::client
