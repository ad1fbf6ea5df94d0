// A replay played again: its match rebuilt from the config and stepped with the recorded inputs,
// to verify its hashes and keyframes or to reach a tick.
#include "kenka/replay.hpp"
#include "kenka/state_check.hpp"

namespace kenka {

namespace {

Match match_of(const Replay& r, const AeroTable& aero) {
  std::string arena_ref;
  MatchConfig c = config_from_text(r.config_text, "replay config", arena_ref);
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

}  // namespace

VerifyResult verify_replay(const Replay& r, const AeroTable& aero) {
  VerifyResult out;
  if (r.build != build_id()) {
    out.note = "recorded by build " + r.build + ", replayed by build " + build_id();
  }
  Match m = match_of(r, aero);
  std::uint64_t last_hashed = 0;
  bool hashed_any = false;
  const auto gap = [&](std::uint64_t from, std::uint64_t to) {
    if (to - from > out.longest_unhashed_ticks) {
      out.longest_unhashed_ticks = to - from;
      out.longest_unhashed_from = from;
    }
  };
  auto check = [&](std::uint64_t tick) {
    if (const auto it = r.hashes.find(tick); it != r.hashes.end()) {
      ++out.hashes_checked;
      gap(hashed_any ? last_hashed : 0, tick);
      hashed_any = true;
      last_hashed = tick;
      if (state_hash(m.state) != it->second) {
        out.divergence = "state hash";
        return false;
      }
    }
    if (const auto it = r.keyframes.find(tick); it != r.keyframes.end()) {
      ++out.keyframes_checked;
      if (serialize_state(m.state) != it->second) {
        out.divergence = "keyframe";
        return false;
      }
    }
    return true;
  };
  const auto diverged = [&](std::uint64_t tick) {
    out.ok = false;
    out.first_divergent_tick = static_cast<std::int64_t>(tick);
    return out;
  };
  if (!check(0)) return diverged(0);
  for (const Inputs& in : r.inputs) {
    const StepReport report = step(m.model, m.state, in, m.workspace);
    if (!report.ok() && out.engine_errors++ == 0) out.first_engine_error = report.errors.front();
    ++out.ticks;
    if (!check(m.state.tick)) return diverged(m.state.tick);
  }
  if (!hashed_any) {
    out.longest_unhashed_ticks = out.ticks;
  } else {
    gap(last_hashed, out.ticks);
  }
  out.complete = hashed_any && out.longest_unhashed_ticks <= kMaxUnhashedTicks;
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
    const auto offset = r.keyframe_offsets.find(it->first);
    const std::string where = "keyframe for tick " + std::to_string(it->first) +
                              (offset == r.keyframe_offsets.end() ? "" : " at byte " + std::to_string(offset->second));
    State s = deserialize_state(it->second, where);
    if (s.tick != it->first) throw ReplayError(where + ": holds the state of tick " + std::to_string(s.tick));
    if (const std::string problem = state_problem(m.model, s); !problem.empty())
      throw ReplayError(where + ": " + problem);
    m.state = std::move(s);
  }
  while (m.state.tick < tick) step(m.model, m.state, r.inputs[m.state.tick], m.workspace);
  return m;
}

}  // namespace kenka
