// The host's input gate (issue #5, "Trust and bad input"): only the participant that joined as
// a player, with its token, speaks for it; NaN, out-of-range, stale, future and flooding
// inputs are counted and never applied; a missed tick repeats the last input.
#include "server/input_gate.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace kenka::server {
namespace {

GateFrame frame(std::uint64_t tick, float reel = 1.0f) {
  GateFrame f;
  f.tick = tick;
  f.reel_rate_m_s = reel;
  f.workspace_m[0] = 0.1f;
  return f;
}

TEST(InputGate, OnlyTheBoundParticipantWithItsTokenSpeaksForAPlayer) {
  InputGate g(2, 120);
  g.bind(0, "alice", 42);
  EXPECT_FALSE(g.offer(1, "alice", 42, {frame(10)}, 10, 0.0));    // a player nobody joined as
  EXPECT_FALSE(g.offer(0, "mallory", 42, {frame(10)}, 10, 0.0));  // the token, from elsewhere
  EXPECT_FALSE(g.offer(0, "alice", 41, {frame(10)}, 10, 0.0));    // a wrong token
  EXPECT_STREQ(g.offer(0, "mallory", 42, {frame(10)}, 10, 0.0).refused, "input for a player it did not join as");
  EXPECT_EQ(g.counters().unknown_player, 1u);
  EXPECT_EQ(g.counters().wrong_participant, 2u);
  EXPECT_EQ(g.counters().bad_token, 1u);
  int age = 0;
  EXPECT_EQ(g.input_for(0, 10, age).reel_rate_m_s, 0.0);
  EXPECT_EQ(age, -1);
  EXPECT_TRUE(g.offer(0, "alice", 42, {frame(10)}, 10, 0.0));
  EXPECT_FLOAT_EQ(static_cast<float>(g.input_for(0, 10, age).reel_rate_m_s), 1.0f);
  EXPECT_EQ(age, 0);
}

TEST(InputGate, BadFramesAreCountedAndNeverApplied) {
  InputGate g(1, 120);
  g.bind(0, "a", 7);
  GateFrame nan = frame(5, std::nanf(""));
  GateFrame wide = frame(6);
  wide.workspace_m[2] = 0.3f;  // beyond the 0.25 m half-workspace
  GateFrame fast = frame(7, 50.0f);
  EXPECT_FALSE(g.offer(0, "a", 7, {nan, wide, fast}, 5, 0.0));
  EXPECT_FALSE(g.offer(0, "a", 7, {frame(1)}, 1000, 0.1));       // long past
  EXPECT_FALSE(g.offer(0, "a", 7, {frame(100000)}, 1000, 0.2));  // far ahead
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
  g.bind(0, "a", 7);
  // Each sample repeats the last few frames, newest first.
  EXPECT_TRUE(g.offer(0, "a", 7, {frame(3, 3.0f), frame(2, 2.0f), frame(1, 1.0f)}, 1, 0.0));
  EXPECT_FALSE(g.offer(0, "a", 7, {frame(3, 3.0f), frame(2, 2.0f)}, 2, 0.01));  // nothing new
  int age = 0;
  EXPECT_DOUBLE_EQ(g.input_for(0, 2, age).reel_rate_m_s, 2.0);
  EXPECT_DOUBLE_EQ(g.input_for(0, 5, age).reel_rate_m_s, 3.0);
  EXPECT_EQ(age, 2);
  g.forget_before(5);
  EXPECT_DOUBLE_EQ(g.input_for(0, 6, age).reel_rate_m_s, 3.0);  // the one that repeats is kept
}

TEST(InputGate, AFloodIsCutToTheLimit) {
  InputGate g(1, 120, 3.0);  // 360 samples a second get through
  g.bind(0, "a", 7);
  int accepted = 0;
  for (int i = 0; i < 10000; ++i) {  // 10 kHz for a second
    if (g.offer(0, "a", 7, {frame(static_cast<std::uint64_t>(i / 84 + 1))}, static_cast<std::uint64_t>(i / 84),
                i * 1e-4)) {
      ++accepted;
    }
  }
  EXPECT_LE(accepted, 120);  // one new frame a tick at most: the rest are repeats or flood
  EXPECT_GT(g.counters().flood, 9000u);
}

}  // namespace
}  // namespace kenka::server
