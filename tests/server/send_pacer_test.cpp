// The snapshots' send phase (server/send_pacer.hpp): the 99th percentile of the recent busy
// times, so that 99 ticks in 100 send at the same point of their tick; never more than 40 % of
// a tick (the clients' inputs must still arrive before the next); a spell of slow ticks moves
// it, and it comes back when they pass.
#include "server/send_pacer.hpp"

#include <gtest/gtest.h>

namespace kenka::server {
namespace {

TEST(SendPacer, SendsAtThe99thPercentileOfTheRecentBusyTimes) {
  SendPacer p(1.0 / 120, 600);
  EXPECT_EQ(p.phase_s(), 0.0);
  // 1 ms steps, every 50th 3 ms (2 %): the phase is 3 ms; every 200th (0.5 %): 1 ms.
  for (int i = 0; i < 600; ++i) p.add(i % 50 == 0 ? 3e-3 : 1e-3);
  EXPECT_DOUBLE_EQ(p.phase_s(), 3e-3);
  for (int i = 0; i < 600; ++i) p.add(i % 200 == 0 ? 3e-3 : 1e-3);
  EXPECT_DOUBLE_EQ(p.phase_s(), 1e-3);
  // A tangle's 20 ms ticks: held to 40 % of the 8.33 ms tick.
  for (int i = 0; i < 600; ++i) p.add(20e-3);
  EXPECT_DOUBLE_EQ(p.phase_s(), 0.4 / 120);
}

}  // namespace
}  // namespace kenka::server
