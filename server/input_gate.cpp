#include "server/input_gate.hpp"

#include <algorithm>
#include <cmath>

#include "protocol/wire_auth.hpp"

namespace kenka::server {

InputGate::InputGate(int players, int tick_hz, double flood_factor)
    : slots_(static_cast<std::size_t>(std::max(players, 0))),
      rate_(flood_factor * tick_hz),
      burst_(flood_factor * tick_hz * 0.25) {}

void InputGate::bind(int player, const std::string& participant, const net::SessionKey& key) {
  Slot& s = slots_.at(player);
  s.participant = participant;
  s.key = key;
  s.serial = 0;
  s.bound = true;
  s.bucket = burst_;
}

void InputGate::unbind(int player) {
  Slot& s = slots_.at(player);
  s.bound = false;
  s.participant.clear();
}

bool InputGate::bound(int player) const {
  return player >= 0 && player < static_cast<int>(slots_.size()) && slots_[player].bound;
}

const std::string& InputGate::participant_of(int player) const {
  return slots_.at(player).participant;
}

std::uint64_t InputGate::newest_tick(int player) const {
  const std::int64_t n = slots_.at(player).newest;
  return n < 0 ? 0 : static_cast<std::uint64_t>(n);
}

Offer InputGate::offer(const kenka_net_PlayerInput& sample, const std::string& participant, std::uint64_t now_tick,
                       double now_s) {
  Offer out;
  const int player = sample.player;
  const auto refuse = [&out](std::uint64_t& counter, const char* why) {
    ++counter;
    if (!out.refused) out.refused = why;
  };
  if (player < 0 || player >= static_cast<int>(slots_.size()) || !slots_[player].bound) {
    refuse(counters_.unknown_player, "input for a player that has not joined");
    return out;
  }
  Slot& s = slots_[player];
  if (participant != s.participant) {
    refuse(counters_.wrong_participant, "input for a player it did not join as");
    return out;
  }
  if (!net::authentic(sample, s.key, scratch_)) {
    refuse(counters_.bad_mac, "input without a valid MAC");
    return out;
  }
  if (sample.serial <= s.serial) {
    refuse(counters_.replayed, "input with a serial already taken (a sample sent again)");
    return out;
  }
  s.serial = sample.serial;
  // Token bucket, per player: refills at `rate_` samples a second up to `burst_`.
  s.bucket = std::min(burst_, s.bucket + (now_s - s.bucket_s) * rate_);
  s.bucket_s = now_s;
  if (s.bucket < 1.0) {
    refuse(counters_.flood, "inputs faster than the flood limit");
    return out;
  }
  s.bucket -= 1.0;
  int taken = 0;
  for (std::uint32_t j = 0; j < sample.frames._length; ++j) {
    const kenka_net_InputFrame& f = sample.frames._buffer[j];
    const float values[] = {f.workspace_m[0], f.workspace_m[1], f.workspace_m[2],
                            f.reel_rate_m_s,  f.walk_m_s[0],    f.walk_m_s[1]};
    if (!std::all_of(std::begin(values), std::end(values), [](float v) { return std::isfinite(v); })) {
      refuse(counters_.not_finite, "input that is not finite");
      continue;
    }
    const double ws = std::max({std::abs(f.workspace_m[0]), std::abs(f.workspace_m[1]), std::abs(f.workspace_m[2])});
    if (ws > kWorkspaceHalf_m || std::abs(f.reel_rate_m_s) > 20.0f || std::hypot(f.walk_m_s[0], f.walk_m_s[1]) > 20.0) {
      refuse(counters_.out_of_range, "input out of range");
      continue;
    }
    if (f.tick + kStaleTicks < now_tick) {
      refuse(counters_.stale, "input for a tick long past");
      continue;
    }
    if (f.tick > now_tick + kFutureTicks) {
      refuse(counters_.future, "input for a tick far ahead");
      continue;
    }
    if (s.frames.count(f.tick)) continue;  // a repeat of a frame already taken
    PlayerInput in;
    in.workspace_m = Vec3(f.workspace_m[0], f.workspace_m[1], f.workspace_m[2]);
    in.reel_rate_m_s = f.reel_rate_m_s;
    in.walk_m_s = Vec2(f.walk_m_s[0], f.walk_m_s[1]);
    in.buttons = f.buttons;
    s.frames.emplace(f.tick, in);
    s.newest = std::max<std::int64_t>(s.newest, static_cast<std::int64_t>(f.tick));
    ++taken;
  }
  if (taken == 0 && sample.frames._length != 0) return out;
  ++counters_.accepted_samples;
  counters_.accepted_frames += static_cast<std::uint64_t>(taken);
  out.accepted = true;
  return out;
}

PlayerInput InputGate::input_for(int player, std::uint64_t tick, int& age) {
  Slot& s = slots_.at(player);
  auto it = s.frames.upper_bound(tick);
  if (it == s.frames.begin()) {
    age = -1;
    return PlayerInput{};
  }
  --it;
  age = static_cast<int>(std::min<std::uint64_t>(tick - it->first, 100000));
  return it->second;
}

void InputGate::forget_before(std::uint64_t tick) {
  for (Slot& s : slots_) {
    // Keep the newest frame at or before `tick` (it is the one that repeats).
    auto it = s.frames.upper_bound(tick);
    if (it == s.frames.begin()) continue;
    --it;
    s.frames.erase(s.frames.begin(), it);
  }
}

}  // namespace kenka::server
