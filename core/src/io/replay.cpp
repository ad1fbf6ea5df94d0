// The replay file written: its chunks, one at a time as the match goes (docs/replay-format.md).
// Reading it back is io/replay_reader.cpp's, the State in a keyframe io/state_codec.cpp's, the
// config in the header io/match_config_text.cpp's; playing it again match/replay_play.cpp's.
#include "kenka/replay.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <utility>

#include "io/binary_codec.hpp"
#include "io/keyframe_planes.hpp"
#include "io/replay_chunks.hpp"
#include "io/zstd_frame.hpp"
#include "kenka/output_file.hpp"

#ifndef KENKA_BUILD_ID
#define KENKA_BUILD_ID "unknown"
#endif

namespace kenka {

using detail::BinaryIn;
using detail::BinaryOut;

std::uint32_t detail::crc32(const char* data, std::size_t n, std::uint32_t crc) {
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

std::string build_id() {
  return KENKA_BUILD_ID;
}

ReplayWriter::ReplayWriter(const std::string& path, const MatchConfig& config, const std::string& arena_ref,
                           const State& initial, int hash_every, int keyframe_every, int ticks_per_chunk)
    : ReplayWriter(path, config, arena_ref, initial, ReplayCadence{hash_every, keyframe_every, ticks_per_chunk}) {}

ReplayWriter::ReplayWriter(const std::string& path, const MatchConfig& config, const std::string& arena_ref,
                           const State& initial, const ReplayCadence& cadence)
    : path_(path),
      part_(path + ".part"),
      cadence_(cadence),
      first_buffered_tick_(initial.tick),
      players_(static_cast<int>(config.players.size())) {
  cadence_.hash_every_ticks = std::max(1, cadence_.hash_every_ticks);
  cadence_.keyframe_every_ticks = std::max(1, cadence_.keyframe_every_ticks);
  cadence_.ticks_per_chunk = std::clamp(cadence_.ticks_per_chunk, 1, static_cast<int>(detail::kMaxTicksPerChunk));
  cadence_.full_keyframe_every = std::max(1, cadence_.full_keyframe_every);
  // The text first: a config that cannot be written (an asset given by path) leaves no file.
  const std::string config_text = config_to_text(config, arena_ref);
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
  if (std::fwrite(detail::kReplayMagic, 1, sizeof detail::kReplayMagic, file_) != sizeof detail::kReplayMagic)
    throw ReplayError(part_ + ": write failed");
  BinaryOut h;
  h.u32(kReplayVersion);
  h.str(build_id());
  h.str(config_text);
  write_chunk(detail::kHeaderChunk, h.b);  // here, so that a disk that refuses it is said at once
  // The sails' pictures, each once, right after the header (version 3): a replay is the whole
  // match, wherever it is copied.
  for (const auto& [kite, png] : textures_of(config)) {
    BinaryOut t;
    t.str(kite);
    t.str(png);
    write_chunk(detail::kTextureChunk, t.b);
  }
  worker_ = std::thread([this] { work(); });
  try {
    post(keyframe_job(initial));
    BinaryOut hs;
    hs.u64(initial.tick);
    hs.u64(state_hash(initial));
    post({detail::kHashChunk, hs.b, Job::Form::Plain, nullptr, 0});
  } catch (...) {
    // No destructor runs for a constructor that throws: the worker is stopped here.
    stop_worker();
    std::fclose(file_);
    file_ = nullptr;
    throw;
  }
}

ReplayWriter::~ReplayWriter() {
  // Unfinished: what was recorded is written, and the .part file stays, readable to its end.
  stop_worker();
  if (file_) std::fclose(file_);
}

void ReplayWriter::stop_worker() {
  if (!worker_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  work_ready_.notify_one();
  worker_.join();
}

void ReplayWriter::write_chunk(std::uint32_t type, const std::string& payload) {
  BinaryOut o;
  o.u32(type);
  o.u32(static_cast<std::uint32_t>(payload.size()));
  o.b += payload;
  o.u32(detail::crc32(o.b.data(), o.b.size()));
  if (std::fwrite(o.b.data(), 1, o.b.size(), file_) != o.b.size() || std::fflush(file_) != 0) {
    throw ReplayError(part_ + ": write failed (" + std::strerror(errno) + ")");
  }
  if (!direct_) ::fsync(::fileno(file_));  // on the disk before the next chunk: a crash loses at most that one
}

std::string ReplayWriter::compressed(Job& job, bool& skipped) {
  switch (job.form) {
    case Job::Form::Plain:
      return std::move(job.bytes);
    case Job::Form::Inputs: {
      // The chunk's 16 bytes of tick, count and players, then its entries as one frame.
      std::string p = job.bytes.substr(0, 16);
      p += detail::zstd_compress(job.bytes.substr(16), {}, detail::kReplayZstdLevel);
      return p;
    }
    case Job::Form::Keyframe: {
      const std::uint64_t tick = job.state->tick;
      // Within the budget, or left for the next one: where the state changes much (the lines'
      // wear, in a long fight), keyframes come further apart rather than the file growing
      // past its size.
      const std::uint64_t due = tick / static_cast<std::uint64_t>(cadence_.keyframe_every_ticks);
      if (cadence_.keyframe_budget_bytes != 0 && keyframe_bytes_ > due * cadence_.keyframe_budget_bytes) {
        skipped = true;
        return {};
      }
      std::string raw = detail::to_planes(serialize_state(*job.state));
      job.state.reset();
      // A delta against the keyframe before, but whole every so often (the chain that seek
      // decodes to reach a keyframe starts there) and where the two would be more than a
      // delta's window.
      const bool full = keyframes_ % cadence_.full_keyframe_every == 0 || last_keyframe_.empty() ||
                        last_keyframe_.size() + raw.size() > detail::kMaxDeltaWindowBytes;
      BinaryOut o;
      o.u64(tick);
      o.u8(full ? detail::kFullKeyframe : detail::kDeltaKeyframe);
      o.u64(raw.size());
      o.b += detail::zstd_compress(raw, full ? std::string() : last_keyframe_, detail::kReplayZstdLevel);
      last_keyframe_ = std::move(raw);
      ++keyframes_;
      keyframe_bytes_ += 12 + o.b.size();
      return o.b;
    }
  }
  return {};
}

void ReplayWriter::work() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_ready_.wait(lock, [&] { return !jobs_.empty() || closing_; });
      if (jobs_.empty()) return;  // closing, and all written
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    const std::size_t size = job.queued_bytes;
    std::string failure;
    try {
      bool skipped = false;
      if (error_.empty()) {
        const std::string payload = compressed(job, skipped);
        if (!skipped) write_chunk(job.type, payload);
      }
    } catch (const std::exception& e) {
      failure = e.what();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queued_bytes_ -= size;
      if (!failure.empty() && error_.empty()) error_ = failure;
    }
    space_free_.notify_all();
  }
}

ReplayWriter::Job ReplayWriter::keyframe_job(const State& state) {
  Job job{detail::kKeyframeChunk, {}, Job::Form::Keyframe, std::make_shared<const State>(state), 0};
  // What it will take to write, counted as such against the queue's bound: its wear records
  // (20 bytes a spot) and its wind (4 arrays of floats) most of all.
  std::size_t bytes = 4 * 4 * state.wind.u.size();
  for (const FlierState& f : state.fliers) bytes += 20 * f.wear.size() + 48 * f.line.x.size();
  job.queued_bytes = std::max<std::size_t>(bytes, 1);
  return job;
}

void ReplayWriter::post(Job job) {
  constexpr std::size_t kMaxQueuedBytes = std::size_t{256} << 20;
  std::unique_lock<std::mutex> lock(mutex_);
  if (!error_.empty()) throw ReplayError(error_);
  space_free_.wait(lock, [&] { return queued_bytes_ < kMaxQueuedBytes || !error_.empty(); });
  if (!error_.empty()) throw ReplayError(error_);
  if (job.queued_bytes == 0) job.queued_bytes = job.bytes.size();
  queued_bytes_ += job.queued_bytes;
  jobs_.push_back(std::move(job));
  lock.unlock();
  work_ready_.notify_one();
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
  post({detail::kInputsChunk, std::move(o.b), Job::Form::Inputs, nullptr, 0});
  first_buffered_tick_ += buffered_.size();
  buffered_.clear();
}

void ReplayWriter::record(const Inputs& inputs, const State& after) {
  buffered_.push_back(inputs);
  if (static_cast<int>(buffered_.size()) >= cadence_.ticks_per_chunk) flush_inputs();
  const std::uint64_t t = after.tick;
  const bool hash = t % static_cast<std::uint64_t>(cadence_.hash_every_ticks) == 0;
  const bool key = t % static_cast<std::uint64_t>(cadence_.keyframe_every_ticks) == 0;
  if (hash || key) flush_inputs();
  if (hash) {
    BinaryOut o;
    o.u64(t);
    o.u64(state_hash(after));
    post({detail::kHashChunk, std::move(o.b), Job::Form::Plain, nullptr, 0});
  }
  // The state is copied now, on the caller's thread; its bytes and their compression are the
  // worker's (serializing a 40 MB state of an hour's wear took 100 ms, 12 of a host's ticks).
  if (key) post(keyframe_job(after));
}

void ReplayWriter::finish() {
  if (!file_) return;
  flush_inputs();
  BinaryOut o;
  o.u64(first_buffered_tick_);
  post({detail::kEndChunk, std::move(o.b), Job::Form::Plain, nullptr, 0});
  stop_worker();
  if (!error_.empty()) {
    std::fclose(file_);
    file_ = nullptr;
    throw ReplayError(error_);
  }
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

}  // namespace kenka
