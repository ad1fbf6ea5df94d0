// A replay played again: its match rebuilt from the config and stepped with the recorded inputs,
// read from the file a chunk at a time, to verify its hashes and keyframes or to reach a tick.
#include <cmath>
#include <limits>

#include "kenka/replay.hpp"
#include "kenka/state_check.hpp"

namespace kenka {

namespace {

Match match_of(const Replay& r, const AeroTable& aero) {
  std::string arena_ref;
  MatchConfig c = config_from_text(r.config_text, "replay config", arena_ref);
  // The pictures the replay holds, each the one its config records (only a renderer needs them;
  // a replay that lacks one is a broken file all the same).
  if (const std::string why = attach_textures(c, r.textures, true); !why.empty())
    throw ReplayError(r.source + ": " + why);
  Match m;
  try {
    m = make_match(c, aero);
  } catch (const std::invalid_argument& e) {
    throw ReplayError(std::string("replay config: ") + e.what());
  }
  if (r.players != 0 && r.players != static_cast<int>(m.state.players.size())) {
    throw ReplayError("replay config: " + std::to_string(m.state.players.size()) + " players, but inputs for " +
                      std::to_string(r.players));
  }
  return m;
}

// The most ticks the match can have: its rules end it on their clock (the step of the tick
// that reaches match_s is its last). Inputs beyond are not of this match, and a compressed
// file could otherwise claim days of them in a few kilobytes.
std::uint64_t max_ticks_of(const Match& m) {
  if (!m.model.rules.enabled) return std::numeric_limits<std::uint64_t>::max();
  return static_cast<std::uint64_t>(std::ceil(m.model.rules.match_s / m.model.dt_s)) + 1;
}

void check_length(const ReplayReader& reader, const ReplayChunk& c, std::uint64_t max_ticks) {
  if (c.tick + c.count > max_ticks) {
    throw ReplayError(reader.source() + ": byte " + std::to_string(c.offset) + ": inputs to tick " +
                      std::to_string(c.tick + c.count) + ", past the match's end (its rules end it by tick " +
                      std::to_string(max_ticks) + ")");
  }
}

}  // namespace

VerifyResult verify_replay(const Replay& r, const AeroTable& aero,
                           const std::function<void(std::uint64_t, std::uint64_t)>& progress) {
  VerifyResult out;
  if (r.build != build_id()) {
    out.note = "recorded by build " + r.build + ", replayed by build " + build_id();
  }
  Match m = match_of(r, aero);
  const std::uint64_t max_ticks = max_ticks_of(m);
  std::uint64_t last_hashed = 0;
  bool hashed_any = false;
  const auto gap = [&](std::uint64_t from, std::uint64_t to) {
    if (to - from > out.longest_unhashed_ticks) {
      out.longest_unhashed_ticks = to - from;
      out.longest_unhashed_from = from;
    }
  };
  const auto diverged = [&](const char* what) {
    out.ok = false;
    out.first_divergent_tick = static_cast<std::int64_t>(m.state.tick);
    out.divergence = what;
    return out;
  };
  // The reader holds each hash and keyframe to the place the writer puts it, right after the
  // inputs that reach its tick: the match stepped through those is at that tick.
  ReplayReader reader(r);
  ReplayChunk c;
  while (reader.next(c)) {
    switch (c.kind) {
      case ReplayChunk::Kind::Inputs:
        check_length(reader, c, max_ticks);
        for (const Inputs& in : c.inputs) {
          const StepReport report = step(m.model, m.state, in, m.workspace);
          if (!report.ok() && out.engine_errors++ == 0) out.first_engine_error = report.errors.front();
          ++out.ticks;
          if (progress && m.state.tick % 120 == 0) progress(m.state.tick, r.ticks);
        }
        break;
      case ReplayChunk::Kind::Hash:
        ++out.hashes_checked;
        gap(hashed_any ? last_hashed : 0, c.tick);
        hashed_any = true;
        last_hashed = c.tick;
        if (state_hash(m.state) != c.hash) return diverged("state hash");
        break;
      case ReplayChunk::Kind::Keyframe:
        ++out.keyframes_checked;
        if (!serializes_to(m.state, c.state)) return diverged("keyframe");
        break;
      case ReplayChunk::Kind::End:
        break;
    }
  }
  if (!hashed_any) {
    out.longest_unhashed_ticks = out.ticks;
  } else {
    gap(last_hashed, out.ticks);
  }
  out.complete = hashed_any && out.longest_unhashed_ticks <= kMaxUnhashedTicks;
  return out;
}

ReplayPlayer::ReplayPlayer(const Replay& r, const AeroTable& aero, std::uint64_t tick)
    : reader_(r), match_(match_of(r, aero)), max_ticks_(max_ticks_of(match_)) {
  if (tick > r.ticks) {
    throw ReplayError("tick " + std::to_string(tick) + " is past the replay's end (" + std::to_string(r.ticks) + ")");
  }
  // The keyframe at or before `tick`, and the whole one its chain of deltas starts from.
  auto key = r.keyframes.upper_bound(tick);
  const bool from_keyframe = key != r.keyframes.begin();
  std::uint64_t start = 0, chain = 0;
  if (from_keyframe) {
    --key;
    start = key->first;
    auto whole = key;
    while (whole->second.delta && whole != r.keyframes.begin()) --whole;
    chain = whole->first;
  }
  reader_.skip(start, chain);
  ReplayChunk c;
  if (from_keyframe) {
    const std::string where =
        "keyframe for tick " + std::to_string(start) + " at byte " + std::to_string(key->second.offset);
    for (;;) {
      if (!reader_.next(c)) throw ReplayError(r.source + ": the " + where + " is gone (the file changed)");
      if (c.kind == ReplayChunk::Kind::Inputs) check_length(reader_, c, max_ticks_);
      if (c.kind == ReplayChunk::Kind::Keyframe && c.tick == start) break;
    }
    reader_.skip(start, std::numeric_limits<std::uint64_t>::max());  // no more keyframes wanted
    State s = deserialize_state(c.state, where);
    if (s.tick != start) throw ReplayError(where + ": holds the state of tick " + std::to_string(s.tick));
    if (const std::string problem = state_problem(match_.model, s); !problem.empty())
      throw ReplayError(where + ": " + problem);
    match_.state = std::move(s);
  }
  while (match_.state.tick < tick) {
    if (!step()) throw ReplayError(r.source + ": the inputs end before tick " + std::to_string(tick));
  }
}

bool ReplayPlayer::next_inputs() {
  ReplayChunk c;
  while (reader_.next(c)) {
    if (c.kind != ReplayChunk::Kind::Inputs || c.tick + c.count <= match_.state.tick) continue;
    check_length(reader_, c, max_ticks_);
    // The reader keeps inputs in order from tick 0, and the match reached this chunk's stretch
    // from a keyframe inside or before it.
    inputs_ = std::move(c.inputs);
    next_ = static_cast<std::size_t>(match_.state.tick - c.tick);
    return next_ < inputs_.size();
  }
  return false;
}

bool ReplayPlayer::step() {
  if (next_ >= inputs_.size() && !next_inputs()) return false;
  report_ = kenka::step(match_.model, match_.state, inputs_[next_++], match_.workspace);
  return true;
}

Match seek_replay(const Replay& r, const AeroTable& aero, std::uint64_t tick) {
  ReplayPlayer player(r, aero, tick);
  return std::move(player.match());
}

}  // namespace kenka
