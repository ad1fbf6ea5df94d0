#include "client/play_loop.hpp"

#include <algorithm>
#include <chrono>
#include <thread>

#include "kenka/percentile.hpp"

namespace kenka::client {

PlaySummary play(MatchClient& c, const Controller& controller, const std::atomic<bool>& stop, const PlayHooks& hooks,
                 double leave_after_s) {
  const auto& on_event = hooks.on_event;
  const auto& on_second = hooks.on_second;
  using Clock = std::chrono::steady_clock;
  PlaySummary out;
  const auto t0 = Clock::now();
  auto last_second = t0;
  std::uint64_t last_sent_tick = ~0ull;
  bool going = true;
  while (going && !stop.load()) {
    going = c.poll();
    if (hooks.on_update) hooks.on_update(c);
    for (const ClientEvent& e : c.take_events()) {
      ++out.events;
      if (on_event) on_event(e);
    }
    if (!going) break;
    const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
    if (leave_after_s > 0.0 && elapsed > leave_after_s) {
      out.why_over = "left after " + std::to_string(static_cast<int>(leave_after_s)) + " s";
      break;
    }
    // Each input goes input_lead_s before the host's tick that takes it, not as soon as the
    // snapshot before it has come: it waits in this client, where the controller (or the
    // device) can still change it, rather than in the host's buffer, where it can only age.
    double wait_s = 0.5 / c.tick_hz();
    const auto due = c.input_due();
    const auto now = MatchClient::Clock::now();
    if (due > now) wait_s = std::min(wait_s, std::chrono::duration<double>(due - now).count());
    if (c.running() && c.world().has_snapshot() && c.player() >= 0 && due <= now) {
      const std::uint64_t tick = c.input_tick();
      if (tick != last_sent_tick) {
        const PlayerInput in = controller(c.world().model(), c.world().state(), c.player(), tick);
        // What the device did is the client's own: the next decision starts from it.
        c.world().state().players[c.player()].workspace_m = in.workspace_m;
        c.send(in, tick);
        last_sent_tick = tick;
        ++out.inputs_sent;
      }
    }
    if (on_second && Clock::now() - last_second > std::chrono::seconds(1)) {
      last_second = Clock::now();
      if (c.running()) on_second(c);
    }
    // Sleep until something arrives (a snapshot is seen the moment it comes: the latency
    // figures count to then) or an input is due.
    c.wait(wait_s);
  }
  if (out.why_over.empty()) out.why_over = stop.load() ? "stopped" : c.why_over();
  // The last reliable samples (the end event) may trail the announcement that the match is over.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  c.poll();
  for (const ClientEvent& e : c.take_events()) {
    ++out.events;
    if (on_event) on_event(e);
  }
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  out.snapshots = c.world().snapshots();
  out.rejected_snapshots = c.rejected_snapshots();
  out.latency_p50_ms = percentile(c.latencies_ms(), 0.5);
  out.latency_p99_ms = percentile(c.latencies_ms(), 0.99);
  out.latency_max_ms =
      c.latencies_ms().empty() ? 0.0 : *std::max_element(c.latencies_ms().begin(), c.latencies_ms().end());
  out.late_inputs = c.late_inputs();
  out.input_lead_ms = 1e3 * c.input_lead_s();
  out.snapshot_bytes_per_s = out.seconds > 0 ? c.snapshot_bytes() / out.seconds : 0.0;
  out.haptic_bytes_per_s = out.seconds > 0 ? c.haptic_bytes() / out.seconds : 0.0;
  const State& s = c.world().state();
  if (c.player() >= 0 && c.player() < static_cast<int>(s.progress.score.size())) {
    out.final_score = s.progress.score[c.player()];
    out.kite_down = s.progress.down[c.player()];
  }
  return out;
}

}  // namespace kenka::client
