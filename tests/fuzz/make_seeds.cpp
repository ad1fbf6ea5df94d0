// Writes the fuzz harnesses' seed corpora (tests/fuzz/README.md) from the project's real files
// and from real samples: the kites and arenas in assets/, valley.pgm (and the same terrain as
// binary P5 and as 16-bit P5), the golden replays and a short one recorded here, their keyframes
// and configs, snapshots encoded from the State of the golden replay pocket-chaos at tick 240,
// every IDL message as the host and the client write it (signed or MACed with the harnesses'
// fixed keys, each also with the "seal it" bit), the browser's control messages, and the
// shipped drawings of kites (assets/kites/drawings/) made small, as PNG and JPEG.
//   kenka_fuzz_seeds OUT_DIR       (OUT_DIR: tests/fuzz/corpus; run from anywhere)
// Files are named after what they hold; existing files of the same name are overwritten, no
// other file is touched.
#include <sodium.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "kenka/aero_table.hpp"
#include "kenka/match.hpp"
#include "kenka/replay.hpp"
#include "kenka/scenario.hpp"
#include "protocol/kenka.h"
#include "protocol/snapshot_codec.hpp"
#include "protocol/wire_auth.hpp"
#include "results/match_result.hpp"
#include "tests/fuzz/cdr_support.hpp"
#include "tests/fuzz/fuzz_keys.hpp"
#include "tests/fuzz/fuzz_support.hpp"
#include "tests/fuzz/snapshot_bytes.hpp"

#ifndef KENKA_FUZZ_SOURCE
#error "KENKA_FUZZ_SOURCE: the source tree"
#endif

namespace fs = std::filesystem;
using namespace kenka;

namespace {

fs::path out;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream b;
  b << f.rdbuf();
  return b.str();
}

void write(const std::string& harness, const std::string& name, const void* data, std::size_t n) {
  const fs::path dir = out / harness;
  fs::create_directories(dir);
  std::ofstream f(dir / name, std::ios::binary | std::ios::trunc);
  f.write(static_cast<const char*>(data), static_cast<std::streamsize>(n));
  if (!f) {
    std::cerr << "kenka_fuzz_seeds: cannot write " << (dir / name) << "\n";
    std::exit(1);
  }
}
void write(const std::string& harness, const std::string& name, const std::string& s) {
  write(harness, name, s.data(), s.size());
}
void write(const std::string& harness, const std::string& name, const std::vector<std::uint8_t>& b) {
  write(harness, name, b.data(), b.size());
}

void copy_files(const fs::path& dir, const std::string& ext, const std::string& harness) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ext) write(harness, e.path().filename().string(), slurp(e.path()));
}

// The replay's keyframes and config, for their own harnesses.
void keyframes_and_config(const std::string& stem, const Replay& r, bool first_keyframe = true) {
  const ReplayContents contents = read_contents(r);
  for (const auto& [tick, k] : contents.keyframes)
    if (first_keyframe || tick != contents.keyframes.begin()->first)
      write("keyframe", stem + "-tick" + std::to_string(tick), k);
  write("config", stem + ".config", r.config_text);
}

// valley.pgm (plain P2, with a comment) as binary P5 and as 16-bit P5: the same terrain in the
// other forms the reader takes.
void pgm_forms(const std::string& p2) {
  std::istringstream in(p2);
  std::vector<long> tokens;
  std::string magic, line;
  in >> magic;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    std::istringstream l(line);
    long v;
    while (l >> v) tokens.push_back(v);
  }
  if (magic != "P2" || tokens.size() < 3) return;
  const long w = tokens[0], h = tokens[1], maxval = tokens[2];
  if (maxval > 255 || static_cast<long>(tokens.size()) != 3 + w * h) return;
  std::string p5 = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
  std::string p16 = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n65535\n";
  for (std::size_t i = 3; i < tokens.size(); ++i) {
    const unsigned g = static_cast<unsigned>(tokens[i]) * 255u / static_cast<unsigned>(maxval);
    p5.push_back(static_cast<char>(g));
    const unsigned v = g * 257u;  // big-endian, as Netpbm has it
    p16.push_back(static_cast<char>(v >> 8));
    p16.push_back(static_cast<char>(v & 0xff));
  }
  write("pgm", "valley-p5.pgm", p5);
  write("pgm", "valley-16bit.pgm", p16);
}

// A 12 x 12 picture, its left half clear: a kite's picture small enough to fuzz.
std::string tiny_png() {
  cv::Mat pic(12, 12, CV_8UC4, cv::Scalar(40, 60, 200, 255));
  pic(cv::Rect(0, 0, 6, 12)).setTo(cv::Scalar(0, 0, 0, 0));
  std::vector<std::uint8_t> png;
  cv::imencode(".png", pic, png);
  return std::string(png.begin(), png.end());
}

// The first `ticks` of the golden inputs played on `c` and recorded with `cadence`: the file.
std::string recorded(const MatchConfig& c, const std::string& arena_ref, const AeroTable& aero,
                     const std::vector<Inputs>& inputs, int ticks, const ReplayCadence& cadence) {
  Match m = make_match(c, aero);
  const fs::path tmp = fs::temp_directory_path() / "kenka-fuzz-seed.kenkarpl";
  {
    ReplayWriter w(tmp.string(), c, arena_ref, m.state, cadence);
    for (int t = 0; t < ticks; ++t) {
      const Inputs& in = inputs.at(static_cast<std::size_t>(t));
      step(m.model, m.state, in, m.workspace);
      w.record(in, m.state);
    }
    w.finish();
  }
  const std::string bytes = slurp(tmp);
  fs::remove(tmp);
  return bytes;
}

// A short replay recorded here: the pocket-chaos config, 60 ticks, a hash every 10 and a
// keyframe every 30, in chunks of 20 ticks, and the end mark.
void short_replay(const Replay& golden, const AeroTable& aero) {
  std::string arena_ref;
  const MatchConfig c = config_from_text(golden.config_text, "pocket-chaos", arena_ref);
  const std::vector<Inputs> inputs = read_contents(golden).inputs;
  // Whole keyframes and deltas both (every other one whole).
  const std::string bytes = recorded(c, arena_ref, aero, inputs, 60, ReplayCadence{10, 30, 20, 2});
  write("replay", "short-60-ticks.kenkarpl", bytes);
  // The same cut inside its last chunk, as a crash leaves a recording.
  write("replay", "short-cut.kenkarpl", bytes.substr(0, bytes.size() - 7));
  keyframes_and_config("short", parse_replay(bytes, "short"), false);  // its first is pocket-chaos's
  // 20 ticks of the same whose first kite carries a small picture: its texture chunk, after the
  // header (version 3), and the config's `texture` record.
  MatchConfig tc = c;
  set_texture(tc.players[0], tiny_png());
  write("replay", "short-textured.kenkarpl", recorded(tc, arena_ref, aero, inputs, 20, ReplayCadence{10, 20, 20, 2}));
  // A config with what the golden ones lack: teams and a wind turn.
  MatchConfig t = c;
  t.rules.teams = true;
  t.schedule.push_back({30.0, 5.0, 8.0, 45.0});
  write("config", "teams-turn.config", config_to_text(t, arena_ref));
}

template <typename T>
void idl(const fuzz::CdrType& type, int topic, const std::string& name, const T& sample) {
  const std::vector<std::uint8_t> payload = type.write(&sample);
  for (int seal : {0, 8}) {
    std::vector<std::uint8_t> b{static_cast<std::uint8_t>(topic | seal)};
    b.insert(b.end(), payload.begin(), payload.end());
    write("idl", name + (seal ? "-seal" : ""), b);
  }
}

template <std::size_t N>
void put(char (&dst)[N], const std::string& s) {
  std::memset(dst, 0, N);
  std::memcpy(dst, s.data(), std::min(s.size(), N - 1));
}

void samples(const Match& m, const Replay& golden) {
  const std::vector<Inputs> golden_inputs = read_contents(golden).inputs;
  const char* match = "fuzz-match";
  const net::SigningKey host = fuzz::fixed_signing_key(1), client = fuzz::fixed_signing_key(2);
  const net::SessionKey session = fuzz::fixed_session_key(3);
  const net::KxKey host_kx = fuzz::fixed_kx_key(4), client_kx = fuzz::fixed_kx_key(5);
  net::Bytes scratch;

  // Snapshots: everything, a player's stream (some kites and chains, 8 points), and the public
  // stream's signature.
  const Vec3 origin = net::quantisation_origin(m.config.arena.size_m);
  const int players = static_cast<int>(m.state.fliers.size());
  net::SnapshotPlan all;
  for (int i = 0; i < players; ++i) all.kites.push_back(i);
  all.chains = net::chain_order(m.state);
  net::SnapshotPlan some;
  some.kites = {0, 2};
  some.chains = {{0, 0}, {2, 0}};
  some.score = false;
  const fuzz::CdrType snapshot_t(kenka_net_Snapshot_desc);
  struct Kind {
    const char* name;
    const net::SnapshotPlan* plan;
    int max_points;
    bool mac;
  };
  for (const Kind& k : {Kind{"snapshot-all-mac", &all, net::kMaxChainPoints, true},
                        Kind{"snapshot-some-mac", &some, 8, true},
                        Kind{"snapshot-all-signed", &all, net::kMaxChainPoints, false}}) {
    net::SnapshotBuffers b;
    net::encode_snapshot(match, origin, m.state, {0, 3, -1}, {true, true, false}, Vec3(5.1, -1.2, 0.4), 99.0, *k.plan,
                         b, k.max_points);
    if (k.mac) net::seal_mac(b.sample, session, scratch, b.auth);
    else net::seal_signature(b.sample, host, scratch, b.auth);
    fuzz::Writer w;
    w.put(static_cast<std::uint8_t>(players));
    fuzz::write_snapshot(w, b.sample);
    write("snapshot", k.name, w.b);
    idl(snapshot_t, 4, k.name, b.sample);
  }

  // The announcement of a running match with the three players' slots.
  const fuzz::CdrType announcement_t(kenka_net_Announcement_desc);
  {
    kenka_net_Announcement a{};
    put(a.match_id, match);
    a.protocol = kenka_net_kProtocolVersion;
    a.incarnation = 0x1234567890abcdefull;
    put(a.arena, "pocket");
    a.phase = kenka_net_RUNNING;
    a.slots = 3;
    a.free_slots = 1;
    a.tick_hz = 120;
    a.snapshot_hz = 30;
    a.tick = m.state.tick;
    a.match_s = 6.0;
    std::string config = golden.config_text;
    a.config = config.data();
    kenka_net_SlotInfo slots[3]{};
    put(slots[0].name, "chaos 1");
    put(slots[0].kite, "rectangle");
    slots[0].bot = true;
    slots[0].connected = true;
    put(slots[1].name, "chaos 2");
    put(slots[1].kite, "rectangle");
    slots[1].connected = true;
    slots[1].team = 1;
    put(slots[2].kite, "rectangle");
    a.players = {3, 3, slots, false};
    net::put_key(a.host_sign_key, host.public_key);
    net::put_key(a.host_kx_key, host_kx.public_key);
    net::seal(a, host, scratch);
    idl(announcement_t, 0, "announcement-running", a);
  }

  const fuzz::CdrType join_request_t(kenka_net_JoinRequest_desc);
  for (const char* kind : {"player", "spectator", "rejoin"}) {
    kenka_net_JoinRequest r{};
    put(r.match_id, match);
    r.nonce = 42;
    r.protocol = kenka_net_kProtocolVersion;
    put(r.name, std::string(kind) == "spectator" ? "watcher" : "flier 3");
    put(r.client_kind, std::string(kind) == "rejoin" ? "player" : kind);
    r.incarnation = 0x1234567890abcdefull;
    net::put_key(r.client_sign_key, client.public_key);
    net::put_key(r.client_kx_key, client_kx.public_key);
    r.rejoin_player = std::string(kind) == "rejoin" ? 2 : -1;
    if (std::string(kind) == "rejoin") std::memset(r.challenge, 0x5a, sizeof r.challenge);
    net::seal(r, client, scratch);
    idl(join_request_t, 1, std::string("join-request-") + kind, r);
  }

  const fuzz::CdrType join_reply_t(kenka_net_JoinReply_desc);
  for (int answer : {kenka_net_JOIN_ACCEPTED, kenka_net_JOIN_REFUSED, kenka_net_JOIN_CHALLENGE}) {
    kenka_net_JoinReply r{};
    put(r.match_id, match);
    r.nonce = 42;
    r.answer = static_cast<kenka_net_JoinAnswer>(answer);
    put(r.reason, answer == kenka_net_JOIN_REFUSED ? "the match is over" : "");
    r.player = answer == kenka_net_JOIN_ACCEPTED ? 2 : -1;
    r.incarnation = 0x1234567890abcdefull;
    net::put_key(r.client_kx_key, client_kx.public_key);
    if (answer == kenka_net_JOIN_CHALLENGE) std::memset(r.challenge, 0x5a, sizeof r.challenge);
    r.event_seq = 3;
    net::seal(r, host, scratch);
    idl(join_reply_t, 2, "join-reply-" + std::to_string(answer), r);
  }

  // A player's input: the golden replay's inputs of player 1 at ticks 238..240, newest first,
  // for the gate's tick 1000.
  const fuzz::CdrType player_input_t(kenka_net_PlayerInput_desc);
  {
    kenka_net_PlayerInput p{};
    put(p.match_id, match);
    p.player = 1;
    p.serial = 7;
    kenka_net_InputFrame frames[3]{};
    for (int j = 0; j < 3; ++j) {
      const PlayerInput& in = golden_inputs.at(static_cast<std::size_t>(240 - j)).players.at(1);
      frames[j].tick = 1000 - static_cast<std::uint64_t>(j);
      for (int a = 0; a < 3; ++a) frames[j].workspace_m[a] = static_cast<float>(in.workspace_m[a]);
      frames[j].reel_rate_m_s = static_cast<float>(in.reel_rate_m_s);
      frames[j].walk_m_s[0] = static_cast<float>(in.walk_m_s.x());
      frames[j].walk_m_s[1] = static_cast<float>(in.walk_m_s.y());
      frames[j].buttons = in.buttons;
    }
    p.frames = {3, 3, frames, false};
    net::seal(p, session, scratch);
    idl(player_input_t, 3, "player-input", p);
  }

  const fuzz::CdrType match_event_t(kenka_net_MatchEvent_desc);
  struct Event {
    kenka_net_EventKind kind;
    short player, other;
    const char* text;
  };
  std::uint32_t seq = 0;
  for (const Event& ev : {Event{kenka_net_START, -1, -1, ""}, Event{kenka_net_JOINED, 1, -1, "chaos 2"},
                          Event{kenka_net_CUT, 0, 2, ""}, Event{kenka_net_END, -1, -1, "chaos 1 wins with 30 points"}}) {
    kenka_net_MatchEvent e{};
    put(e.match_id, match);
    e.seq = seq++;
    e.tick = 120 * e.seq;
    e.kind = ev.kind;
    e.player = ev.player;
    e.other = ev.other;
    e.height_m = 12.5f;
    put(e.text, ev.text);
    net::seal(e, host, scratch);
    idl(match_event_t, 5, "match-event-" + std::to_string(static_cast<int>(ev.kind)), e);
  }

  const fuzz::CdrType haptic_feed_t(kenka_net_HapticFeed_desc);
  {
    kenka_net_HapticFeed h{};
    h.player = 1;
    h.tick = m.state.tick;
    const FlierState& f = m.state.fliers.at(1);
    h.tension_n = f.line.tension_n.empty() ? 1.0f : static_cast<float>(f.line.tension_n.front());
    h.stiffness_n_m = 2500.0f;
    const Vec3 d = f.line.x.size() > 1 ? Vec3((f.line.x[1] - f.line.x[0]).normalized()) : Vec3(0, 0, 1);
    for (int a = 0; a < 3; ++a) h.direction[a] = static_cast<float>(d[a]);
    h.input_tick = m.state.tick - 1;
    net::seal(h, match, session, scratch);
    idl(haptic_feed_t, 6, "haptic-feed", h);
  }

  // A kite of one's own, offered (the drawn yakko's design, a small picture beside it), and a
  // kite's picture as the host sends it.
  const fuzz::CdrType kite_offer_t(kenka_net_KiteOffer_desc), kite_texture_t(kenka_net_KiteTexture_desc);
  std::string png = tiny_png();
  {
    auto o = std::make_unique<kenka_net_KiteOffer>();
    put(o->match_id, match);
    net::put_key(o->client_sign_key, client.public_key);
    o->serial = 77;
    put(o->kite, "sode");
    const std::string design = slurp(fs::path(fuzz::assets()) / "kites" / "drawn-yakko-tuned.kite");
    put(o->design, design);
    o->picture._buffer = reinterpret_cast<std::uint8_t*>(png.data());
    o->picture._length = o->picture._maximum = static_cast<std::uint32_t>(png.size());
    o->picture._release = false;
    net::seal(*o, client, scratch);
    idl(kite_offer_t, 7, "kite-offer", *o);
  }
  {
    kenka_net_KiteTexture t{};
    put(t.match_id, match);
    put(t.kite, "sode");
    t.picture._buffer = reinterpret_cast<std::uint8_t*>(png.data());
    t.picture._length = t.picture._maximum = static_cast<std::uint32_t>(png.size());
    t.picture._release = false;
    net::seal(t, host, scratch);
    idl(kite_texture_t, 7 | 16, "kite-texture", t);
  }
}

// kenka serve's rotations (docs/operations.md): the documented example, every key once, and
// the smallest.
void rotations() {
  write("rotation", "two-entries.txt",
        "# rotation.txt\n[duel]\nlabel duel\narena riverbank\nslots 2\nfill fighter after 60\nseconds 120\n\n"
        "[casual-town]\narena town\nslots 8\nbots flier\nstart after 90\nkites rectangle,diamond\nown-kites no\n"
        "line 60\nmanja 1,0.5\nwind 4.5\ngusts 0.2\nseed 7\nteams yes\n");
  write("rotation", "smallest.txt", "[a]\n");
}

// A finished match as the results spool keeps it, with two players and a cut, and with none.
void spool_results() {
  results::MatchResult r;
  r.match_id = "meadow-3f2a/9c01e4d2a1b2c3d4";
  r.arena = "meadow";
  r.started_unix_s = 1766650000;
  r.ended_unix_s = 1766650180;
  r.seconds = 180.0;
  r.players = {results::PlayerResult{"alice", "3f2a 9c01", "", 1, 30.4},
               results::PlayerResult{"flier 2", "", "flier", 2, 0.0}};
  r.cuts = {results::CutResult{0, 1, 61.5, 22.0}};
  r.replay = "/srv/kenka/m.kenkarpl";
  r.state_hash = "9c01e4d2a1b2c3d4";
  r.host_version = "kenka-0.1.0-seed";
  write("result", "two-players.json", results::to_json(r).dump() + "\n");
  r.players.clear();
  r.cuts.clear();
  write("result", "no-players.json", results::to_json(r).dump() + "\n");
}

void browser_controls() {
  const char* msgs[] = {
      R"({"stylus":[0.0123,-0.0456,0.0078],"buttons":1})",
      R"({"stylus":[0,0,0],"buttons":0})",
      R"({"stylus":[0.001,0.002,0.003],"buttons":2})",
      R"({"buttons":2,"stylus":[-0.05,0.04,-0.03]})",
      R"({"stylus":[1e-3,2E-3,-3.5e-2],"buttons":0})",
      R"({"stylus":[0,0,0],"buttons":3})",
  };
  int i = 0;
  for (const char* m : msgs) write("browser_control", "message-" + std::to_string(i++), std::string(m));
}

// The shipped drawings, made small (at most 160 pixels a side: the fuzzer mutates their bytes),
// as PNG (the wanwan with its alpha channel) and as JPEG; a PNG whose header claims 8000 x 6000;
// a JPEG cut off in its first scan.
void pictures(const fs::path& drawings) {
  for (const char* name : {"yakko", "star", "wanwan"}) {
    const cv::Mat full = cv::imread((drawings / (std::string(name) + ".png")).string(), cv::IMREAD_UNCHANGED);
    cv::Mat small;
    const double f = 160.0 / std::max(full.cols, full.rows);
    cv::resize(full, small, cv::Size(), f, f, cv::INTER_AREA);
    std::vector<std::uint8_t> png, jpeg;
    cv::imencode(".png", small, png, {cv::IMWRITE_PNG_COMPRESSION, 9});
    write("picture", std::string(name) + ".png", png);
    cv::Mat bgr = small;
    if (small.channels() == 4) cv::cvtColor(small, bgr, cv::COLOR_BGRA2BGR);
    cv::imencode(".jpg", bgr, jpeg, {cv::IMWRITE_JPEG_QUALITY, 80});
    write("picture", std::string(name) + ".jpg", jpeg);
    if (std::string(name) == "yakko") {
      jpeg.resize(jpeg.size() / 2);
      write("picture", "yakko-cut-short.jpg", jpeg);
    }
  }
  const std::vector<std::uint8_t> big = {0x89, 'P', 'N', 'G',  '\r', '\n', 0x1a, '\n', 0,    0, 0, 13, 'I', 'H', 'D',
                                         'R',  0,   0,   0x1f, 0x40, 0,    0,    0x17, 0x70, 8, 6, 0,  0,   0};
  write("picture", "claims-48-megapixels.png", big);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: kenka_fuzz_seeds OUT_DIR   (tests/fuzz/corpus)\n";
    return 2;
  }
  out = argv[1];
  fuzz::use_source_assets();
  const fs::path src = KENKA_FUZZ_SOURCE;
  const fs::path assets = fuzz::assets();
  copy_files(assets / "kites", ".kite", "kite");
  copy_files(assets / "arenas", ".arena", "arena");
  const std::string valley = slurp(assets / "arenas" / "valley.pgm");
  write("pgm", "valley.pgm", valley);
  pgm_forms(valley);
  const AeroTable aero = AeroTable::load((assets / "aero" / "flat_kite.aero").string());
  Replay chaos;
  for (const auto& e : fs::directory_iterator(src / "tests" / "replays")) {
    if (e.path().extension() != ".kenkarpl") continue;
    const std::string bytes = slurp(e.path());
    write("replay", e.path().filename().string(), bytes);
    const Replay r = parse_replay(bytes, e.path().string());
    keyframes_and_config(e.path().stem().string(), r);
    if (e.path().stem() == "pocket-chaos") chaos = r;
  }
  short_replay(chaos, aero);
  const Match m = seek_replay(chaos, aero, 240);
  samples(m, chaos);
  browser_controls();
  spool_results();
  rotations();
  pictures(assets / "kites" / "drawings");
  std::cout << "kenka_fuzz_seeds: wrote the seeds under " << out.string() << "\n";
  return 0;
}
