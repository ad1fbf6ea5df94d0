#include "kenka/replay.hpp"

#include <unistd.h>

#include <array>
#include <cerrno>
#include <cinttypes>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/text_file.hpp"
#include "kenka/asset_error.hpp"
#include "platform/fnv1a.hpp"

#ifndef KENKA_BUILD_ID
#define KENKA_BUILD_ID "unknown"
#endif

namespace kenka {

namespace {

constexpr char kMagic[8] = {'K', 'E', 'N', 'K', 'A', 'R', 'P', 'L'};
enum ChunkType : std::uint32_t { kHeader = 1, kInputs = 2, kHash = 3, kKeyframe = 4, kEnd = 5 };
constexpr std::uint32_t kMaxChunk = 256u << 20;  // 256 MiB: anything larger is corrupt

std::uint32_t crc32(const char* data, std::size_t n, std::uint32_t crc = 0) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;  // IEEE 802.3 polynomial
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ static_cast<unsigned char>(data[i])) & 0xffu] ^ (crc >> 8);
  return ~crc;
}

// Little-endian binary writing and checked reading.
struct Out {
  std::string b;
  void raw(const void* p, std::size_t n) { b.append(static_cast<const char*>(p), n); }
  void u8(std::uint8_t v) { raw(&v, 1); }
  void u32(std::uint32_t v) { raw(&v, 4); }
  void i32(std::int32_t v) { raw(&v, 4); }
  void u64(std::uint64_t v) { raw(&v, 8); }
  void i64(std::int64_t v) { raw(&v, 8); }
  void f64(double v) { raw(&v, 8); }
  void f32s(const std::vector<float>& v) {
    u64(v.size());
    raw(v.data(), v.size() * sizeof(float));
  }
  void vec3(const Vec3& v) {
    f64(v.x());
    f64(v.y());
    f64(v.z());
  }
  void vec2(const Vec2& v) {
    f64(v.x());
    f64(v.y());
  }
  void str(const std::string& s) {
    u64(s.size());
    raw(s.data(), s.size());
  }
};

struct In {
  const std::string& b;
  std::size_t at = 0;
  std::string source;
  std::uint64_t base = 0;  // file offset of b[0], for messages
  [[noreturn]] void fail(const std::string& what) const {
    throw ReplayError(source + ": byte " + std::to_string(base + at) + ": " + what);
  }
  void raw(void* p, std::size_t n) {
    if (b.size() - at < n) fail("the data ends early");
    std::memcpy(p, b.data() + at, n);
    at += n;
  }
  std::uint8_t u8() {
    std::uint8_t v;
    raw(&v, 1);
    return v;
  }
  std::uint32_t u32() {
    std::uint32_t v;
    raw(&v, 4);
    return v;
  }
  std::int32_t i32() {
    std::int32_t v;
    raw(&v, 4);
    return v;
  }
  std::uint64_t u64() {
    std::uint64_t v;
    raw(&v, 8);
    return v;
  }
  std::int64_t i64() {
    std::int64_t v;
    raw(&v, 8);
    return v;
  }
  double f64() {
    double v;
    raw(&v, 8);
    return v;
  }
  std::uint64_t count(std::size_t item_bytes) {
    const std::uint64_t n = u64();
    if (n > (b.size() - at) / std::max<std::size_t>(item_bytes, 1))
      fail("a count of " + std::to_string(n) + " is larger than the data");
    return n;
  }
  std::vector<float> f32s() {
    std::vector<float> v(count(sizeof(float)));
    raw(v.data(), v.size() * sizeof(float));
    return v;
  }
  Vec3 vec3() {
    const double x = f64(), y = f64(), z = f64();
    return Vec3(x, y, z);
  }
  Vec2 vec2() {
    const double x = f64(), y = f64();
    return Vec2(x, y);
  }
  std::string str() {
    std::string s(count(1), '\0');
    raw(s.data(), s.size());
    return s;
  }
};

void put_chain(Out& o, const ChainState& c) {
  o.u64(c.x.size());
  for (const auto& p : c.x) o.vec3(p);
  for (const auto& p : c.v) o.vec3(p);
  o.u64(c.rest_m.size());
  for (double r : c.rest_m) o.f64(r);
  for (double m : c.material_m) o.f64(m);
  o.u64(c.tension_n.size());
  for (double t : c.tension_n) o.f64(t);
}

ChainState get_chain(In& in) {
  ChainState c;
  const std::uint64_t nodes = in.count(48);
  c.x.resize(nodes);
  c.v.resize(nodes);
  for (auto& p : c.x) p = in.vec3();
  for (auto& p : c.v) p = in.vec3();
  const std::uint64_t segs = in.count(8);
  if (segs + 1 != nodes && !(segs == 0 && nodes == 0)) in.fail("a chain's segments do not match its nodes");
  c.rest_m.resize(segs);
  for (double& r : c.rest_m) r = in.f64();
  c.material_m.resize(nodes);
  for (double& m : c.material_m) m = in.f64();
  c.tension_n.resize(in.count(8));
  for (double& t : c.tension_n) t = in.f64();
  return c;
}

std::string file_text(const std::string& path) {
  return detail::read_text_file(path);
}

std::string hex(std::uint64_t v) {
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
  return buf;
}

std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

std::string build_id() {
  return KENKA_BUILD_ID;
}

std::string config_to_text(const MatchConfig& c, const std::string& arena_ref) {
  std::ostringstream o;
  o << "kenka-match 1\n";
  o << "arena " << arena_ref << "\n";
  o << "arena_fnv " << hex(fnv1a(file_text(resolve_arena_path(arena_ref)))) << "\n";
  o << "seed " << c.seed << "\n";
  o << "wind " << g17(c.wind_m_s) << " " << g17(c.wind_direction_deg) << " " << g17(c.gustiness) << " "
    << g17(c.wind_spinup_s) << " " << c.wind_hz << "\n";
  o << "grid " << c.grid_cells.x() << " " << c.grid_cells.y() << " " << c.grid_cells.z() << "\n";
  o << "tick " << g17(c.dt_s) << " " << c.substeps << "\n";
  const RulesModel& r = c.rules;
  o << "rules " << (r.teams ? 1 : 0) << " " << g17(r.match_s) << " " << g17(r.points_cut) << " "
    << g17(r.points_per_cut_height_m) << " " << g17(r.points_last_flying) << " " << g17(r.kite_down_height_m) << " "
    << g17(r.launch_grace_s) << "\n";
  for (const WindChange& w : c.schedule) {
    o << "turn " << g17(w.time_s) << " " << g17(w.ramp_s) << " " << g17(w.speed_m_s) << " " << g17(w.direction_deg)
      << "\n";
  }
  for (const PlayerConfig& p : c.players) {
    o << "player " << p.name << "|" << p.kite << "|" << hex(fnv1a(file_text(resolve_kite_path(p.kite)))) << "|"
      << g17(p.line.length_m) << "|" << p.line.segments << "|" << p.line.material << "|" << g17(p.line.diameter_m)
      << "|" << g17(p.line.abrasiveness) << "|" << p.team << "|" << p.bot << "\n";
  }
  return o.str();
}

MatchConfig config_from_text(const std::string& text, const std::string& source, std::string& arena_ref) {
  MatchConfig c;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  auto fail = [&](const std::string& what) {
    throw ReplayError(source + ": config line " + std::to_string(n) + ": " + what);
  };
  bool have_arena = false;
  while (std::getline(in, line)) {
    ++n;
    std::istringstream l(line);
    std::string key;
    l >> key;
    if (key == "kenka-match") {
      int v = 0;
      l >> v;
      if (v != 1) fail("config version " + std::to_string(v) + " is not 1");
    } else if (key == "arena") {
      l >> arena_ref;
      try {
        c.arena = load_arena(resolve_arena_path(arena_ref));
      } catch (const AssetError& e) {
        fail(std::string("the replay's arena: ") + e.what());
      }
      have_arena = true;
    } else if (key == "arena_fnv") {
      std::string h;
      l >> h;
      if (h != hex(fnv1a(file_text(resolve_arena_path(arena_ref))))) {
        fail("the arena file " + resolve_arena_path(arena_ref) + " has changed since the replay was recorded");
      }
    } else if (key == "seed") {
      l >> c.seed;
    } else if (key == "wind") {
      l >> c.wind_m_s >> c.wind_direction_deg >> c.gustiness >> c.wind_spinup_s >> c.wind_hz;
    } else if (key == "grid") {
      l >> c.grid_cells.x() >> c.grid_cells.y() >> c.grid_cells.z();
    } else if (key == "tick") {
      l >> c.dt_s >> c.substeps;
    } else if (key == "rules") {
      int teams = 0;
      RulesModel& r = c.rules;
      l >> teams >> r.match_s >> r.points_cut >> r.points_per_cut_height_m >> r.points_last_flying >>
          r.kite_down_height_m >> r.launch_grace_s;
      r.teams = teams != 0;
    } else if (key == "turn") {
      WindChange w;
      l >> w.time_s >> w.ramp_s >> w.speed_m_s >> w.direction_deg;
      c.schedule.push_back(w);
    } else if (key == "player") {
      std::string rest;
      std::getline(l, rest);
      if (!rest.empty() && rest[0] == ' ') rest.erase(0, 1);
      std::vector<std::string> f;
      std::stringstream parts(rest);
      std::string item;
      while (std::getline(parts, item, '|')) f.push_back(item);
      if (!rest.empty() && rest.back() == '|') f.emplace_back();  // a person: no bot named last
      if (f.size() != 10) fail("a player needs 10 fields, got " + std::to_string(f.size()));
      PlayerConfig p;
      p.name = f[0];
      p.kite = f[1];
      std::string kite_text;
      try {
        kite_text = file_text(resolve_kite_path(p.kite));
      } catch (const AssetError& e) {
        fail(std::string("the replay's kite: ") + e.what());
      }
      if (f[2] != hex(fnv1a(kite_text)))
        fail("the kite file " + resolve_kite_path(p.kite) + " has changed since the replay was recorded");
      try {
        p.line.length_m = std::stod(f[3]);
        p.line.segments = std::stoi(f[4]);
        p.line.material = f[5];
        p.line.diameter_m = std::stod(f[6]);
        p.line.abrasiveness = std::stod(f[7]);
        p.team = std::stoi(f[8]);
      } catch (const std::exception&) {
        fail("a player's numbers do not parse");
      }
      p.bot = f[9];
      c.players.push_back(p);
    } else if (!key.empty()) {
      fail("unknown key '" + key + "'");
    }
    if (l.fail() && key != "player") fail("the values of '" + key + "' do not parse");
  }
  if (!have_arena) fail("no arena");
  return c;
}

std::string serialize_state(const State& s) {
  Out o;
  o.u64(s.tick);
  o.f32s(s.wind.u);
  o.f32s(s.wind.v);
  o.f32s(s.wind.w);
  o.f32s(s.wind.pressure);
  o.u64(s.wind.steps);
  o.f64(s.wind.time_s);
  o.u64(s.fliers.size());
  for (const FlierState& f : s.fliers) {
    const KiteBodyState& k = f.kite;
    o.vec3(k.x);
    o.vec3(k.v);
    o.f64(k.q.w());
    o.f64(k.q.x());
    o.f64(k.q.y());
    o.f64(k.q.z());
    o.vec3(k.w_body);
    o.f64(k.spar_load_n);
    o.f64(k.span_ratio);
    o.f64(k.angle_of_attack_deg);
    put_chain(o, f.line);
    o.u64(f.tails.size());
    for (const auto& t : f.tails) put_chain(o, t);
    o.vec3(f.hand);
    o.vec3(f.hand_v);
    o.f64(f.reel_material_m);
    o.u8(f.line_cut ? 1 : 0);
    put_chain(o, f.remnant);
    o.u64(f.wear.size());
    for (const WearSpot& w : f.wear) {
      o.i64(w.bin);
      o.f64(w.worn_m3);
      o.i32(w.last_cutter);
    }
    o.i32(f.overload_ticks);
  }
  o.u64(s.contacts.hooks.size());
  for (const Hook& h : s.contacts.hooks) {
    o.i32(h.flier_a);
    o.i32(h.chain_a);
    o.i32(h.flier_b);
    o.i32(h.chain_b);
    o.f64(h.s_a_m);
    o.f64(h.s_b_m);
    o.i32(h.side);
    o.u64(h.since_tick);
  }
  o.u64(s.players.size());
  for (const PlayerState& p : s.players) {
    o.vec2(p.x);
    o.vec2(p.v);
    o.vec3(p.workspace_m);
    o.u8(p.connected ? 1 : 0);
  }
  o.u8(s.progress.started ? 1 : 0);
  o.u8(s.progress.over ? 1 : 0);
  o.u64(s.progress.score.size());
  for (double x : s.progress.score) o.f64(x);
  o.u64(s.progress.down.size());
  for (auto d : s.progress.down) o.u8(d);
  return o.b;
}

State deserialize_state(const std::string& bytes, const std::string& source) {
  In in{bytes, 0, source};
  State s;
  s.tick = in.u64();
  s.wind.u = in.f32s();
  s.wind.v = in.f32s();
  s.wind.w = in.f32s();
  s.wind.pressure = in.f32s();
  s.wind.steps = in.u64();
  s.wind.time_s = in.f64();
  s.fliers.resize(in.count(100));
  for (FlierState& f : s.fliers) {
    KiteBodyState& k = f.kite;
    k.x = in.vec3();
    k.v = in.vec3();
    const double w = in.f64(), x = in.f64(), y = in.f64(), z = in.f64();
    k.q = Quat(w, x, y, z);
    k.w_body = in.vec3();
    k.spar_load_n = in.f64();
    k.span_ratio = in.f64();
    k.angle_of_attack_deg = in.f64();
    f.line = get_chain(in);
    f.tails.resize(in.count(24));
    for (auto& t : f.tails) t = get_chain(in);
    f.hand = in.vec3();
    f.hand_v = in.vec3();
    f.reel_material_m = in.f64();
    f.line_cut = in.u8() != 0;
    f.remnant = get_chain(in);
    std::vector<WearSpot> spots(in.count(20));
    for (WearSpot& w : spots) {
      w.bin = in.i64();
      w.worn_m3 = in.f64();
      w.last_cutter = in.i32();
    }
    if (!f.wear.assign(std::move(spots))) in.fail("a line's wear spots are not in order of their bins");
    f.overload_ticks = in.i32();
  }
  s.contacts.hooks.resize(in.count(44));
  for (Hook& h : s.contacts.hooks) {
    h.flier_a = in.i32();
    h.chain_a = in.i32();
    h.flier_b = in.i32();
    h.chain_b = in.i32();
    h.s_a_m = in.f64();
    h.s_b_m = in.f64();
    h.side = in.i32();
    h.since_tick = in.u64();
  }
  s.players.resize(in.count(57));
  for (PlayerState& p : s.players) {
    p.x = in.vec2();
    p.v = in.vec2();
    p.workspace_m = in.vec3();
    p.connected = in.u8() != 0;
  }
  s.progress.started = in.u8() != 0;
  s.progress.over = in.u8() != 0;
  s.progress.score.resize(in.count(8));
  for (double& x : s.progress.score) x = in.f64();
  s.progress.down.resize(in.count(1));
  for (auto& d : s.progress.down) d = in.u8();
  if (in.at != bytes.size()) in.fail("bytes left over after the state");
  return s;
}

ReplayWriter::ReplayWriter(const std::string& path, const MatchConfig& config, const std::string& arena_ref,
                           const State& initial, int hash_every, int keyframe_every, int ticks_per_chunk)
    : path_(path),
      part_(path + ".part"),
      hash_every_(std::max(1, hash_every)),
      keyframe_every_(std::max(1, keyframe_every)),
      ticks_per_chunk_(std::max(1, ticks_per_chunk)),
      first_buffered_tick_(initial.tick),
      players_(static_cast<int>(config.players.size())) {
  file_ = std::fopen(part_.c_str(), "wb");
  if (!file_) throw ReplayError(part_ + ": cannot write (" + std::strerror(errno) + ")");
  if (std::fwrite(kMagic, 1, sizeof kMagic, file_) != sizeof kMagic) throw ReplayError(part_ + ": write failed");
  Out h;
  h.u32(kReplayVersion);
  h.str(build_id());
  h.str(config_to_text(config, arena_ref));
  chunk(kHeader, h.b);
  Out k;
  k.u64(initial.tick);
  k.str(serialize_state(initial));
  chunk(kKeyframe, k.b);
  Out hs;
  hs.u64(initial.tick);
  hs.u64(state_hash(initial));
  chunk(kHash, hs.b);
}

ReplayWriter::~ReplayWriter() {
  if (file_) std::fclose(file_);  // unfinished: the .part file stays, readable up to its last chunk
}

void ReplayWriter::chunk(std::uint32_t type, const std::string& payload) {
  Out o;
  o.u32(type);
  o.u32(static_cast<std::uint32_t>(payload.size()));
  o.b += payload;
  o.u32(crc32(o.b.data(), o.b.size()));
  if (std::fwrite(o.b.data(), 1, o.b.size(), file_) != o.b.size() || std::fflush(file_) != 0) {
    throw ReplayError(part_ + ": write failed (" + std::strerror(errno) + ")");
  }
  ::fsync(::fileno(file_));  // on the disk before the next chunk: a crash loses at most that one
}

void ReplayWriter::flush_inputs() {
  if (buffered_.empty()) return;
  Out o;
  o.u64(first_buffered_tick_);
  o.u32(static_cast<std::uint32_t>(buffered_.size()));
  o.u32(static_cast<std::uint32_t>(players_));
  for (const Inputs& in : buffered_) {
    for (int p = 0; p < players_; ++p) {
      const PlayerInput pi = p < static_cast<int>(in.players.size()) ? in.players[p] : PlayerInput{};
      o.vec3(pi.workspace_m);
      o.f64(pi.reel_rate_m_s);
      o.vec2(pi.walk_m_s);
      o.u32(pi.buttons);
    }
  }
  chunk(kInputs, o.b);
  first_buffered_tick_ += buffered_.size();
  buffered_.clear();
}

void ReplayWriter::record(const Inputs& inputs, const State& after) {
  buffered_.push_back(inputs);
  if (static_cast<int>(buffered_.size()) >= ticks_per_chunk_) flush_inputs();
  const std::uint64_t t = after.tick;
  const bool hash = t % static_cast<std::uint64_t>(hash_every_) == 0;
  const bool key = t % static_cast<std::uint64_t>(keyframe_every_) == 0;
  if (hash || key) flush_inputs();
  if (hash) {
    Out o;
    o.u64(t);
    o.u64(state_hash(after));
    chunk(kHash, o.b);
  }
  if (key) {
    Out o;
    o.u64(t);
    o.str(serialize_state(after));
    chunk(kKeyframe, o.b);
  }
}

void ReplayWriter::finish() {
  if (!file_) return;
  flush_inputs();
  Out o;
  o.u64(first_buffered_tick_);
  chunk(kEnd, o.b);
  if (std::fclose(file_) != 0) {
    file_ = nullptr;
    throw ReplayError(part_ + ": close failed (" + std::strerror(errno) + ")");
  }
  file_ = nullptr;
  std::error_code ec;
  std::filesystem::rename(part_, path_, ec);
  if (ec) throw ReplayError(path_ + ": cannot move " + part_ + " into place (" + ec.message() + ")");
}

Replay read_replay(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw ReplayError(path + ": cannot open file (" + std::strerror(errno) + ")");
  std::ostringstream buf;
  buf << f.rdbuf();
  const std::string b = buf.str();
  Replay r;
  r.bytes = b.size();
  if (b.size() < sizeof kMagic || std::memcmp(b.data(), kMagic, sizeof kMagic) != 0) {
    throw ReplayError(path + ": byte 0: not a kenka replay (no KENKARPL mark)");
  }
  std::size_t at = sizeof kMagic;
  bool ended = false;
  while (at < b.size()) {
    const std::size_t start = at;
    if (b.size() - at < 8)
      throw ReplayError(path + ": byte " + std::to_string(start) + ": the file is cut inside a chunk's header");
    std::uint32_t type, length;
    std::memcpy(&type, b.data() + at, 4);
    std::memcpy(&length, b.data() + at + 4, 4);
    if (length > kMaxChunk)
      throw ReplayError(path + ": byte " + std::to_string(start) + ": a chunk claims " + std::to_string(length) +
                        " bytes");
    if (b.size() - at < 12 + static_cast<std::size_t>(length)) {
      throw ReplayError(path + ": byte " + std::to_string(start) + ": the file is cut inside a chunk of " +
                        std::to_string(length) + " bytes (the recording stopped here)");
    }
    std::uint32_t stored;
    std::memcpy(&stored, b.data() + at + 8 + length, 4);
    if (crc32(b.data() + at, 8 + length) != stored) {
      throw ReplayError(path + ": byte " + std::to_string(start) + ": chunk checksum mismatch (the file is corrupt)");
    }
    const std::string payload = b.substr(at + 8, length);
    In in{payload, 0, path, start + 8};
    if (r.chunks == 0 && type != kHeader) in.fail("the first chunk is not the header");
    switch (type) {
      case kHeader:
        r.version = in.u32();
        if (r.version != kReplayVersion)
          in.fail("replay version " + std::to_string(r.version) + " (this kenka reads 1)");
        r.build = in.str();
        r.config_text = in.str();
        break;
      case kInputs: {
        const std::uint64_t first = in.u64();
        const std::uint32_t count = in.u32(), players = in.u32();
        if (first != r.inputs.size())
          in.fail("inputs for tick " + std::to_string(first) + " where " + std::to_string(r.inputs.size()) +
                  " was next");
        if (players > kMaxPlayers) in.fail("inputs for " + std::to_string(players) + " players");
        if (static_cast<std::uint64_t>(count) * players * 52 != payload.size() - 16)
          in.fail("the inputs' size does not match their count");
        for (std::uint32_t t = 0; t < count; ++t) {
          Inputs tick;
          for (std::uint32_t p = 0; p < players; ++p) {
            PlayerInput pi;
            pi.workspace_m = in.vec3();
            pi.reel_rate_m_s = in.f64();
            pi.walk_m_s = in.vec2();
            pi.buttons = in.u32();
            tick.players.push_back(pi);
          }
          r.inputs.push_back(tick);
        }
        break;
      }
      case kHash: {
        const std::uint64_t t = in.u64();
        r.hashes[t] = in.u64();
        break;
      }
      case kKeyframe: {
        const std::uint64_t t = in.u64();
        r.keyframes[t] = in.str();
        break;
      }
      case kEnd:
        if (in.u64() != r.inputs.size()) in.fail("the end mark does not match the inputs");
        ended = true;
        break;
      default:
        in.fail("unknown chunk type " + std::to_string(type));
    }
    ++r.chunks;
    at += 12 + length;
  }
  if (r.chunks == 0) throw ReplayError(path + ": byte 8: no header");
  r.finished = ended;
  return r;
}

namespace {

Match match_of(const Replay& r, const AeroTable& aero) {
  std::string arena_ref;
  MatchConfig c = config_from_text(r.config_text, "replay config", arena_ref);
  return make_match(c, aero);
}

}  // namespace

VerifyResult verify_replay(const Replay& r, const AeroTable& aero) {
  VerifyResult out;
  if (r.build != build_id()) {
    out.note = "recorded by build " + r.build + ", replayed by build " + build_id();
  }
  Match m = match_of(r, aero);
  auto check = [&](std::uint64_t tick) {
    const auto it = r.hashes.find(tick);
    if (it == r.hashes.end()) return true;
    ++out.hashes_checked;
    if (state_hash(m.state) == it->second) return true;
    out.ok = false;
    out.first_divergent_tick = static_cast<std::int64_t>(tick);
    return false;
  };
  if (!check(0)) return out;
  for (const Inputs& in : r.inputs) {
    step(m.model, m.state, in, m.workspace);
    ++out.ticks;
    if (!check(m.state.tick)) return out;
  }
  return out;
}

Match seek_replay(const Replay& r, const AeroTable& aero, std::uint64_t tick) {
  if (tick > r.inputs.size()) {
    throw ReplayError("tick " + std::to_string(tick) + " is past the replay's end (" + std::to_string(r.inputs.size()) +
                      ")");
  }
  Match m = match_of(r, aero);
  auto it = r.keyframes.upper_bound(tick);
  if (it != r.keyframes.begin()) {
    --it;
    m.state = deserialize_state(it->second, "keyframe at tick " + std::to_string(it->first));
  }
  while (m.state.tick < tick) step(m.model, m.state, r.inputs[m.state.tick], m.workspace);
  return m;
}

}  // namespace kenka
