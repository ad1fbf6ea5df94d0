// Replays (issue #4): a match's config, the inputs of every tick, a state hash every second and
// a keyframe (the whole State) every ten seconds, in checksummed chunks. The format is in
// docs/replay-format.md. A writer appends a chunk at a time to <file>.part and renames it to
// <file> when the match ends, so a crash loses at most the chunk being written and what was
// written stays readable. A FIFO is written directly; a path that names anything else but a
// regular file is refused (kenka/output_file.hpp), and so is "-".
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "kenka/match.hpp"

namespace kenka {

constexpr std::uint32_t kReplayVersion = 1;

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
State deserialize_state(const std::string& bytes, const std::string& source);

class ReplayWriter {
 public:
  ReplayWriter(const std::string& path, const MatchConfig& config, const std::string& arena_ref, const State& initial,
               int hash_every_ticks = 120, int keyframe_every_ticks = 1200, int ticks_per_chunk = 120);
  ~ReplayWriter();
  ReplayWriter(const ReplayWriter&) = delete;
  ReplayWriter& operator=(const ReplayWriter&) = delete;
  // After each step: the inputs it used and the state it made.
  void record(const Inputs& inputs, const State& after);
  // Writes what is buffered and renames the file into place. Throws ReplayError.
  void finish();
  const std::string& path() const { return path_; }

 private:
  void chunk(std::uint32_t type, const std::string& payload);
  void flush_inputs();
  std::string path_, part_;
  std::FILE* file_ = nullptr;
  bool direct_ = false;  // a FIFO or standard output: written as it goes, no .part to rename
  int hash_every_, keyframe_every_, ticks_per_chunk_;
  std::uint64_t first_buffered_tick_ = 0;
  std::vector<Inputs> buffered_;
  int players_ = 0;
};

struct Replay {
  std::uint32_t version = 0;
  std::string build;
  std::string config_text;
  std::vector<Inputs> inputs;                               // inputs[t]: the inputs of the step from tick t
  std::map<std::uint64_t, std::uint64_t> hashes;            // tick -> state hash after reaching that tick
  std::map<std::uint64_t, std::string> keyframes;           // tick -> serialized State
  std::map<std::uint64_t, std::uint64_t> keyframe_offsets;  // tick -> the file offset of its chunk, for messages
  int players = 0;                                          // in the inputs (0: no inputs yet)
  std::uint64_t bytes = 0;
  int chunks = 0;
  bool finished = false;  // the end mark is there (a crash leaves an unfinished, readable file)
};

// Reads and checks every chunk. Throws ReplayError naming the offset of a bad or cut chunk.
Replay read_replay(const std::string& path);
// The same, from the file's bytes; `source` names it in messages.
Replay parse_replay(const std::string& bytes, const std::string& source);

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
// keyframe (the whole state, byte for byte).
VerifyResult verify_replay(const Replay& replay, const AeroTable& aero);

// The match at `tick`: from the nearest keyframe at or before it, stepped on with the inputs.
// A keyframe whose state is for another tick, or is not one the match could have reached
// (kenka/state_check.hpp), is refused with a ReplayError naming its offset.
Match seek_replay(const Replay& replay, const AeroTable& aero, std::uint64_t tick);

}  // namespace kenka
