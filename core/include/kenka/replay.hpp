// Replays (issue #4): a match's config, the inputs of every tick, a state hash every second and
// a keyframe (the whole State) every minute, in checksummed chunks. The format is in
// docs/replay-format.md. A writer appends a chunk at a time to <file>.part and renames it to
// <file> when the match ends, so a crash loses at most the chunk being written and what was
// written stays readable. A FIFO is written directly; a path that names anything else but a
// regular file is refused (kenka/output_file.hpp), and so is "-".
#pragma once

#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "kenka/match.hpp"

namespace kenka {

// Version 2 (issue #34) compresses inputs and keyframes with zstd, each keyframe after the first
// as a delta against the one before it; version 3 (issue #35) adds the sails' pictures after the
// header. Versions 1 (uncompressed) and 2 are still read.
constexpr std::uint32_t kReplayVersion = 3;

// A malformed, truncated or mismatched replay; the message names the file, the byte offset and
// the problem.
class ReplayError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The build that made this binary (git commit, and "+dirty" with uncommitted changes).
std::string build_id();

// The config as text, and back. `arena_ref` and the players' kites are names or paths; their
// files' FNV-1a hashes go with them so that a changed asset is noticed.
std::string config_to_text(const MatchConfig& config, const std::string& arena_ref);
MatchConfig config_from_text(const std::string& text, const std::string& source, std::string& arena_ref);

// The whole State, as bytes, and back (a keyframe).
std::string serialize_state(const State& state);
// Whether serialize_state(state) would be `bytes`, without making them (verify compares a
// keyframe of tens of MB so).
bool serializes_to(const State& state, const std::string& bytes);
State deserialize_state(const std::string& bytes, const std::string& source);

// How often the writer stores what. A keyframe every minute at most, and within a budget of
// bytes: the wind's grid, which changes throughout and compresses little, is 1.4 MB of each at
// the standard match's 64 x 32 x 64, and in a long fight the lines' wear records grow to tens
// of MB and change by millions of spots a minute. A keyframe due while the keyframes so far
// are over `keyframe_budget_bytes` for each interval gone by is left for the next one: an
// hour's replay stays within issue #34's 200 MB, and seek and render re-simulate from the
// keyframe before a tick, a minute away or more where the state changed much
// (bench/RESULTS.md, "Replays that scale").
struct ReplayCadence {
  int hash_every_ticks = 120;
  int keyframe_every_ticks = 7200;
  int ticks_per_chunk = 120;
  int full_keyframe_every = 30;                     // keyframes: the others are deltas against the one before
  std::uint64_t keyframe_budget_bytes = 2'500'000;  // for each keyframe interval (0: none)
};

// Writes as the match goes, its compression and disk writes on a thread of its own: a host
// records inside its tick loop, and a keyframe's zstd delta takes tens of milliseconds and an
// fsync may take longer, where a tick has 8.3. The file's bytes are the same as if written in
// line. `record` waits only where more than 256 MiB are still to be written (a disk that
// cannot keep up); a write that failed is thrown by the next `record` or by `finish`.
class ReplayWriter {
 public:
  ReplayWriter(const std::string& path, const MatchConfig& config, const std::string& arena_ref, const State& initial,
               const ReplayCadence& cadence = {});
  ReplayWriter(const std::string& path, const MatchConfig& config, const std::string& arena_ref, const State& initial,
               int hash_every_ticks, int keyframe_every_ticks, int ticks_per_chunk = 120);
  ~ReplayWriter();
  ReplayWriter(const ReplayWriter&) = delete;
  ReplayWriter& operator=(const ReplayWriter&) = delete;
  // After each step: the inputs it used and the state it made.
  void record(const Inputs& inputs, const State& after);
  // Writes what is buffered and renames the file into place. Throws ReplayError.
  void finish();
  const std::string& path() const { return path_; }

 private:
  struct Job {
    std::uint32_t type = 0;
    std::string bytes;  // the payload, or what the worker compresses into one
    enum class Form { Plain, Inputs, Keyframe } form = Form::Plain;
    std::shared_ptr<const State> state;  // a keyframe's, copied: the worker serializes it
    std::size_t queued_bytes = 0;
  };
  void flush_inputs();
  void post(Job job);
  static Job keyframe_job(const State& state);
  void work();                                                       // the worker thread
  void write_chunk(std::uint32_t type, const std::string& payload);  // on the worker
  std::string compressed(Job& job, bool& skipped);                   // on the worker
  void stop_worker();
  std::string path_, part_;
  std::FILE* file_ = nullptr;
  bool direct_ = false;  // a FIFO or standard output: written as it goes, no .part to rename
  ReplayCadence cadence_;
  std::uint64_t first_buffered_tick_ = 0;
  std::vector<Inputs> buffered_;
  int players_ = 0;
  // The worker's: the base of the next delta, and how many keyframes it has written.
  std::string last_keyframe_;
  int keyframes_ = 0;
  std::uint64_t keyframe_bytes_ = 0;
  std::mutex mutex_;
  std::condition_variable work_ready_, space_free_;
  std::deque<Job> jobs_;
  std::size_t queued_bytes_ = 0;
  bool closing_ = false;
  std::string error_;  // the worker's first failure
  std::thread worker_;
};

// Where a keyframe is in the file: a replay is read a chunk at a time, and a keyframe's state
// is decoded only where it is wanted.
struct KeyframeEntry {
  std::uint64_t offset = 0;  // of its chunk
  std::uint64_t stored_bytes = 0;
  bool delta = false;  // stored against the keyframe before it (version 2)
};

// What a replay holds, from one pass over it that checks every chunk but keeps none of the
// inputs or keyframes: they are read again, a chunk at a time, by verify_replay, seek_replay
// and ReplayPlayer. Its memory is a few bytes a second of the match.
struct Replay {
  std::uint32_t version = 0;
  std::string build;
  std::string config_text;
  std::map<std::string, std::string> textures;       // kite name -> its sail's picture (PNG bytes)
  std::uint64_t ticks = 0;                           // of inputs: the match's length
  std::map<std::uint64_t, std::uint64_t> hashes;     // tick -> state hash after reaching that tick
  std::map<std::uint64_t, KeyframeEntry> keyframes;  // tick -> where its chunk is
  int players = 0;                                   // in the inputs (0: no inputs yet)
  std::uint64_t bytes = 0;
  std::uint64_t input_bytes = 0, keyframe_bytes = 0;  // of the chunks of each kind, as stored
  int chunks = 0;
  bool finished = false;  // the end mark is there (a crash leaves an unfinished, readable file)
  // Where the bytes are, to be read again: a file's path, or the bytes themselves.
  std::string source;
  std::shared_ptr<const std::string> memory;
};

// Reads and checks every chunk. Throws ReplayError naming the offset of a bad or cut chunk.
Replay read_replay(const std::string& path);
// The same, from the file's bytes; `source` names it in messages.
Replay parse_replay(std::string bytes, const std::string& source);

// One chunk of a replay, decoded.
struct ReplayChunk {
  enum class Kind { Inputs, Hash, Keyframe, End };
  Kind kind = Kind::End;
  std::uint64_t offset = 0;    // of the chunk in the file
  std::uint64_t tick = 0;      // inputs: the first's; hash, keyframe: theirs; end: the inputs' count
  std::uint64_t count = 0;     // inputs: how many ticks
  std::vector<Inputs> inputs;  // inputs: one for each tick from `tick` (empty where skipped)
  std::uint64_t hash = 0;      // hash
  std::string state;           // keyframe: the serialized State (empty where skipped)
  bool delta = false;          // keyframe: stored against the keyframe before it
  std::uint64_t stored_bytes = 0;
};

// A replay read a chunk at a time and checked as it goes (docs/replay-format.md, "What a
// reader refuses"). It holds one chunk and, for version 2, the last keyframe it decoded (the
// next delta's base), whatever the file's length.
class ReplayReader {
 public:
  explicit ReplayReader(const Replay& replay);  // the file or bytes that `replay` was read from
  ReplayReader(const std::string& path, std::shared_ptr<const std::string> memory);
  ~ReplayReader();
  ReplayReader(ReplayReader&&) noexcept;
  ReplayReader& operator=(ReplayReader&&) noexcept;
  // Inputs of ticks before `inputs_from` are checked but not decoded, and keyframes before
  // `states_from` not decompressed (the chain of deltas to a keyframe wanted starts at a full
  // one: Replay::keyframes says where).
  void skip(std::uint64_t inputs_from, std::uint64_t states_from);
  // The next chunk after the header; false after the last. Throws ReplayError naming the byte.
  bool next(ReplayChunk& chunk);
  // The header's, read when the reader is made.
  std::uint32_t version() const;
  const std::string& build() const;
  const std::string& config_text() const;
  // The sails' pictures (version 3), read with the header: kite name -> PNG bytes.
  const std::map<std::string, std::string>& textures() const;
  const std::string& source() const;
  std::uint64_t file_bytes() const;
  int chunks() const;  // read so far, the header's included

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Every input and keyframe of a replay, decoded into memory: for tests and tools on short
// replays (an hour of 8 players' inputs is about 250 MB so), not for verify, seek or render.
struct ReplayContents {
  std::vector<Inputs> inputs;                      // inputs[t]: the inputs of the step from tick t
  std::map<std::uint64_t, std::string> keyframes;  // tick -> serialized State
};
ReplayContents read_contents(const Replay& replay);

// A stretch longer than this with no stored state hash leaves a replay unverified: the writer
// stores one every second (120 ticks), so only a damaged or doctored file has such a gap.
constexpr std::uint64_t kMaxUnhashedTicks = 1200;

struct VerifyResult {
  bool ok = true;  // no stored hash or keyframe differs from the re-simulated match
  // ok, and hashed throughout: a hash at most kMaxUnhashedTicks from the start, from the end
  // and from each other. A replay that is ok but not complete played the same where it could
  // be checked, and says nothing of the rest.
  bool complete = false;
  std::uint64_t ticks = 0, hashes_checked = 0, keyframes_checked = 0;
  std::int64_t first_divergent_tick = -1;
  std::string divergence;                                               // what differed there: "state hash", "keyframe"
  std::uint64_t longest_unhashed_from = 0, longest_unhashed_ticks = 0;  // the widest gap between hashes
  std::string note;                                                     // e.g. a different build
  int engine_errors = 0;  // ticks whose step reported an error (a state that is not finite)
  std::string first_engine_error;
};
// Re-simulates the match from its config and inputs and compares every stored hash and every
// keyframe (the whole state, byte for byte), reading the file a chunk at a time. `progress`, if
// given, is told the tick reached every simulated second.
VerifyResult verify_replay(const Replay& replay, const AeroTable& aero,
                           const std::function<void(std::uint64_t tick, std::uint64_t ticks)>& progress = {});

// The match at `tick`: from the nearest keyframe at or before it, stepped on with the inputs.
// A keyframe whose state is for another tick, or is not one the match could have reached
// (kenka/state_check.hpp), is refused with a ReplayError naming its offset.
Match seek_replay(const Replay& replay, const AeroTable& aero, std::uint64_t tick);

// A replay played from a tick on, one recorded tick at a time, its inputs read from the file as
// they are wanted (render).
class ReplayPlayer {
 public:
  ReplayPlayer(const Replay& replay, const AeroTable& aero, std::uint64_t tick);
  Match& match() { return match_; }
  // The next tick, with its recorded inputs; false at the replay's end.
  bool step();
  // What the last step reported: its events (the replay keeps none; they are the step's).
  const StepReport& report() const { return report_; }

 private:
  bool next_inputs();
  ReplayReader reader_;
  Match match_;
  std::vector<Inputs> inputs_;
  std::size_t next_ = 0;
  std::uint64_t max_ticks_ = 0;
  StepReport report_;
};

}  // namespace kenka
