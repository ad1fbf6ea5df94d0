// The host's input gate (issues #5 and #33, docs/protocol.md "Trust"): only the participant that
// joined as a player, with a MAC under its session key and a serial above the last, speaks for
// it; NaN, out-of-range, stale, future and flooding inputs are counted and never applied; a
// missed tick repeats the last input. The MACs are real (libsodium's keyed BLAKE2b), made the
// way the client makes them (wire_auth.hpp).
#include "server/input_gate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "protocol/dds_util.hpp"
#include "protocol/wire_auth.hpp"

namespace kenka::server {
namespace {

kenka_net_InputFrame frame(std::uint64_t tick, float reel = 1.0f) {
  kenka_net_InputFrame f{};
  f.tick = tick;
  f.reel_rate_m_s = reel;
  f.workspace_m[0] = 0.1f;
  return f;
}

// A client's sample: its frames, a serial, MACed under `key`.
struct Sample {
  std::vector<kenka_net_InputFrame> frames;
  kenka_net_PlayerInput s{};
  Sample(int player, std::uint64_t serial, std::vector<kenka_net_InputFrame> f, const net::SessionKey& key)
      : frames(std::move(f)) {
    net::put(s.match_id, "m");
    s.player = static_cast<std::int16_t>(player);
    s.serial = serial;
    s.frames._buffer = frames.data();
    s.frames._length = s.frames._maximum = static_cast<std::uint32_t>(frames.size());
    net::Bytes scratch;
    net::seal(s, key, scratch);
  }
  Sample(const Sample&) = delete;
};

net::SessionKey key(std::uint8_t fill) {
  net::SessionKey k;
  k.fill(fill);
  return k;
}

TEST(InputGate, OnlyTheBoundParticipantWithAValidMacSpeaksForAPlayer) {
  InputGate g(2, 120);
  const net::SessionKey alice = key(1), guess = key(2);
  g.bind(0, "alice", alice);
  EXPECT_FALSE(g.offer(Sample(1, 1, {frame(10)}, alice).s, "alice", 10, 0.0));    // a player nobody joined as
  EXPECT_FALSE(g.offer(Sample(0, 1, {frame(10)}, alice).s, "mallory", 10, 0.0));  // the right MAC, from elsewhere
  EXPECT_FALSE(g.offer(Sample(0, 1, {frame(10)}, guess).s, "alice", 10, 0.0));    // a guessed key
  Sample tampered(0, 1, {frame(10)}, alice);
  tampered.frames[0].reel_rate_m_s = 5.0f;  // changed after it was MACed
  EXPECT_STREQ(g.offer(tampered.s, "alice", 10, 0.0).refused, "input without a valid MAC");
  EXPECT_STREQ(g.offer(Sample(0, 1, {frame(10)}, alice).s, "mallory", 10, 0.0).refused,
               "input for a player it did not join as");
  EXPECT_EQ(g.counters().unknown_player, 1u);
  EXPECT_EQ(g.counters().wrong_participant, 2u);
  EXPECT_EQ(g.counters().bad_mac, 2u);
  int age = 0;
  EXPECT_EQ(g.input_for(0, 10, age).reel_rate_m_s, 0.0);
  EXPECT_EQ(age, -1);
  EXPECT_TRUE(g.offer(Sample(0, 1, {frame(10)}, alice).s, "alice", 10, 0.0));
  EXPECT_FLOAT_EQ(static_cast<float>(g.input_for(0, 10, age).reel_rate_m_s), 1.0f);
  EXPECT_EQ(age, 0);
}

TEST(InputGate, ASampleSentAgainIsRefused) {
  // A valid sample recorded off the wire and sent again later (a replay attack) carries a
  // serial the gate has taken: refused, even with new ticks nobody could have MACed.
  InputGate g(1, 120);
  const net::SessionKey k = key(9);
  g.bind(0, "a", k);
  Sample first(0, 5, {frame(10, 1.0f)}, k);
  EXPECT_TRUE(g.offer(first.s, "a", 10, 0.0));
  EXPECT_TRUE(g.offer(Sample(0, 6, {frame(11, 2.0f)}, k).s, "a", 11, 0.01));
  EXPECT_FALSE(g.offer(first.s, "a", 12, 0.02));
  EXPECT_FALSE(g.offer(Sample(0, 6, {frame(12, 9.0f)}, k).s, "a", 12, 0.03));  // a serial reused
  EXPECT_EQ(g.counters().replayed, 2u);
  // A new session (a rejoin) starts its serials again.
  const net::SessionKey k2 = key(10);
  g.bind(0, "b", k2);
  EXPECT_TRUE(g.offer(Sample(0, 1, {frame(13, 3.0f)}, k2).s, "b", 13, 0.04));
  EXPECT_FALSE(g.offer(Sample(0, 2, {frame(14, 3.0f)}, k).s, "b", 14, 0.05));  // the old session's key
}

TEST(InputGate, BadFramesAreCountedAndNeverApplied) {
  InputGate g(1, 120);
  const net::SessionKey k = key(7);
  g.bind(0, "a", k);
  kenka_net_InputFrame nan = frame(5, std::nanf(""));
  kenka_net_InputFrame wide = frame(6);
  wide.workspace_m[2] = 0.3f;  // beyond the 0.25 m half-workspace
  kenka_net_InputFrame fast = frame(7, 50.0f);
  EXPECT_FALSE(g.offer(Sample(0, 1, {nan, wide, fast}, k).s, "a", 5, 0.0));
  EXPECT_FALSE(g.offer(Sample(0, 2, {frame(1)}, k).s, "a", 1000, 0.1));       // long past
  EXPECT_FALSE(g.offer(Sample(0, 3, {frame(100000)}, k).s, "a", 1000, 0.2));  // far ahead
  const GateCounters& c = g.counters();
  EXPECT_EQ(c.not_finite, 1u);
  EXPECT_EQ(c.out_of_range, 2u);
  EXPECT_EQ(c.stale, 1u);
  EXPECT_EQ(c.future, 1u);
  EXPECT_EQ(c.accepted_frames, 0u);
  int age = 0;
  g.input_for(0, 1000, age);
  EXPECT_EQ(age, -1);
}

TEST(InputGate, AMissedTickRepeatsTheLastInputAndRepeatsAreTakenOnce) {
  InputGate g(1, 120);
  const net::SessionKey k = key(7);
  g.bind(0, "a", k);
  // Each sample repeats the last few frames, newest first.
  EXPECT_TRUE(g.offer(Sample(0, 1, {frame(3, 3.0f), frame(2, 2.0f), frame(1, 1.0f)}, k).s, "a", 1, 0.0));
  EXPECT_FALSE(g.offer(Sample(0, 2, {frame(3, 3.0f), frame(2, 2.0f)}, k).s, "a", 2, 0.01));  // nothing new
  int age = 0;
  EXPECT_DOUBLE_EQ(g.input_for(0, 2, age).reel_rate_m_s, 2.0);
  EXPECT_DOUBLE_EQ(g.input_for(0, 5, age).reel_rate_m_s, 3.0);
  EXPECT_EQ(age, 2);
  g.forget_before(5);
  EXPECT_DOUBLE_EQ(g.input_for(0, 6, age).reel_rate_m_s, 3.0);  // the one that repeats is kept
}

TEST(InputGate, AFloodIsCutToTheLimit) {
  InputGate g(1, 120, 3.0);  // 360 samples a second get through
  const net::SessionKey k = key(7);
  g.bind(0, "a", k);
  int accepted = 0;
  for (int i = 0; i < 10000; ++i) {  // 10 kHz for a second
    if (g.offer(Sample(0, static_cast<std::uint64_t>(i + 1), {frame(static_cast<std::uint64_t>(i / 84 + 1))}, k).s, "a",
                static_cast<std::uint64_t>(i / 84), i * 1e-4)) {
      ++accepted;
    }
  }
  EXPECT_LE(accepted, 120);  // one new frame a tick at most: the rest are repeats or flood
  EXPECT_GT(g.counters().flood, 9000u);
}

}  // namespace
}  // namespace kenka::server
