// Crafted replays (issue #34): files whose chunks are rewritten with their checksums fixed up,
// so that only the reader's and the player's own checks stand between them and the step. Each
// was a crash, a hang, an allocation of gigabytes or a false "verified" before; each must now be
// refused with a ReplayError that names the problem, or reported for what it is.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "io/zstd_frame.hpp"
#include "kenka/bots.hpp"
#include "kenka/replay.hpp"
#include "tests/fixture.hpp"

namespace kenka {
namespace {

// A match of `c` played by bots of `kind`, recorded as the writer records it (a hash every
// second, a keyframe every second, every other one a delta); the file's bytes.
std::string recording_of(const MatchConfig& c, BotKind kind, const std::string& tag) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("kenka-test-" + tag + "-" + std::to_string(::getpid()) + ".kenkarpl"))
          .string();
  Match m = make_match(c, test::aero());
  ReplayWriter w(path, m.config, "pocket", m.state, ReplayCadence{120, 120, 60, 2});
  while (!m.state.progress.over) {
    Inputs in;
    for (int i = 0; i < 2; ++i) in.players.push_back(bot_input(kind, m.model, m.state, i, BotSettings{}));
    step(m.model, m.state, in, m.workspace);
    w.record(in, m.state);
  }
  w.finish();
  std::ifstream f(path, std::ios::binary);
  std::string b((std::istreambuf_iterator<char>(f)), {});
  std::filesystem::remove(path);
  return b;
}

// The replay's bytes as the writer makes them (version 3), recorded once for all the tests
// here: 3 s of two fighters.
const std::string& recorded_now() {
  static const std::string bytes =
      recording_of(test::short_match("pocket", {"fighter", "flier"}, 3.0), BotKind::Fighter, "hostile");
  return bytes;
}

// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320) bit by bit: a second method beside the
// reader's table.
std::uint32_t crc32_bitwise(const std::string& data) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (unsigned char byte : data) {
    crc ^= byte;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

struct Chunk {
  std::uint32_t type;
  std::string payload;
};
enum : std::uint32_t { kHeader = 1, kInputs = 2, kHash = 3, kKeyframe = 4, kEnd = 5, kTexture = 6 };

std::vector<Chunk> chunks_of(const std::string& b) {
  std::vector<Chunk> out;
  for (std::size_t at = 8; at < b.size();) {
    std::uint32_t type, length;
    std::memcpy(&type, b.data() + at, 4);
    std::memcpy(&length, b.data() + at + 4, 4);
    out.push_back({type, b.substr(at + 8, length)});
    at += 12 + length;
  }
  return out;
}

std::string file_of(const std::vector<Chunk>& chunks) {
  std::string b = "KENKARPL";
  for (const Chunk& c : chunks) {
    std::string body(8, '\0');
    const auto length = static_cast<std::uint32_t>(c.payload.size());
    std::memcpy(body.data(), &c.type, 4);
    std::memcpy(body.data() + 4, &length, 4);
    body += c.payload;
    const std::uint32_t crc = crc32_bitwise(body);
    b += body;
    b.append(reinterpret_cast<const char*>(&crc), 4);
  }
  return b;
}

template <class T>
void put(std::string& s, std::size_t at, T v) {
  std::memcpy(s.data() + at, &v, sizeof v);
}
template <class T>
T get(const std::string& s, std::size_t at) {
  T v;
  std::memcpy(&v, s.data() + at, sizeof v);
  return v;
}

void put_u64(std::string& s, std::uint64_t v) {
  s.append(reinterpret_cast<const char*>(&v), 8);
}
void put_u32(std::string& s, std::uint32_t v) {
  s.append(reinterpret_cast<const char*>(&v), 4);
}
void put_str(std::string& s, const std::string& v) {
  put_u64(s, v.size());
  s += v;
}

// The same replay in version 1 (nothing compressed), which kenka still reads: the tests below
// that rewrite a chunk's insides rewrite them there, where they are plain bytes.
std::string as_version1(const std::string& v2) {
  const Replay r = parse_replay(v2, "v2");
  std::vector<Chunk> out;
  std::string header;
  put_u32(header, 1);
  put_str(header, r.build);
  put_str(header, r.config_text);
  out.push_back({kHeader, header});
  ReplayReader reader(r);
  ReplayChunk c;
  while (reader.next(c)) {
    std::string p;
    put_u64(p, c.tick);
    switch (c.kind) {
      case ReplayChunk::Kind::Inputs:
        put_u32(p, static_cast<std::uint32_t>(c.count));
        put_u32(p, static_cast<std::uint32_t>(c.inputs.front().players.size()));
        for (const Inputs& in : c.inputs)
          for (const PlayerInput& pi : in.players) {
            for (double v : {pi.workspace_m.x(), pi.workspace_m.y(), pi.workspace_m.z(), pi.reel_rate_m_s,
                             pi.walk_m_s.x(), pi.walk_m_s.y()})
              p.append(reinterpret_cast<const char*>(&v), 8);
            put_u32(p, pi.buttons);
          }
        out.push_back({kInputs, p});
        break;
      case ReplayChunk::Kind::Hash:
        put_u64(p, c.hash);
        out.push_back({kHash, p});
        break;
      case ReplayChunk::Kind::Keyframe:
        put_str(p, c.state);
        out.push_back({kKeyframe, p});
        break;
      case ReplayChunk::Kind::End:
        out.push_back({kEnd, p});
        break;
    }
  }
  return file_of(out);
}

const std::string& recorded() {
  static const std::string v1 = as_version1(recorded_now());
  return v1;
}

// The message of the ReplayError that `f` throws, or "" if none.
template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const ReplayError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_REFUSED(expr, words)                                                   \
  do {                                                                                \
    const std::string why = refusal([&] { (void)(expr); });                           \
    EXPECT_NE(why.find(words), std::string::npos) << "refused with: '" << why << "'"; \
  } while (0)

TEST(ReplayHostile, TheRecordingItselfVerifiesThroughoutInBothVersions) {
  for (const std::string* bytes : {&recorded_now(), &recorded()}) {
    const Replay r = parse_replay(*bytes, "good");
    EXPECT_EQ(r.version, bytes == &recorded() ? 1u : kReplayVersion);
    const VerifyResult v = verify_replay(r, test::aero());
    EXPECT_TRUE(v.ok);
    EXPECT_TRUE(v.complete);
    EXPECT_EQ(v.hashes_checked, r.hashes.size());
    EXPECT_EQ(v.keyframes_checked, r.keyframes.size());
    EXPECT_LE(v.longest_unhashed_ticks, 120u);
  }
  // Both hold the same match: the same hashes, and the same states at each keyframe.
  const Replay a = parse_replay(recorded_now(), "v2"), b = parse_replay(recorded(), "v1");
  EXPECT_EQ(a.hashes, b.hashes);
  EXPECT_EQ(read_contents(a).keyframes, read_contents(b).keyframes);
  EXPECT_LT(a.bytes, b.bytes);
}

TEST(ReplayHostile, AnInputsChunkOfNoPlayersCannotAskForBillionsOfTicks) {
  std::vector<Chunk> c = chunks_of(recorded());
  std::string payload(16, '\0');
  put<std::uint64_t>(payload, 0, 0);
  put<std::uint32_t>(payload, 8, 0xFFFFFFFFu);  // ticks
  put<std::uint32_t>(payload, 12, 0);           // players
  c.insert(c.begin() + 1, Chunk{kInputs, payload});
  EXPECT_REFUSED(parse_replay(file_of(c), "x"), "inputs for 0 players");
}

TEST(ReplayHostile, AKeyframeForAnotherTickIsRefusedBySeek) {
  std::vector<Chunk> c = chunks_of(recorded());
  // The keyframe chunk's tick says 120; the state inside it is of tick 240.
  std::string state240;
  for (const Chunk& k : c)
    if (k.type == kKeyframe && get<std::uint64_t>(k.payload, 0) == 240) state240 = k.payload.substr(8);
  ASSERT_FALSE(state240.empty());
  for (Chunk& k : c) {
    if (k.type == kKeyframe && get<std::uint64_t>(k.payload, 0) == 120) k.payload = k.payload.substr(0, 8) + state240;
  }
  const Replay r = parse_replay(file_of(c), "x");
  EXPECT_REFUSED(seek_replay(r, test::aero(), 130), "holds the state of tick 240");
  // Verify compares the keyframe with the state it reached: the keyframe differs.
  const VerifyResult v = verify_replay(r, test::aero());
  EXPECT_FALSE(v.ok);
  EXPECT_EQ(v.first_divergent_tick, 120);
  EXPECT_EQ(v.divergence, "keyframe");
}

// A keyframe's state, read, changed and written back: consistent bytes, a state the core
// never made.
std::string doctored(const std::function<void(State&)>& change) {
  std::vector<Chunk> c = chunks_of(recorded());
  for (Chunk& k : c) {
    if (k.type != kKeyframe || get<std::uint64_t>(k.payload, 0) != 120) continue;
    State s = deserialize_state(k.payload.substr(16), "kf");
    change(s);
    const std::string bytes = serialize_state(s);
    std::string p(16, '\0');
    put<std::uint64_t>(p, 0, 120);
    put<std::uint64_t>(p, 8, bytes.size());
    k.payload = p + bytes;
  }
  return file_of(c);
}

TEST(ReplayHostile, KeyframesTheMatchCouldNotHaveReachedAreRefusedBeforeTheyAreStepped) {
  const struct {
    const char* what;
    std::function<void(State&)> change;
    const char* words;
  } cases[] = {
      {"a NaN in the wind", [](State& s) { s.wind.u[7] = std::nanf(""); }, "wind: a velocity or pressure"},
      // Found by the keyframe harness: finite, and the step hung on it.
      {"a wind of 3e10 m/s", [](State& s) { s.wind.u[7] = 3.3e10f; }, "wind: faster than 200 m/s"},
      {"a pressure of 4e15", [](State& s) { s.wind.pressure[3] = 4e15f; }, "wind: a pressure beyond any"},
      // Found by the keyframe harness: a tail's last node 3.5 km off, and the step hung.
      {"a tail stretched to 3.5 km", [](State& s) { s.fliers[0].tails[0].x.back().x() += 3460.0; },
       "flier 0: tail 1: segment"},
      {"a kite beyond the world", [](State& s) { s.fliers[0].kite.x.x() = 1e300; },
       "a position beyond the world's limit"},
      {"the wind cut short", [](State& s) { s.wind.w.resize(10); }, "wind: its arrays are not the sizes"},
      {"a flier too many", [](State& s) { s.fliers.push_back(s.fliers[0]); }, "3 fliers where the match has 2"},
      {"a tail lost", [](State& s) { s.fliers[0].tails.pop_back(); }, "tails where its kite has"},
      {"a kite at infinity", [](State& s) { s.fliers[1].kite.x.z() = INFINITY; }, "flier 1: a position"},
      {"a crossing on a line that is not there",
       [](State& s) {
         s.contacts.hooks.push_back(Hook{0, 0, 7, 0, 1.0, 1.0, 1, 0});
       },
       "a crossing names no line"},
      {"a player out of the arena", [](State& s) { s.players[0].x.x() = -500.0; }, "player 0: outside the arena"},
      {"a score for three", [](State& s) { s.progress.score.resize(3); }, "a score for another number"},
      {"a line of one node",
       [](State& s) {
         ChainState& l = s.fliers[0].line;
         l.x.resize(1), l.v.resize(1), l.material_m.resize(1), l.rest_m.clear(), l.tension_n.clear();
       },
       "line: fewer than 2 nodes"},
  };
  for (const auto& k : cases) {
    const Replay r = parse_replay(doctored(k.change), k.what);
    EXPECT_REFUSED(seek_replay(r, test::aero(), 121), k.words);
  }
}

// Found by the keyframe harness (tests/fuzz/crashes/keyframe/empty-wind): a keyframe whose wind
// arrays are empty handed memcpy an empty vector's null data() (UB, reported by UBSan).
TEST(ReplayHostile, AKeyframeOfEmptyArraysNeverHandsMemcpyANullPointer) {
  std::string bytes(16, '\0');
  bytes[0] = 1;  // tick 1, then a wind of no u, and the data ends
  EXPECT_REFUSED(deserialize_state(bytes, "kf"), "kf: byte 16: the data ends early");
}

TEST(ReplayHostile, AFileWithoutHashesIsNotVerified) {
  std::vector<Chunk> c = chunks_of(recorded()), kept;
  for (const Chunk& k : c)
    if (k.type != kHash) kept.push_back(k);
  const VerifyResult v = verify_replay(parse_replay(file_of(kept), "x"), test::aero());
  EXPECT_TRUE(v.ok);         // nothing differs ...
  EXPECT_FALSE(v.complete);  // ... but nothing says it is the same match
  EXPECT_EQ(v.hashes_checked, 0u);
}

TEST(ReplayHostile, HashesForTicksPastTheEndOrTwiceAreRefused) {
  std::vector<Chunk> c = chunks_of(recorded());
  std::string late(16, '\0');
  put<std::uint64_t>(late, 0, 1ull << 62);
  std::vector<Chunk> past = c;
  past.insert(past.begin() + 2, Chunk{kHash, late});
  EXPECT_REFUSED(parse_replay(file_of(past), "x"), "past the inputs' end");
  std::vector<Chunk> twice = c;
  for (std::size_t i = 0; i < twice.size(); ++i) {
    if (twice[i].type == kHash) {
      twice.insert(twice.begin() + static_cast<long>(i) + 1, twice[i]);
      break;
    }
  }
  EXPECT_REFUSED(parse_replay(file_of(twice), "x"), "a second state hash for tick 0");
}

// The header's config, rewritten.
std::string with_config(const std::string& from, const std::string& to) {
  std::vector<Chunk> c = chunks_of(recorded());
  std::string& h = c[0].payload;
  const std::size_t build_len = get<std::uint64_t>(h, 4);
  const std::size_t at = 12 + build_len;
  std::string text = h.substr(at + 8);
  const std::size_t where = text.find(from);
  EXPECT_NE(where, std::string::npos) << from;
  if (where != std::string::npos) {
    // A `from` that ends in a space stands for its whole line.
    const std::size_t end = from.back() == ' ' ? text.find('\n', where) : where + from.size();
    text.replace(where, end - where, to);
  }
  std::string p = h.substr(0, at);
  std::string len(8, '\0');
  put<std::uint64_t>(len, 0, text.size());
  h = p + len + text;
  return file_of(c);
}

TEST(ReplayHostile, TheConfigNamesAssetsOnlyFromTheAssetFolder) {
  for (const char* arena : {"../../../../etc/passwd", "/etc/passwd", "/dev/zero", ".hidden"}) {
    const Replay r = parse_replay(with_config("arena pocket", std::string("arena ") + arena), "x");
    const std::string why = refusal([&] { verify_replay(r, test::aero()); });
    EXPECT_NE(why.find("is not an asset's name"), std::string::npos) << why;
    EXPECT_EQ(why.find("root:"), std::string::npos) << why;  // nothing of the file
  }
  const Replay r = parse_replay(with_config("|rectangle|", "|../kites/rectangle|"), "x");
  EXPECT_REFUSED(verify_replay(r, test::aero()), "the kite '../kites/rectangle' is not an asset's name");
}

TEST(ReplayHostile, AbsurdConfigValuesAreRefusedNamingTheLine) {
  const struct {
    const char* from;
    const char* to;
    const char* words;
  } cases[] = {
      {"grid ", "grid 4096 4096 4096", "a grid's cells 4096 is out of range"},
      {"grid ", "grid 1000 1000 1000", "4 million in all"},
      {"tick ", "tick nan 2", "the tick (s) 'nan' is not a finite number"},
      {"tick ", "tick 0.008 2 3", "'tick' takes 2 values, got 3"},
      {"seed ", "seed -1", "the seed is not a 64-bit number"},
      {"wind ", "wind 1e300 0 0 0 10", "the wind speed (m/s) 1.0000000000000001e+300 is out of range"},
      {"kenka-match 1", "kenka-match 1\nkenka-match 1", "a second 'kenka-match'"},
      {"kenka-match 1", "kenka-match 1\nunknown 3", "unknown key 'unknown'"},
  };
  for (const auto& k : cases) {
    const std::string file = with_config(k.from, k.to);
    const std::string why = refusal([&] { verify_replay(parse_replay(file, "x"), test::aero()); });
    EXPECT_NE(why.find(k.words), std::string::npos) << k.to << ": '" << why << "'";
  }
}

// Version 2's frames, crafted: each is a small file that a reader taking the frame at its word
// would have followed into gigabytes, a hang or a garbled state.
std::vector<Chunk> v2_chunks() {
  return chunks_of(recorded_now());
}

std::string inputs_chunk(std::uint64_t first, std::uint32_t count, std::uint32_t players, const std::string& raw) {
  std::string p;
  put_u64(p, first);
  put_u32(p, count);
  put_u32(p, players);
  p += detail::zstd_compress(raw, {}, 3);
  return p;
}

TEST(ReplayHostile, AnInputsFrameThatExpandsBeyondItsCountIsRefused) {
  std::vector<Chunk> c = v2_chunks();
  for (Chunk& k : c) {
    if (k.type != kInputs) continue;
    // 60 ticks of 2 players say 6240 bytes; the frame holds 64 MiB of zeros (a few kB).
    const std::uint64_t first = get<std::uint64_t>(k.payload, 0);
    k.payload = inputs_chunk(first, 60, 2, std::string(64u << 20, '\0'));
    break;
  }
  const Replay r = parse_replay(file_of(c), "x");  // the scan counts ticks and decodes nothing
  EXPECT_REFUSED(verify_replay(r, test::aero()), "a zstd frame of 67108864 bytes where the chunk says 6240");
}

TEST(ReplayHostile, AnInputsChunkOfMoreThanAMinuteIsRefused) {
  std::vector<Chunk> c = v2_chunks();
  for (Chunk& k : c) {
    if (k.type != kInputs) continue;
    put<std::uint32_t>(k.payload, 8, 100000);
    break;
  }
  EXPECT_REFUSED(parse_replay(file_of(c), "x"), "inputs for 100000 ticks in one chunk (at most 7200)");
}

// A few kB of zeros' frames claim ticks beyond the rules' clock (3 s here): the match would be
// played on for as long as the file says.
TEST(ReplayHostile, InputsPastTheMatchsEndAreRefused) {
  std::vector<Chunk> c = v2_chunks();
  ASSERT_EQ(c.back().type, kEnd);
  const std::uint64_t ticks = get<std::uint64_t>(c.back().payload, 0);
  c.pop_back();
  std::uint64_t next = ticks;
  for (int i = 0; i < 100; ++i, next += 7200) {
    c.push_back({kInputs, inputs_chunk(next, 7200, 2, std::string(7200u * 2 * 52, '\0'))});
  }
  std::string end;
  put_u64(end, next);
  c.push_back({kEnd, end});
  const std::string file = file_of(c);
  EXPECT_LT(file.size(), 1u << 20);
  const Replay r = parse_replay(file, "x");
  EXPECT_EQ(r.ticks, next);  // what the file claims: 100 minutes more
  EXPECT_REFUSED(verify_replay(r, test::aero()), "past the match's end (its rules end it by tick 361)");
  EXPECT_REFUSED(seek_replay(r, test::aero(), next), "past the match's end");
}

TEST(ReplayHostile, KeyframeFramesAreHeldToTheirForm) {
  const auto with_first_keyframe = [](const std::function<void(std::string&)>& change) {
    std::vector<Chunk> c = v2_chunks();
    for (Chunk& k : c) {
      if (k.type != kKeyframe) continue;
      change(k.payload);
      break;
    }
    return file_of(c);
  };
  // A first keyframe that says it is a delta: there is nothing before it to be one against.
  EXPECT_REFUSED(parse_replay(with_first_keyframe([](std::string& p) { p[8] = 1; }), "x"),
                 "a delta keyframe with no keyframe before it");
  EXPECT_REFUSED(parse_replay(with_first_keyframe([](std::string& p) { p[8] = 7; }), "x"),
                 "a keyframe of unknown form 7");
  // A frame that claims a terabyte: refused from the chunk's words, before anything is allocated.
  EXPECT_REFUSED(parse_replay(with_first_keyframe([](std::string& p) { put<std::uint64_t>(p, 9, 1ull << 40); }), "x"),
                 "a keyframe of 1099511627776 bytes (at most 268435456)");
  // The size in the chunk and the frame's own disagree.
  const Replay smaller = parse_replay(
      with_first_keyframe([](std::string& p) { put<std::uint64_t>(p, 9, get<std::uint64_t>(p, 9) - 1); }), "x");
  EXPECT_REFUSED(verify_replay(smaller, test::aero()), "where the chunk says");
  // Bytes of the frame changed (the chunk's checksum fixed up): zstd's own checks, or the
  // state's, refuse it; never a state made of garbage.
  const Replay garbled = parse_replay(with_first_keyframe([](std::string& p) {
                                        for (std::size_t i = 40; i < p.size(); i += 97) p[i] ^= 0x5a;
                                      }),
                                      "x");
  const std::string why = refusal([&] { verify_replay(garbled, test::aero()); });
  EXPECT_TRUE(why.find("keyframe: ") != std::string::npos || why.find("byte ") != std::string::npos) << why;
  EXPECT_NE(why, "");
}

// A delta taken against another base decodes to other bytes: verify finds the keyframe differs
// from the state it reached, and seek refuses the state or finds it of another tick.
TEST(ReplayHostile, ADeltaOnTheWrongBaseIsNoSilentState) {
  std::vector<Chunk> c = v2_chunks();
  std::vector<std::size_t> keys;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c[i].type == kKeyframe) keys.push_back(i);
  ASSERT_GE(keys.size(), 3u);
  // Keyframes 0 (whole), 1 (delta on 0), 2 (whole), 3 (delta on 2): 3's frame moved to 1's place.
  ASSERT_EQ(c[keys[1]].payload[8], 1);
  ASSERT_GE(keys.size(), 4u);
  ASSERT_EQ(c[keys[3]].payload[8], 1);
  const std::uint64_t tick1 = get<std::uint64_t>(c[keys[1]].payload, 0);
  std::string moved = c[keys[3]].payload;
  put<std::uint64_t>(moved, 0, tick1);
  c[keys[1]].payload = moved;
  const Replay r = parse_replay(file_of(c), "x");
  VerifyResult v;
  if (refusal([&] { v = verify_replay(r, test::aero()); }).empty()) {  // or zstd refused the frame
    EXPECT_FALSE(v.ok) << "verified a keyframe decoded against the wrong base";
    EXPECT_EQ(v.first_divergent_tick, static_cast<std::int64_t>(tick1));
  }
  EXPECT_NE(refusal([&] { seek_replay(r, test::aero(), tick1 + 1); }), "");
}

// Issue #35: a replay whose second player flies a design with a picture (drawn-yakko-tuned) holds
// the picture in a texture chunk after the header. Each way a crafted file could lie about it is
// refused: the chunk missing, elsewhere, twice, under a name that is no kite's, in a version that
// has none, with bytes that are no PNG or not the picture the config records.
const std::string& recorded_textured() {
  static const std::string bytes = [] {
    MatchConfig c = test::short_match("pocket", {"flier", "flier"}, 1.0);
    c.players[1].kite = "drawn-yakko-tuned";
    return recording_of(c, BotKind::Flier, "textured");
  }();
  return bytes;
}

std::string file_bytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(f)), {});
}

TEST(ReplayHostile, TheSailsPictureTravelsInItsChunkAndNowhereElse) {
  const std::vector<Chunk> good = chunks_of(recorded_textured());
  ASSERT_GE(good.size(), 3u);
  ASSERT_EQ(good[1].type, kTexture);
  const std::string png = file_bytes(test::asset("kites/drawn-yakko.png"));
  const Replay r = parse_replay(recorded_textured(), "textured");
  ASSERT_EQ(r.textures.size(), 1u);
  EXPECT_EQ(r.textures.at("drawn-yakko-tuned"), png);
  EXPECT_NE(r.config_text.find("\ntexture drawn-yakko-tuned "), std::string::npos);
  EXPECT_TRUE(verify_replay(r, test::aero()).ok);
  const auto parsed = [](const std::vector<Chunk>& c) { return parse_replay(file_of(c), "crafted"); };
  const auto verified = [&](const std::vector<Chunk>& c) { return verify_replay(parsed(c), test::aero()); };
  const auto texture = [](const std::string& kite, const std::string& bytes) {
    std::string p;
    put_str(p, kite);
    put_str(p, bytes);
    return Chunk{kTexture, p};
  };
  std::vector<Chunk> c = good;
  c.erase(c.begin() + 1);
  EXPECT_REFUSED(verified(c), "has a picture (texture");
  c = good;
  std::swap(c[1], c[2]);
  EXPECT_REFUSED(parsed(c), "a texture chunk away from the header");
  c = good;
  c.insert(c.begin() + 1, good[1]);
  EXPECT_REFUSED(parsed(c), "a second picture for the kite 'drawn-yakko-tuned'");
  c = good;
  c[1] = texture("../../etc/passwd", png);
  EXPECT_REFUSED(parsed(c), "which is no kite's name");
  c = good;
  c[1] = texture("drawn-yakko-tuned", std::string(2000, 'x'));
  EXPECT_REFUSED(parsed(c), "not a PNG picture");
  c = good;
  c[1] = texture("drawn-yakko-tuned", file_bytes(test::asset("kites/drawn-star.png")));
  EXPECT_REFUSED(verified(c), "is not the one its config records");
  std::string big = png;
  big.resize(1'200'000);
  c[1] = texture("drawn-yakko-tuned", big);
  EXPECT_REFUSED(parsed(c), "a picture of 1.20 MB; a match allows at most 1 MB");
  c = good;
  put<std::uint32_t>(c[0].payload, 0, 2);
  EXPECT_REFUSED(parsed(c), "a texture chunk in a version 2 replay");
}

}  // namespace
}  // namespace kenka
