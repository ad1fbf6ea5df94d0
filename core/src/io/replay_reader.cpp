// The replay file read back, a chunk at a time, and checked as it goes (docs/replay-format.md,
// "What a reader refuses"): version 1's plain chunks and version 2's zstd frames. What it holds
// is the chunk in hand and, for version 2, the last keyframe it decoded (the base of the next
// delta), so that an hour's replay is verified, sought in and rendered in the memory of a
// minute's.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <limits>

#include "io/binary_codec.hpp"
#include "io/keyframe_planes.hpp"
#include "io/regular_file.hpp"
#include "io/replay_chunks.hpp"
#include "io/text_file.hpp"
#include "io/zstd_frame.hpp"
#include "kenka/design_rules.hpp"
#include "kenka/replay.hpp"
#include "kenka/scenario.hpp"

namespace kenka {

using detail::BinaryIn;

struct ReplayReader::Impl {
  std::string source;
  std::shared_ptr<const std::string> memory;  // or a file:
  int fd = -1;
  std::uint64_t size = 0;
  std::uint64_t at = 0;
  std::string chunk;  // the one in hand: its header, payload and checksum

  std::uint32_t version = 0;
  std::string build, config_text;
  std::map<std::string, std::string> textures;
  int chunks = 0;
  bool ended = false;
  std::uint64_t ticks = 0;  // of inputs so far
  int players = 0;
  std::int64_t last_hash = -1, last_keyframe = -1;
  std::string base;  // the last keyframe decoded (version 2)
  bool base_valid = false;
  std::uint64_t inputs_from = 0, states_from = 0;

  ~Impl() {
    if (fd >= 0) ::close(fd);
  }

  [[noreturn]] void fail_at(std::uint64_t offset, const std::string& what) const {
    throw ReplayError(source + ": byte " + std::to_string(offset) + ": " + what);
  }

  // n bytes at `offset` into `out`: false where the file ends first.
  bool read_at(std::uint64_t offset, std::size_t n, std::string& out) {
    out.resize(n);
    if (memory) {
      if (offset > memory->size() || memory->size() - offset < n) return false;
      if (n != 0) std::memcpy(out.data(), memory->data() + offset, n);
      return true;
    }
    std::size_t got = 0;
    while (got < n) {
      const ssize_t r = ::pread(fd, out.data() + got, n - got, static_cast<off_t>(offset + got));
      if (r < 0 && errno == EINTR) continue;
      if (r < 0) fail_at(offset + got, std::string("read error (") + std::strerror(errno) + ")");
      if (r == 0) return false;
      got += static_cast<std::size_t>(r);
    }
    return true;
  }

  std::uint64_t length() const { return memory ? memory->size() : size; }

  void open() {
    std::string mark;
    if (!read_at(0, sizeof detail::kReplayMagic, mark) ||
        std::memcmp(mark.data(), detail::kReplayMagic, sizeof detail::kReplayMagic) != 0) {
      fail_at(0, "not a kenka replay (no KENKARPL mark)");
    }
    at = sizeof detail::kReplayMagic;
    ReplayChunk header;
    if (!next(header)) fail_at(at, "no header");
    // The sails' pictures stand right after the header (version 3): read with it.
    std::string head;
    while (at < length() && read_at(at, 4, head) && head.compare(0, 4, "\x06\0\0\0", 4) == 0) {
      std::uint32_t type;
      std::string payload;
      std::uint64_t start;
      next_raw(type, payload, start);
      BinaryIn in{payload, 0, source, start + 8};
      if (version < 3) in.fail("a texture chunk in a version " + std::to_string(version) + " replay");
      if (textures.size() == static_cast<std::size_t>(kMaxPlayers)) in.fail("more pictures than players");
      const std::string kite = in.str();
      if (!is_asset_name(kite)) in.fail("a picture for '" + detail::shown(kite) + "', which is no kite's name");
      std::string png = in.str();
      if (in.at != payload.size()) in.fail("bytes left over in the chunk");
      if (const std::string why = texture_problem(png); !why.empty())
        in.fail("the picture of the kite '" + kite + "': " + why);
      if (!textures.emplace(kite, std::move(png)).second) in.fail("a second picture for the kite '" + kite + "'");
      ++chunks;
    }
  }

  // The next chunk's type and payload (checked against its CRC); false at the file's end.
  bool next_raw(std::uint32_t& type, std::string& payload, std::uint64_t& start) {
    start = at;
    if (at >= length()) return false;
    std::string head;
    if (!read_at(at, 8, head)) fail_at(start, "the file is cut inside a chunk's header");
    std::uint32_t length_bytes;
    std::memcpy(&type, head.data(), 4);
    std::memcpy(&length_bytes, head.data() + 4, 4);
    if (length_bytes > detail::kMaxChunkBytes)
      fail_at(start, "a chunk claims " + std::to_string(length_bytes) + " bytes");
    // The size is checked before the chunk is read, so a cut file claims no memory.
    if (length() - at < 12 + static_cast<std::uint64_t>(length_bytes) ||
        !read_at(at, 12 + static_cast<std::size_t>(length_bytes), chunk)) {
      fail_at(start, "the file is cut inside a chunk of " + std::to_string(length_bytes) +
                         " bytes (the recording stopped here)");
    }
    std::uint32_t stored;
    std::memcpy(&stored, chunk.data() + 8 + length_bytes, 4);
    if (detail::crc32(chunk.data(), 8 + length_bytes) != stored)
      fail_at(start, "chunk checksum mismatch (the file is corrupt)");
    payload.assign(chunk, 8, length_bytes);
    at += 12 + length_bytes;
    return true;
  }

  // Where a hash or keyframe may stand: once, in rising order, right after the inputs that
  // reach its tick (the writer's order, which verify follows as it steps).
  void place(BinaryIn& in, std::uint64_t t, std::int64_t& last, const char* what) const {
    if (t > ticks) in.fail(std::string(what) + " for tick " + std::to_string(t) + ", past the inputs' end");
    if (last >= 0 && t == static_cast<std::uint64_t>(last))
      in.fail(std::string("a second ") + (what + 2) + " for tick " + std::to_string(t));
    if (last >= 0 && t < static_cast<std::uint64_t>(last))
      in.fail(std::string(what) + " for tick " + std::to_string(t) + " after one for tick " + std::to_string(last));
    if (t != ticks)
      in.fail(std::string(what) + " for tick " + std::to_string(t) + " among the inputs of tick " +
              std::to_string(ticks) + " (out of place)");
    last = static_cast<std::int64_t>(t);
  }

  void inputs_of(BinaryIn& in, const std::string& entries, std::uint32_t count, std::uint32_t n_players,
                 std::vector<Inputs>& out) const {
    BinaryIn e{entries, 0, in.source, in.base + in.at};
    out.resize(count);
    for (Inputs& tick : out) {
      tick.players.resize(n_players);
      for (PlayerInput& pi : tick.players) {
        pi.workspace_m = e.vec3();
        pi.reel_rate_m_s = e.f64();
        pi.walk_m_s = e.vec2();
        pi.buttons = e.u32();
      }
    }
  }

  bool next(ReplayChunk& c) {
    std::uint32_t type;
    std::string payload;
    std::uint64_t start;
    if (!next_raw(type, payload, start)) return false;
    c = ReplayChunk{};
    c.kind = ReplayChunk::Kind::End;
    c.offset = start;
    c.stored_bytes = 12 + payload.size();
    BinaryIn in{payload, 0, source, start + 8};
    if (chunks == 0 && type != detail::kHeaderChunk) in.fail("the first chunk is not the header");
    if (ended) in.fail("a chunk after the end mark");
    switch (type) {
      case detail::kHeaderChunk:
        if (chunks != 0) in.fail("a second header");
        version = in.u32();
        if (version < 1 || version > kReplayVersion)
          in.fail("replay version " + std::to_string(version) + " (this kenka reads 1 to 3)");
        build = in.str();
        config_text = in.str();
        break;
      case detail::kInputsChunk: {
        c.kind = ReplayChunk::Kind::Inputs;
        const std::uint64_t first = in.u64();
        const std::uint32_t count = in.u32(), n_players = in.u32();
        if (first != ticks)
          in.fail("inputs for tick " + std::to_string(first) + " where " + std::to_string(ticks) + " was next");
        // Players first: with none, any count would fit an empty chunk (2^32 - 1 empty ticks
        // asked for 100 GB).
        if (n_players < 1 || n_players > kMaxPlayers) in.fail("inputs for " + std::to_string(n_players) + " players");
        if (players != 0 && static_cast<int>(n_players) != players)
          in.fail("inputs for " + std::to_string(n_players) + " players after inputs for " + std::to_string(players));
        if (count == 0) in.fail("an inputs chunk of no ticks");
        if (count > detail::kMaxTicksPerChunk)
          in.fail("inputs for " + std::to_string(count) + " ticks in one chunk (at most " +
                  std::to_string(detail::kMaxTicksPerChunk) + ")");
        players = static_cast<int>(n_players);
        const std::uint64_t raw = static_cast<std::uint64_t>(count) * n_players * detail::kInputBytes;
        const bool wanted = first + count > inputs_from;
        if (version == 1) {
          if (raw != payload.size() - 16) in.fail("the inputs' size does not match their count");
          if (wanted) inputs_of(in, payload.substr(16), count, n_players, c.inputs);
        } else if (wanted) {
          std::string entries;
          const std::string why = detail::zstd_decompress(payload.data() + 16, payload.size() - 16, raw, {}, entries);
          if (!why.empty()) in.fail("inputs: " + why);
          inputs_of(in, entries, count, n_players, c.inputs);
        }
        in.at = payload.size();
        c.tick = first;
        c.count = count;
        ticks += count;
        break;
      }
      case detail::kHashChunk: {
        c.kind = ReplayChunk::Kind::Hash;
        c.tick = in.u64();
        place(in, c.tick, last_hash, "a state hash");
        c.hash = in.u64();
        break;
      }
      case detail::kKeyframeChunk: {
        c.kind = ReplayChunk::Kind::Keyframe;
        c.tick = in.u64();
        const bool first_keyframe = last_keyframe < 0;
        place(in, c.tick, last_keyframe, "a keyframe");
        const bool wanted = c.tick >= states_from;
        if (version == 1) {
          c.state = in.str();
          if (!wanted) c.state.clear();
          break;
        }
        const std::uint8_t form = in.u8();
        if (form != detail::kFullKeyframe && form != detail::kDeltaKeyframe)
          in.fail("a keyframe of unknown form " + std::to_string(form));
        c.delta = form == detail::kDeltaKeyframe;
        const std::uint64_t raw = in.u64();
        if (raw > detail::kMaxKeyframeRawBytes)
          in.fail("a keyframe of " + std::to_string(raw) + " bytes (at most " +
                  std::to_string(detail::kMaxKeyframeRawBytes) + ")");
        if (c.delta && first_keyframe) in.fail("a delta keyframe with no keyframe before it");
        if (!wanted) {
          base_valid = false;
          in.at = payload.size();
          break;
        }
        if (c.delta && !base_valid) in.fail("a delta keyframe whose base was not read");
        if (c.delta && base.size() + raw > detail::kMaxDeltaWindowBytes)
          in.fail("a delta keyframe larger than a delta's window");
        std::string stored;
        std::string why = detail::zstd_decompress(payload.data() + in.at, payload.size() - in.at, raw,
                                                  c.delta ? base : std::string(), stored);
        if (!why.empty()) in.fail("keyframe: " + why);
        // The next delta's base is the form it was compressed in; the old one goes first, so
        // that no more than two keyframes' bytes are held at once.
        base = std::move(stored);
        base_valid = false;
        why = detail::from_planes(base, c.state);
        if (!why.empty()) in.fail("keyframe: " + why);
        base_valid = true;
        in.at = payload.size();
        break;
      }
      case detail::kEndChunk:
        c.kind = ReplayChunk::Kind::End;
        c.tick = in.u64();
        if (c.tick != ticks) in.fail("the end mark does not match the inputs");
        ended = true;
        break;
      case detail::kTextureChunk:
        in.fail("a texture chunk away from the header (the pictures stand right after it)");
      default:
        in.fail("unknown chunk type " + std::to_string(type));
    }
    if (in.at != payload.size()) in.fail("bytes left over in the chunk");
    ++chunks;
    return true;
  }
};

ReplayReader::ReplayReader(const std::string& path, std::shared_ptr<const std::string> memory)
    : impl_(std::make_unique<Impl>()) {
  impl_->source = path;
  impl_->memory = std::move(memory);
  if (!impl_->memory) {
    std::string error;
    impl_->fd = detail::open_regular_file(path, "a replay", impl_->size, error);
    if (impl_->fd < 0) throw ReplayError(error);
  }
  impl_->open();
}

ReplayReader::ReplayReader(const Replay& replay) : ReplayReader(replay.source, replay.memory) {}
ReplayReader::~ReplayReader() = default;
ReplayReader::ReplayReader(ReplayReader&&) noexcept = default;
ReplayReader& ReplayReader::operator=(ReplayReader&&) noexcept = default;

void ReplayReader::skip(std::uint64_t inputs_from, std::uint64_t states_from) {
  impl_->inputs_from = inputs_from;
  impl_->states_from = states_from;
}

bool ReplayReader::next(ReplayChunk& chunk) {
  return impl_->next(chunk);
}

std::uint32_t ReplayReader::version() const {
  return impl_->version;
}

const std::string& ReplayReader::build() const {
  return impl_->build;
}

const std::string& ReplayReader::config_text() const {
  return impl_->config_text;
}

const std::map<std::string, std::string>& ReplayReader::textures() const {
  return impl_->textures;
}

std::uint64_t ReplayReader::file_bytes() const {
  return impl_->length();
}

int ReplayReader::chunks() const {
  return impl_->chunks;
}

const std::string& ReplayReader::source() const {
  return impl_->source;
}

namespace {

Replay scan(ReplayReader reader, Replay r) {
  constexpr auto kNever = std::numeric_limits<std::uint64_t>::max();
  reader.skip(kNever, kNever);
  r.version = reader.version();
  r.build = reader.build();
  r.config_text = reader.config_text();
  r.textures = reader.textures();
  r.bytes = reader.file_bytes();
  ReplayChunk c;
  while (reader.next(c)) {
    switch (c.kind) {
      case ReplayChunk::Kind::Inputs:
        r.ticks = c.tick + c.count;
        r.input_bytes += c.stored_bytes;
        break;
      case ReplayChunk::Kind::Hash:
        r.hashes.emplace(c.tick, c.hash);
        break;
      case ReplayChunk::Kind::Keyframe:
        r.keyframes.emplace(c.tick, KeyframeEntry{c.offset, c.stored_bytes, c.delta});
        r.keyframe_bytes += c.stored_bytes;
        break;
      case ReplayChunk::Kind::End:
        r.finished = true;
        break;
    }
  }
  r.chunks = reader.chunks();
  return r;
}

}  // namespace

ReplayContents read_contents(const Replay& replay) {
  ReplayContents out;
  ReplayReader reader(replay);
  ReplayChunk c;
  while (reader.next(c)) {
    if (c.kind == ReplayChunk::Kind::Inputs) {
      for (Inputs& in : c.inputs) out.inputs.push_back(std::move(in));
    } else if (c.kind == ReplayChunk::Kind::Keyframe) {
      out.keyframes.emplace(c.tick, std::move(c.state));
    }
  }
  return out;
}

Replay read_replay(const std::string& path) {
  Replay r;
  r.source = path;
  ReplayReader reader(path, nullptr);
  return scan(std::move(reader), std::move(r));
}

Replay parse_replay(std::string bytes, const std::string& source) {
  Replay r;
  r.source = source;
  r.memory = std::make_shared<const std::string>(std::move(bytes));
  ReplayReader reader(source, r.memory);
  return scan(std::move(reader), std::move(r));
}

}  // namespace kenka
