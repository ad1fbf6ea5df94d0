// The client's view of the host's tick schedule (client/tick_clock.hpp): made from arrivals
// whose delays are known here, so the start it must find is known exactly.
#include "client/tick_clock.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>

namespace kenka::client {
namespace {

using Clock = TickClock::Clock;
using std::chrono::microseconds;

constexpr double kHz = 120.0;
const Clock::duration kPeriod = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / kHz));

// Microseconds between two times (signed).
double us(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(a - b).count();
}

// The host's work on tick n begins at zero + n periods; its snapshot (of tick n + 1) is written
// `sent_us` later and seen `delay` after that.
Clock::time_point tick_start(Clock::time_point zero, std::uint64_t n) {
  return zero + static_cast<long>(n) * kPeriod;
}

TEST(TickClock, WithoutSnapshotsAnInputIsDueNow) {
  TickClock c(kHz);
  const Clock::time_point now = Clock::now();
  EXPECT_FALSE(c.known());
  EXPECT_EQ(c.due(now, 0.003), now);
}

TEST(TickClock, FindsTheTicksStartFromTheQuickestArrival) {
  // Delays are positive and vary; the one snapshot that came with no delay pins the schedule,
  // and the others, later, must not move it.
  TickClock c(kHz);
  const Clock::time_point zero = Clock::now();
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> delay_us(50, 3000), sent_us(400, 3000);
  for (std::uint64_t n = 100; n < 130; ++n) {
    const int sent = sent_us(rng), delay = n == 117 ? 0 : delay_us(rng);
    c.add(tick_start(zero, n) + microseconds(sent + delay), static_cast<std::uint32_t>(sent), n + 1);
  }
  ASSERT_TRUE(c.known());
  // Anywhere inside tick 130's work, the next start is tick 131's.
  for (int into_us : {1, 2000, 5000, 8000}) {
    const Clock::time_point now = tick_start(zero, 130) + microseconds(into_us);
    EXPECT_NEAR(us(c.due(now, 0.003), tick_start(zero, 131) - microseconds(3000)), 0.0, 1.0) << into_us;
  }
}

TEST(TickClock, ErrsLateByTheLeastDelayAndNeverEarlierThanTheSchedule) {
  // With no arrival free of delay, the schedule found is late by the smallest delay seen (the
  // margin a lead must cover), and an input is never due before the lead asks.
  TickClock c(kHz);
  const Clock::time_point zero = Clock::now();
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> delay_us(300, 2500);
  int least = 1 << 30;
  for (std::uint64_t n = 0; n < TickClock::kWindow; ++n) {
    const int delay = delay_us(rng);
    least = std::min(least, delay);
    c.add(tick_start(zero, n) + microseconds(1000 + delay), 1000, n + 1);
  }
  const Clock::time_point now = tick_start(zero, 40) + microseconds(4000);
  const Clock::time_point due = c.due(now, 0.002);
  EXPECT_NEAR(us(due, tick_start(zero, 41) - microseconds(2000)), least, 1.0);
}

TEST(TickClock, NamesTheTickAnInputSentNowIsFor) {
  // Whatever the snapshot's own delay (here one that left 12 ms into a long step and came 3 ms
  // later), an input sent during the host's work on tick n, or after it, is for tick n + 1.
  TickClock c(kHz);
  const Clock::time_point zero = Clock::now();
  EXPECT_EQ(c.next_tick(zero), 0u);
  c.add(tick_start(zero, 40) + microseconds(900), 900, 41);
  c.add(tick_start(zero, 41) + microseconds(15000), 12000, 42);
  for (int into_us : {10, 3000, 5300, 8300})
    EXPECT_EQ(c.next_tick(tick_start(zero, 50) + microseconds(into_us)), 51u) << into_us;
  // The tick an input due by due() is sent for.
  EXPECT_EQ(c.next_tick(c.due(tick_start(zero, 50) + microseconds(1000), 0.003)), 51u);
}

TEST(TickClock, ADueTimeLiesWithinOneTickAheadLessTheLead) {
  TickClock c(kHz);
  const Clock::time_point zero = Clock::now();
  c.add(tick_start(zero, 10) + microseconds(1500), 1500, 11);
  for (int into_us = 0; into_us < 40000; into_us += 777) {
    const Clock::time_point now = tick_start(zero, 10) + microseconds(into_us);
    const double ahead_us = us(c.due(now, 0.003), now);
    EXPECT_GT(ahead_us, -3000.0 - 1.0) << into_us;
    EXPECT_LE(ahead_us, 1e6 / kHz - 3000.0 + 1.0) << into_us;
  }
}

TEST(TickClock, FollowsAHostThatStartsItsScheduleAgainLater) {
  // A host far behind its clock starts its ticks afresh, 3 ms later in their period: for a
  // window's worth of snapshots inputs still go by the old, earlier schedule (early, so on
  // time), then by the new one.
  TickClock c(kHz);
  const Clock::time_point zero = Clock::now(), later = zero + microseconds(3000);
  for (std::uint64_t n = 0; n < TickClock::kWindow; ++n) c.add(tick_start(zero, n) + microseconds(900), 900, n + 1);
  for (std::uint64_t n = TickClock::kWindow; n < 2 * TickClock::kWindow; ++n) {
    c.add(tick_start(later, n) + microseconds(900), 900, n + 1);
    const Clock::time_point now = tick_start(later, n) + microseconds(1000);
    const Clock::time_point expect =
        n + 1 < 2 * TickClock::kWindow ? tick_start(zero, n + 1) : tick_start(later, n + 1);
    EXPECT_NEAR(us(c.due(now, 0.002), expect - microseconds(2000)), 0.0, 1.0) << n;
  }
}

TEST(TickClock, InputsThatMissTheirTickLengthenTheLeadAndItRelaxesBack) {
  // One input a tick, judged a window (a second) at a time.
  TickClock c(kHz);
  const double asked = 0.003, step = TickClock::kLeadStep_s;
  Clock::time_point t = Clock::now();
  const int per_window = static_cast<int>(kHz * TickClock::kLeadWindow_s);
  // A window of inputs with `misses` of them late, closed by one in time a window after the first.
  auto window = [&](int misses) {
    const Clock::time_point start = t;
    for (int i = 0; i < per_window; ++i, t += kPeriod) c.note_input(i >= misses, t);
    t = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(TickClock::kLeadWindow_s));
    c.note_input(true, t);
    t += kPeriod;
  };
  window(0);
  EXPECT_EQ(c.lead_s(asked), asked);  // nothing missed: the lead asked for
  window(1);
  EXPECT_EQ(c.lead_s(asked), asked);  // one miss a second: left be
  window(5);
  EXPECT_NEAR(c.lead_s(asked), asked + 2 * step, 1e-12);  // a step for every two
  window(2);
  EXPECT_NEAR(c.lead_s(asked), asked + 3 * step, 1e-12);
  EXPECT_EQ(c.late_inputs(), 8u);
  // Each window in time takes half a step off, down to the lead asked for.
  for (int w = 1; w <= 6; ++w) {
    window(0);
    EXPECT_NEAR(c.lead_s(asked), asked + (3 - 0.5 * w) * step, 1e-12) << w;
  }
  window(0);
  EXPECT_EQ(c.lead_s(asked), asked);
  // However many misses, at most a tick is added: every input of a window late.
  window(per_window);
  EXPECT_NEAR(c.lead_s(asked), asked + 1.0 / kHz, 1e-12);
}

}  // namespace
}  // namespace kenka::client
