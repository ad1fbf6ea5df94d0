// Every kenka IDL message as the host and the client decode it (issue #34). The input's first
// byte picks the topic (bits 0-2: 0 Announcement, 1 JoinRequest, 2 JoinReply, 3 PlayerInput,
// 4 Snapshot, 5 MatchEvent, 6 HapticFeed, 7 KiteOffer or, with bit 4, KiteTexture) and bit 3
// says "seal it"; the rest is
// the payload of a DDS DATA submessage: the 4-byte encapsulation header and the CDR. It goes
// through Cyclone DDS's own receive path for the generated type (cdr_support.hpp: normalize,
// key, read), and a sample DDS would deliver then through what the receiving side does with it:
//   Announcement  the client's discovery and poll: the self-signed check (wire_auth
//                 authentic), the match id and the roster's names (WorldView::name_player),
//                 and, once authentic, the announced config (config_from_text)
//   JoinRequest   the host's slot table: the name sanitised (sanitise_name), the kind, the proof
//                 (authentic under the key it presents), the session agreed with its X25519 key
//   JoinReply     the client: authentic under the host's key, the reason, the session
//   PlayerInput   the host's input gate (InputGate::offer for a bound player, input_for,
//                 forget_before)
//   Snapshot      the client: the MAC of a player's stream or the public stream's signature,
//                 then WorldView::apply on a copy of a real client's world and kite_at
//   MatchEvent    the client: authentic, the text, a joined player named
//   HapticFeed    the client: authentic under the session key for this match
//   KiteOffer     the host's kite offers: authentic under the key it names, then the kite
//                 judged as a join would judge it (own_kite_problem: the loader, the limits)
//   KiteTexture   the client: authentic under the host's key, the picture held to its limits
//                 and offered to a world whose config records none like it
// Samples from the fuzz bytes never carry a valid signature or MAC; with "seal it" the harness
// signs or MACs the sample with the keys the checks expect (as a peer that holds them, a player
// or a host gone bad, would), so that what lies behind the checks is fuzzed too. A sample DDS
// drops, a check that fails, a ReplayError or AssetError from the config are correct outcomes;
// anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "client/world_view.hpp"
#include "kenka/asset_error.hpp"
#include "kenka/design_rules.hpp"
#include "kenka/replay.hpp"
#include "protocol/kenka.h"
#include "protocol/keys.hpp"
#include "protocol/wire_auth.hpp"
#include "server/input_gate.hpp"
#include "server/kite_offers.hpp"
#include "server/player_name.hpp"
#include "tests/fuzz/cdr_support.hpp"
#include "tests/fuzz/client_world.hpp"
#include "tests/fuzz/fuzz_keys.hpp"
#include "tests/fuzz/fuzz_support.hpp"

using namespace kenka;

namespace {

constexpr const char* kMatch = "fuzz-match";
constexpr const char* kParticipant = "fuzz-participant";
constexpr int kGatePlayers = 4;
constexpr std::uint64_t kNowTick = 1000;

struct Keys {
  net::SigningKey host = fuzz::fixed_signing_key(1), client = fuzz::fixed_signing_key(2);
  net::SessionKey session = fuzz::fixed_session_key(3);
  net::KxKey host_kx = fuzz::fixed_kx_key(4), client_kx = fuzz::fixed_kx_key(5);
};

const Keys& keys() {
  static const Keys k;
  return k;
}

std::string text_of(const char* s, std::size_t n) {
  return std::string(s, strnlen(s, n));
}

// Names given to players go to one view kept for the purpose (a name changes nothing else).
client::WorldView& named_view() {
  static client::WorldView v = fuzz::client_world();
  return v;
}

net::Bytes scratch;

void announcement(kenka_net_Announcement& a, bool seal) {
  if (seal) {
    net::put_key(a.host_sign_key, keys().host.public_key);
    net::seal(a, keys().host, scratch);
  }
  const net::PublicKey sign = net::key_of(a.host_sign_key);
  const bool ok = net::authentic(a, sign, scratch);
  (void)net::fingerprint(sign);
  (void)text_of(a.match_id, sizeof a.match_id);
  (void)text_of(a.arena, sizeof a.arena);
  const std::string config = a.config ? a.config : "";
  fuzz::note(ok ? "announcement authentic" : "announcement not authentic");
  if (!ok) return;
  for (std::uint32_t i = 0; i < a.players._length; ++i) {
    const std::string name = text_of(a.players._buffer[i].name, sizeof a.players._buffer[i].name);
    (void)text_of(a.players._buffer[i].kite, sizeof a.players._buffer[i].kite);
    if (!name.empty()) named_view().name_player(static_cast<int>(i), name);
  }
  try {
    std::string arena_ref;
    (void)config_from_text(config, "the host's announced config", arena_ref);
    fuzz::note("announced config read");
  } catch (const ReplayError& e) {
    fuzz::note(std::string("announced config refused: ") + e.what());
  } catch (const AssetError& e) {
    fuzz::note(std::string("announced config refused: ") + e.what());
  }
}

void join_request(kenka_net_JoinRequest& r, bool seal) {
  if (seal) {
    net::put_key(r.client_sign_key, keys().client.public_key);
    net::seal(r, keys().client, scratch);
  }
  const server::SaneName sane = server::sanitise_name(std::string_view(r.name, strnlen(r.name, sizeof r.name)));
  (void)sane;
  const std::string kind(r.client_kind, strnlen(r.client_kind, sizeof r.client_kind));
  (void)(kind == "spectator");
  if (!net::authentic(r, net::key_of(r.client_sign_key), scratch)) return fuzz::note("join request not authentic");
  const net::Session s = net::host_session(keys().host_kx, net::key_of(r.client_kx_key));
  fuzz::note(std::string("join request authentic, session ") + (s.valid ? "agreed" : "refused"));
}

void join_reply(kenka_net_JoinReply& r, bool seal) {
  if (seal) net::seal(r, keys().host, scratch);
  (void)text_of(r.match_id, sizeof r.match_id);
  if (!net::authentic(r, keys().host.public_key, scratch)) return fuzz::note("join reply not authentic");
  fuzz::note("join reply authentic");
  (void)text_of(r.reason, sizeof r.reason);
  (void)net::client_session(keys().client_kx, keys().host_kx.public_key);
}

void player_input(kenka_net_PlayerInput& p, bool seal) {
  if (seal) net::seal(p, keys().session, scratch);
  server::InputGate gate(kGatePlayers, 120);
  for (int i = 0; i < kGatePlayers; ++i) gate.bind(i, kParticipant, keys().session);
  const server::Offer o = gate.offer(p, kParticipant, kNowTick, 1.0);
  fuzz::note(std::string("input ") + (o.accepted ? "taken" : "refused") + (o.refused ? std::string(": ") + o.refused : ""));
  for (int i = 0; i < kGatePlayers; ++i) {
    int age = 0;
    (void)gate.input_for(i, kNowTick, age);
    (void)gate.input_for(i, kNowTick + 200, age);
  }
  gate.forget_before(kNowTick);
  (void)gate.counters().rejected();
}

void snapshot(kenka_net_Snapshot& s, bool seal) {
  // The auth that DDS allocated is put back before the sample is freed.
  const dds_sequence_octet received = s.auth;
  net::Bytes storage;
  const bool mac = s.auth._length == kenka_net_kStreamMacBytes;
  if (seal) {
    if (mac) net::seal_mac(s, keys().session, scratch, storage);
    else net::seal_signature(s, keys().host, scratch, storage);
  }
  (void)text_of(s.match_id, sizeof s.match_id);
  const bool ok = mac ? net::authentic_mac(s, keys().session, scratch)
                      : net::authentic_signature(s, keys().host.public_key, scratch);
  fuzz::note(ok ? "snapshot authentic" : "snapshot not authentic");
  if (ok) {
    client::WorldView view = fuzz::client_world();
    const std::string why = view.apply(s);
    if (why.empty()) {
      for (int p = 0; p < view.players(); ++p) (void)view.kite_at(p, static_cast<double>(s.tick) - 0.5);
    }
    fuzz::note(why.empty() ? "snapshot applied" : "snapshot refused: " + why);
  }
  s.auth = received;
}

void match_event(kenka_net_MatchEvent& e, bool seal) {
  if (seal) net::seal(e, keys().host, scratch);
  (void)text_of(e.match_id, sizeof e.match_id);
  if (!net::authentic(e, keys().host.public_key, scratch)) return fuzz::note("event not authentic");
  fuzz::note("event authentic");
  const std::string text = text_of(e.text, sizeof e.text);
  if (e.kind == kenka_net_JOINED || e.kind == kenka_net_TAKEN_OVER) named_view().name_player(e.player, text);
}

void haptic_feed(kenka_net_HapticFeed& h, bool seal) {
  if (seal) net::seal(h, kMatch, keys().session, scratch);
  if (!net::authentic(h, kMatch, keys().session, scratch)) return fuzz::note("feed not authentic");
  fuzz::note("feed authentic");
  volatile double d = Vec3(h.direction[0], h.direction[1], h.direction[2]).norm() + h.tension_n + h.stiffness_n_m;
  (void)d;
}

void kite_offer(kenka_net_KiteOffer& o, bool seal) {
  if (seal) {
    net::put_key(o.client_sign_key, keys().client.public_key);
    net::seal(o, keys().client, scratch);
  }
  if (!net::authentic(o, scratch)) return fuzz::note("kite offer not authentic");
  server::OwnKite k;
  k.name = text_of(o.kite, sizeof o.kite);
  k.design = text_of(o.design, sizeof o.design);
  k.picture.assign(reinterpret_cast<const char*>(o.picture._buffer), o.picture._length);
  const std::string why = server::own_kite_problem(k);
  fuzz::note(why.empty() ? "kite offer taken" : "kite offer refused: " + why);
}

void kite_texture(kenka_net_KiteTexture& t, bool seal) {
  if (seal) net::seal(t, keys().host, scratch);
  if (!net::authentic(t, keys().host.public_key, scratch)) return fuzz::note("kite picture not authentic");
  const std::string png(reinterpret_cast<const char*>(t.picture._buffer), t.picture._length);
  const std::string why = texture_problem(png);
  fuzz::note(why.empty() ? "kite picture within its limits" : "kite picture refused: " + why);
  (void)named_view().attach_pictures({{text_of(t.kite, sizeof t.kite), png}});
}

template <typename T>
void decode(const fuzz::CdrType& type, const std::uint8_t* payload, std::size_t size, bool seal,
            void (*use)(T&, bool)) {
  std::vector<std::max_align_t> store(sizeof(T) / sizeof(std::max_align_t) + 1);
  T* sample = reinterpret_cast<T*>(store.data());
  std::memset(sample, 0, sizeof(T));
  if (type.receive(payload, size, sample)) use(*sample, seal);
  else fuzz::note(std::string(type.desc().m_typename) + ": DDS drops it");
  type.free_contents(sample);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::use_source_assets();
  (void)keys();
  (void)named_view();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fuzz::CdrType announcement_t(kenka_net_Announcement_desc), join_request_t(kenka_net_JoinRequest_desc),
      join_reply_t(kenka_net_JoinReply_desc), player_input_t(kenka_net_PlayerInput_desc),
      snapshot_t(kenka_net_Snapshot_desc), match_event_t(kenka_net_MatchEvent_desc),
      haptic_feed_t(kenka_net_HapticFeed_desc), kite_offer_t(kenka_net_KiteOffer_desc),
      kite_texture_t(kenka_net_KiteTexture_desc);
  if (size < 1) return 0;
  const bool seal = data[0] & 8;
  const std::uint8_t* p = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] & 7) {
    case 0: decode(announcement_t, p, n, seal, announcement); break;
    case 1: decode(join_request_t, p, n, seal, join_request); break;
    case 2: decode(join_reply_t, p, n, seal, join_reply); break;
    case 3: decode(player_input_t, p, n, seal, player_input); break;
    case 4: decode(snapshot_t, p, n, seal, snapshot); break;
    case 5: decode(match_event_t, p, n, seal, match_event); break;
    case 6:
      decode(haptic_feed_t, p, n, seal, haptic_feed);
      break;
    default:
      if (data[0] & 16)
        decode(kite_texture_t, p, n, seal, kite_texture);
      else
        decode(kite_offer_t, p, n, seal, kite_offer);
      break;
  }
  return 0;
}
