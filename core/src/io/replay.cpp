// The replay file: its chunks, written one at a time as the match goes, and read back checked
// (docs/replay-format.md). The State in a keyframe is io/state_codec.cpp's, the config in the
// header io/match_config_text.cpp's; playing a replay again is match/replay_play.cpp's.
#include "kenka/replay.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "io/binary_codec.hpp"
#include "io/regular_file.hpp"
#include "kenka/output_file.hpp"

#ifndef KENKA_BUILD_ID
#define KENKA_BUILD_ID "unknown"
#endif

namespace kenka {

using detail::BinaryIn;
using detail::BinaryOut;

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

}  // namespace

std::string build_id() {
  return KENKA_BUILD_ID;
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
  std::string why;
  switch (output_target(path, why)) {
    case OutputTarget::Refused:
      throw ReplayError(why);
    case OutputTarget::Stdout:
      throw ReplayError("a replay is not written to standard output, where the match reports; name a file or a FIFO");
    case OutputTarget::Fifo:
      file_ = std::fopen(path.c_str(), "wb");
      direct_ = true;
      part_ = path;
      break;
    case OutputTarget::New:
    case OutputTarget::Regular:
      file_ = std::fopen(part_.c_str(), "wb");
      break;
  }
  if (!file_) throw ReplayError(part_ + ": cannot write (" + std::strerror(errno) + ")");
  if (std::fwrite(kMagic, 1, sizeof kMagic, file_) != sizeof kMagic) throw ReplayError(part_ + ": write failed");
  BinaryOut h;
  h.u32(kReplayVersion);
  h.str(build_id());
  h.str(config_to_text(config, arena_ref));
  chunk(kHeader, h.b);
  BinaryOut k;
  k.u64(initial.tick);
  k.str(serialize_state(initial));
  chunk(kKeyframe, k.b);
  BinaryOut hs;
  hs.u64(initial.tick);
  hs.u64(state_hash(initial));
  chunk(kHash, hs.b);
}

ReplayWriter::~ReplayWriter() {
  if (file_) std::fclose(file_);  // unfinished: the .part file stays, readable up to its last chunk
}

void ReplayWriter::chunk(std::uint32_t type, const std::string& payload) {
  BinaryOut o;
  o.u32(type);
  o.u32(static_cast<std::uint32_t>(payload.size()));
  o.b += payload;
  o.u32(crc32(o.b.data(), o.b.size()));
  if (std::fwrite(o.b.data(), 1, o.b.size(), file_) != o.b.size() || std::fflush(file_) != 0) {
    throw ReplayError(part_ + ": write failed (" + std::strerror(errno) + ")");
  }
  if (!direct_) ::fsync(::fileno(file_));  // on the disk before the next chunk: a crash loses at most that one
}

void ReplayWriter::flush_inputs() {
  if (buffered_.empty()) return;
  BinaryOut o;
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
    BinaryOut o;
    o.u64(t);
    o.u64(state_hash(after));
    chunk(kHash, o.b);
  }
  if (key) {
    BinaryOut o;
    o.u64(t);
    o.str(serialize_state(after));
    chunk(kKeyframe, o.b);
  }
}

void ReplayWriter::finish() {
  if (!file_) return;
  flush_inputs();
  BinaryOut o;
  o.u64(first_buffered_tick_);
  chunk(kEnd, o.b);
  if (std::fclose(file_) != 0) {
    file_ = nullptr;
    throw ReplayError(part_ + ": close failed (" + std::strerror(errno) + ")");
  }
  file_ = nullptr;
  if (direct_) return;
  std::error_code ec;
  std::filesystem::rename(part_, path_, ec);
  if (ec) throw ReplayError(path_ + ": cannot move " + part_ + " into place (" + ec.message() + ")");
}

Replay read_replay(const std::string& path) {
  detail::FileBytes f = detail::read_regular_file(path, 0, "a replay");
  if (!f.error.empty()) throw ReplayError(f.error);
  return parse_replay(f.bytes, path);
}

Replay parse_replay(const std::string& b, const std::string& path) {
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
    BinaryIn in{payload, 0, path, start + 8};
    if (r.chunks == 0 && type != kHeader) in.fail("the first chunk is not the header");
    if (ended) in.fail("a chunk after the end mark");
    switch (type) {
      case kHeader:
        if (r.chunks != 0) in.fail("a second header");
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
        // Players first: with none, any count would fit an empty chunk (2^32 - 1 empty ticks
        // asked for 100 GB).
        if (players < 1 || players > kMaxPlayers) in.fail("inputs for " + std::to_string(players) + " players");
        if (r.players != 0 && static_cast<int>(players) != r.players)
          in.fail("inputs for " + std::to_string(players) + " players after inputs for " + std::to_string(r.players));
        r.players = static_cast<int>(players);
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
        // The writer stores a tick's hash after the inputs that reach it, and once.
        if (t > r.inputs.size()) in.fail("a state hash for tick " + std::to_string(t) + ", past the inputs' end");
        if (!r.hashes.emplace(t, in.u64()).second) in.fail("a second state hash for tick " + std::to_string(t));
        break;
      }
      case kKeyframe: {
        const std::uint64_t t = in.u64();
        if (t > r.inputs.size()) in.fail("a keyframe for tick " + std::to_string(t) + ", past the inputs' end");
        if (!r.keyframes.emplace(t, in.str()).second) in.fail("a second keyframe for tick " + std::to_string(t));
        r.keyframe_offsets[t] = start;
        break;
      }
      case kEnd:
        if (in.u64() != r.inputs.size()) in.fail("the end mark does not match the inputs");
        ended = true;
        break;
      default:
        in.fail("unknown chunk type " + std::to_string(type));
    }
    if (in.at != payload.size()) in.fail("bytes left over in the chunk");
    ++r.chunks;
    at += 12 + length;
  }
  if (r.chunks == 0) throw ReplayError(path + ": byte 8: no header");
  r.finished = ended;
  return r;
}

}  // namespace kenka
