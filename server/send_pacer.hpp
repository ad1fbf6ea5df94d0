// When in its tick the host sends the snapshots (issue #5: input-to-snapshot p99 within a tick
// and 2 ms). A client sends each input a set lead before the tick that takes it (by the
// snapshots' arrivals, client/tick_clock.hpp), so the time from that input to the snapshot that
// shows it is the lead plus how far into its tick that snapshot goes out: with the snapshots
// sent as soon as the step is done, the step's jitter. Sent at a steady phase instead, later
// than nearly every step ends (the 99th percentile of the last 5 s of busy times), that jitter
// is gone; the cost is that a snapshot's world is that much older when it leaves (the haptic
// feed goes at once).
#pragma once

#include <cstddef>
#include <vector>

namespace kenka::server {

class SendPacer {
 public:
  // `tick_s`: the tick period; the phase stays within `most` of it.
  explicit SendPacer(double tick_s, std::size_t window = 600, double most = 0.4);

  // How long after its start this tick's work was done, ready to send.
  void add(double busy_s);

  // How long after a tick's start to send: the 99th percentile of the window's busy times,
  // updated every 60 ticks; 0 until the window has 60.
  double phase_s() const { return phase_s_; }

 private:
  double tick_s_, most_;
  std::vector<double> ring_;
  std::size_t next_ = 0, filled_ = 0, since_ = 0;
  double phase_s_ = 0.0;
};

}  // namespace kenka::server
