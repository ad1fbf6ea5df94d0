// A replay played again: its match rebuilt from the config and stepped with the recorded inputs,
// to verify its hashes or to reach a tick.
#include "kenka/replay.hpp"

namespace kenka {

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
