// A rogue for the host's and the clients' trust tests (issues #5 and #33). Two modes:
//
// `player`: joins as a player, then sends what a cheat or a broken client would: inputs for
// another player (MACed under its own session key), from a participant that never joined
// (with a guessed MAC), its own player under a guessed key, a valid sample of its own sent
// again, NaN and out-of-range frames, ticks long past and far ahead, a 10 kHz flood, and
// rejoins of the victim's slot (with its own key, and with a key it cannot sign for). Every
// bad input drives hard (reel out at 5 m/s, walk at full speed) so that one that got through
// would show in the victim's line.
//
// `stranger`: never joins. Writes 200 input instances (player ids the match has and has not),
// a fake announcement, fake snapshots (public and in the victim's partition), fake events and
// a fake haptic feed of 500 N under the real match id, and floods join requests.
//
// `kite`: joins with a kite of its own from the bytes of the files given, unchecked, and says
// what the host answered; `forged-offer`: writes a kite offer whose proof is made up.
//
// `secure`: with a player's certificate from the match's own authority, tries to make writers
// of the host's topics and of inputs in another player's partition; DDS Security refuses them.
//
// Prints one JSON object: what it sent and, in player mode, the victim's line as the snapshots
// showed it before and after.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "client/match_client.hpp"
#include "kenka/scenario.hpp"
#include "protocol/dds_util.hpp"
#include "protocol/keys.hpp"
#include "protocol/secure_mode.hpp"
#include "protocol/topics.hpp"
#include "protocol/wire_auth.hpp"

using namespace kenka;
using namespace kenka::client;
using Clock = std::chrono::steady_clock;

namespace {

kenka_net_PlayerInput input(const std::string& match, int player, std::uint64_t serial, std::uint64_t tick,
                            kenka_net_InputFrame* frame, float reel, float ws) {
  frame->tick = tick;
  frame->workspace_m[0] = frame->workspace_m[1] = frame->workspace_m[2] = ws;
  frame->reel_rate_m_s = reel;
  frame->walk_m_s[0] = 6.0f;
  frame->walk_m_s[1] = 0.0f;
  frame->buttons = 0;
  kenka_net_PlayerInput s{};
  net::put(s.match_id, match);
  s.player = static_cast<std::int16_t>(player);
  s.serial = serial;
  s.frames._buffer = frame;
  s.frames._length = s.frames._maximum = 1;
  s.frames._release = false;
  net::random_bytes(s.mac, sizeof s.mac);  // a guess, unless sealed after
  return s;
}

void pump(MatchClient& c, double seconds) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    c.poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

// Runs `each` at `rate_hz` for `seconds`.
template <typename F>
long paced(double seconds, double rate_hz, F&& each) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  auto next = Clock::now();
  long n = 0;
  while (Clock::now() < end) {
    each();
    ++n;
    next += period;
    std::this_thread::sleep_until(next);
  }
  return n;
}

kenka_net_JoinRequest join_request(const std::string& match, std::uint64_t incarnation, const net::SigningKey& key,
                                   int rejoin, const std::string& name) {
  kenka_net_JoinRequest r{};
  net::put(r.match_id, match);
  r.nonce = net::random_u64();
  r.protocol = kenka_net_kProtocolVersion;
  net::put(r.name, name);
  net::put(r.client_kind, "player");
  r.incarnation = incarnation;
  net::put_key(r.client_sign_key, key.public_key);
  net::put_key(r.client_kx_key, net::KxKey::generate().public_key);
  r.rejoin_player = static_cast<std::int16_t>(rejoin);
  net::Bytes scratch;
  net::seal(r, key, scratch);
  return r;
}

int player_mode(int domain, int victim) {
  const AeroTable aero = AeroTable::load(asset_dir() + "/aero/flat_kite.aero");
  ClientSettings cs;
  cs.name = "rogue";
  cs.domain = domain;
  MatchClient c(cs, aero);
  c.join();
  const std::string match = c.match_id();
  const int me = c.player();
  const dds_entity_t w = net::make_writer(c.participant(), c.topics().input, net::QosKind::InputWriter);
  const dds_entity_t jw = net::make_writer(c.participant(), c.topics().join_request, net::QosKind::Join);
  // A second participant that never joined.
  net::Owned stranger(net::make_participant(domain));
  const net::Topics st = net::make_topics(stranger.get());
  const dds_entity_t w2 = net::make_writer(stranger.get(), st.input, net::QosKind::InputWriter);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // let the host's readers match
  while (!c.running() || !c.world().has_snapshot()) pump(c, 0.05);
  pump(c, 1.0);
  const double victim_line_before = c.world().kite(victim).line_m;
  long sent = 0;
  std::uint64_t serial = 1u << 20;  // above what the rogue's own client sent
  const float nan = std::nanf("");
  // `seal`: MACed under the rogue's session key (else the guess stays).
  auto burst = [&](dds_entity_t writer, int player, bool seal, float reel, float ws, std::int64_t dtick, double seconds,
                   double rate_hz) {
    sent += paced(seconds, rate_hz, [&] {
      kenka_net_InputFrame f;
      const std::int64_t tick = static_cast<std::int64_t>(c.host_tick_estimate()) + dtick;
      kenka_net_PlayerInput s =
          input(match, player, ++serial, static_cast<std::uint64_t>(std::max<std::int64_t>(tick, 0)), &f, reel, ws);
      if (seal) c.seal(s);
      dds_write(writer, &s);
      c.poll();
    });
  };
  burst(w, victim, true, 5.0f, 0.2f, 1, 2.0, 240.0);    // another player, MACed under its own key
  burst(w2, victim, false, 5.0f, 0.2f, 1, 1.0, 240.0);  // from a participant that never joined
  burst(w, me, false, 5.0f, 0.2f, 1, 1.0, 240.0);       // its own player, a guessed MAC
  burst(w, me, true, nan, 0.0f, 1, 1.0, 240.0);         // NaN
  burst(w, me, true, 5.0f, 3.0f, 1, 1.0, 240.0);        // a device 3 m from its centre
  burst(w, me, true, 1.0f, 0.0f, -100000, 1.0, 240.0);  // ticks long past
  burst(w, me, true, 1.0f, 0.0f, 100000, 1.0, 240.0);   // ticks far ahead
  burst(w, me, true, 0.0f, 0.0f, 1, 3.0, 10000.0);      // a 10 kHz flood
  // A valid sample of its own, recorded and sent again and again (its serial is taken).
  {
    kenka_net_InputFrame f;
    kenka_net_PlayerInput s = input(match, me, ++serial, c.host_tick_estimate() + 1, &f, 5.0f, 0.2f);
    c.seal(s);
    dds_write(w, &s);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    sent += paced(1.0, 240.0, [&] {
      dds_write(w, &s);  // the same bytes, MAC and all
      c.poll();
    });
  }
  // Rejoins of the victim's slot: with the rogue's own key (not the victim's), and claiming a
  // key it holds no secret for (its proof cannot verify).
  long rejoins = 0;
  {
    const net::SigningKey own = c.identity();
    kenka_net_JoinRequest r = join_request(match, c.incarnation(), own, victim, "rogue");
    dds_write(jw, &r);
    kenka_net_JoinRequest forged = join_request(match, c.incarnation(), net::SigningKey::generate(), victim, "rogue");
    net::random_bytes(forged.client_sign_key, sizeof forged.client_sign_key);  // not the key that signed it
    dds_write(jw, &forged);
    rejoins = 2;
  }
  pump(c, 1.0);
  const double victim_line_after = c.world().kite(victim).line_m;
  std::printf(
      "{\"mode\":\"player\",\"player\":%d,\"victim\":%d,\"sent\":%ld,\"rejoins\":%ld,\"victim_line_before_m\":%.2f,"
      "\"victim_line_after_m\":%.2f}\n",
      me, victim, sent, rejoins, victim_line_before, victim_line_after);
  return 0;
}

int stranger_mode(int domain, int victim, double seconds) {
  net::Owned p(net::make_participant(domain));
  const net::Topics t = net::make_topics(p.get());
  const dds_entity_t ann_r = net::make_reader(p.get(), t.announcement, net::QosKind::Announcement);
  // Find the real match.
  std::string match;
  std::uint64_t incarnation = 0;
  for (int i = 0; i < 1000 && match.empty(); ++i) {
    void* samples[1] = {nullptr};
    dds_sample_info_t info[1];
    if (dds_take(ann_r, samples, info, 1, 1) > 0) {
      if (info[0].valid_data) {
        const auto* a = static_cast<const kenka_net_Announcement*>(samples[0]);
        match = a->match_id;
        incarnation = a->incarnation;
      }
      dds_return_loan(ann_r, samples, 1);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (match.empty()) throw net::NetError("no match announced");
  const net::SigningKey mine = net::SigningKey::generate();
  net::Bytes scratch;
  const dds_entity_t in_w = net::make_writer(p.get(), t.input, net::QosKind::InputWriter);
  const dds_entity_t ann_w = net::make_writer(p.get(), t.announcement, net::QosKind::Announcement);
  const dds_entity_t snap_w = net::make_writer(p.get(), t.snapshot, net::QosKind::Snapshot);
  const dds_entity_t ev_w = net::make_writer(p.get(), t.event, net::QosKind::Event);
  const dds_entity_t join_w = net::make_writer(p.get(), t.join_request, net::QosKind::Join);
  dds_qos_t* q = dds_create_qos();
  const std::string part = net::player_partition(match, victim);
  dds_qset_partition1(q, part.c_str());
  const dds_entity_t pub = net::check(dds_create_publisher(p.get(), q, nullptr), "a publisher");
  dds_delete_qos(q);
  const dds_entity_t own_snap_w = net::make_writer(pub, t.snapshot, net::QosKind::Snapshot);
  const dds_entity_t hap_w = net::make_writer(pub, t.haptic, net::QosKind::Haptic);
  std::this_thread::sleep_for(std::chrono::milliseconds(700));  // let everyone match
  long inputs = 0, fakes = 0, joins = 0;
  std::uint32_t seq = 100000;
  std::uint64_t serial = 0;
  const long rounds = paced(seconds, 100.0, [&] {
    // 200 input instances: ids 0..199, a guessed MAC each.
    for (int player = 0; player < 200; ++player) {
      kenka_net_InputFrame f;
      kenka_net_PlayerInput s = input(match, player, ++serial, 0, &f, 5.0f, 0.2f);
      dds_write(in_w, &s);
      ++inputs;
    }
    // A fake announcement: the match over, under its own key.
    kenka_net_Announcement a{};
    net::put(a.match_id, match);
    a.protocol = kenka_net_kProtocolVersion;
    a.incarnation = incarnation;
    a.phase = kenka_net_OVER;
    a.slots = 2;
    a.config = const_cast<char*>("");
    net::put_key(a.host_sign_key, mine.public_key);
    net::seal(a, mine, scratch);
    dds_write(ann_w, &a);
    // Fake snapshots (an empty world at a tick far ahead), a fake end and a fake pull of 500 N.
    kenka_net_Snapshot sn{};
    net::put(sn.match_id, match);
    sn.tick = 1u << 30;
    sn.clock_s = 0.0f;
    net::Bytes auth(64, 0x5a);
    sn.auth._buffer = auth.data();
    sn.auth._length = sn.auth._maximum = 64;
    dds_write(snap_w, &sn);
    sn.auth._length = sn.auth._maximum = 16;
    dds_write(own_snap_w, &sn);
    kenka_net_MatchEvent e{};
    net::put(e.match_id, match);
    e.seq = seq++;
    e.kind = kenka_net_END;
    e.player = static_cast<std::int16_t>(victim);
    net::put(e.text, "rogue wins");
    net::seal(e, mine, scratch);
    dds_write(ev_w, &e);
    kenka_net_HapticFeed h{};
    h.player = static_cast<std::int16_t>(victim);
    h.tick = 1u << 30;
    h.tension_n = 500.0f;
    h.stiffness_n_m = 1e5f;
    h.direction[2] = 1.0f;
    dds_write(hap_w, &h);
    fakes += 5;
    // A join flood: 50 requests each round, each a new nonce.
    for (int k = 0; k < 50; ++k) {
      kenka_net_JoinRequest r = join_request(match, incarnation, mine, -1, "flood");
      dds_write(join_w, &r);
      ++joins;
    }
  });
  std::printf("{\"mode\":\"stranger\",\"victim\":%d,\"rounds\":%ld,\"inputs\":%ld,\"fakes\":%ld,\"joins\":%ld}\n",
              victim, rounds, inputs, fakes, joins);
  return 0;
}

// `secure DIR`: a participant with a player's certificate from the match's own authority
// tries to write what only the host may (the announcement, join replies, snapshots, events,
// haptic feeds) and inputs in another player's partition. DDS Security refuses each writer;
// prints which were refused.
int secure_mode(int domain, const std::string& dir, const std::string& other) {
  net::Owned p(net::make_participant(domain, dir));
  const net::Topics t = net::make_topics(p.get());
  struct Try {
    const char* what;
    dds_entity_t topic;
    std::string partition;
  };
  const std::vector<Try> tries = {
      {"announcement", t.announcement, ""},
      {"join_reply", t.join_reply, ""},
      {"snapshot", t.snapshot, ""},
      {"event", t.event, ""},
      {"haptic", t.haptic, "kenka.net-t24.player0"},
      {"input_as_another", t.input, net::from_partition("net-t24", other)},
  };
  std::string refused, allowed;
  for (const Try& x : tries) {
    dds_qos_t* q = dds_create_qos();
    if (!x.partition.empty()) dds_qset_partition1(q, x.partition.c_str());
    const dds_entity_t pub = dds_create_publisher(p.get(), q, nullptr);
    dds_delete_qos(q);
    const dds_entity_t w = pub < 0 ? pub : dds_create_writer(pub, x.topic, nullptr, nullptr);
    std::string& into = w < 0 ? refused : allowed;
    into += std::string(into.empty() ? "" : ",") + "\"" + x.what + "\"";
  }
  std::printf("{\"mode\":\"secure\",\"refused\":[%s],\"allowed\":[%s]}\n", refused.c_str(), allowed.c_str());
  return 0;
}

std::string file_bytes(const char* path) {
  std::FILE* f = std::fopen(path, "rb");
  if (!f) throw std::runtime_error(std::string(path) + ": cannot open");
  std::string b;
  char buf[65536];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) b.append(buf, n);
  std::fclose(f);
  return b;
}

std::string quoted(const std::string& s) {
  std::string o = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') o += '\\';
    if (static_cast<unsigned char>(ch) >= 0x20) o += ch;
  }
  return o + "\"";
}

// `kite`: joins with a kite of its own made of these bytes as they are, unchecked (the
// client's own loader would refuse most of what a hostile one sends), and says what the host
// answered.
int kite_mode(int domain, const std::string& name, const char* design, const char* picture) {
  const AeroTable aero = AeroTable::load(asset_dir() + "/aero/flat_kite.aero");
  ClientSettings cs;
  cs.name = "kite-rogue";
  cs.domain = domain;
  cs.kite_name = name;
  cs.kite_design = file_bytes(design);
  if (picture) cs.kite_picture = file_bytes(picture);
  MatchClient c(cs, aero);
  std::string why;
  try {
    c.join();
  } catch (const net::NetError& e) {
    why = e.what();
  }
  std::printf("{\"mode\":\"kite\",\"joined\":%s,\"why\":%s}\n", why.empty() ? "true" : "false", quoted(why).c_str());
  return 0;
}

// `forged-offer`: a kite offer under a key it cannot sign for (its proof made up), for the
// match announced; the host must drop it (its result counts it as forged).
int forged_offer_mode(int domain) {
  net::Owned p(net::make_participant(domain));
  const net::Topics t = net::make_topics(p.get());
  const dds_entity_t ann = net::make_reader(p.get(), t.announcement, net::QosKind::Announcement);
  const dds_entity_t w = net::make_writer(p.get(), t.kite_offer, net::QosKind::KiteOffer);
  std::string match;
  for (int i = 0; i < 200 && match.empty(); ++i) {
    void* samples[1] = {nullptr};
    dds_sample_info_t info[1];
    if (dds_take(ann, samples, info, 1, 1) > 0) {
      if (info[0].valid_data) match = static_cast<const kenka_net_Announcement*>(samples[0])->match_id;
      dds_return_loan(ann, samples, 1);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (match.empty()) throw std::runtime_error("no match announced");
  dds_publication_matched_status_t st{};
  for (int i = 0; i < 200 && st.current_count == 0; ++i) {
    dds_get_publication_matched_status(w, &st);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  auto o = std::make_unique<kenka_net_KiteOffer>();
  net::put(o->match_id, match);
  net::put_key(o->client_sign_key, net::SigningKey::generate().public_key);
  o->serial = 7;
  net::put(o->kite, std::string("forged"));
  net::put(o->design, std::string("name forged\n"));
  net::random_bytes(o->proof, sizeof o->proof);
  net::check(dds_write(w, o.get()), "writing a forged offer");
  const bool acked = dds_wait_for_acks(w, DDS_SECS(10)) == DDS_RETCODE_OK;
  std::printf("{\"mode\":\"forged-offer\",\"match\":\"%s\",\"acked\":%s}\n", match.c_str(), acked ? "true" : "false");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr,
                 "usage: kenka_rogue DOMAIN VICTIM player|stranger [SECONDS]\n"
                 "       kenka_rogue DOMAIN 0 secure IDENTITY_DIR OTHER_PLAYERS_NAME\n"
                 "       kenka_rogue DOMAIN 0 kite NAME DESIGN_FILE [PICTURE_FILE]\n"
                 "       kenka_rogue DOMAIN 0 forged-offer\n");
    return 2;
  }
  const int domain = std::atoi(argv[1]);
  const int victim = std::atoi(argv[2]);
  const std::string mode = argv[3];
  const double seconds = argc > 4 ? std::atof(argv[4]) : 5.0;
  try {
    net::use_loopback_config_unless_set();
    if (mode == "player") return player_mode(domain, victim);
    if (mode == "stranger") return stranger_mode(domain, victim, seconds);
    if (mode == "secure" && argc > 5) return secure_mode(domain, argv[4], argv[5]);
    if (mode == "kite" && argc > 5) return kite_mode(domain, argv[4], argv[5], argc > 6 ? argv[6] : nullptr);
    if (mode == "forged-offer") return forged_offer_mode(domain);
    std::fprintf(stderr, "kenka_rogue: unknown mode '%s'\n", mode.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kenka_rogue: %s\n", e.what());
    return 1;
  }
}
