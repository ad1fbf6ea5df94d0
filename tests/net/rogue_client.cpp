// A rogue client for the host's trust tests (issue #5): joins as a player, then sends what a
// cheat or a broken client would: inputs for another player (with its own token, and from a
// participant that never joined), its own player with a wrong token, NaN and out-of-range
// frames, frames for ticks long past and far ahead, and a 10 kHz flood. Every bad input
// drives hard (reel out at 5 m/s, walk at full speed) so that one that got through would show
// in the victim's line. Prints one JSON object: what it sent and the victim's line as the
// snapshots showed it before and after.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>

#include "client/match_client.hpp"
#include "kenka/scenario.hpp"
#include "protocol/dds_util.hpp"
#include "protocol/topics.hpp"

using namespace kenka;
using namespace kenka::client;
using Clock = std::chrono::steady_clock;

namespace {

kenka_net_PlayerInput input(const std::string& match, int player, std::uint64_t token, std::uint64_t tick,
                            kenka_net_InputFrame* frame, float reel, float ws) {
  frame->tick = tick;
  frame->workspace_m[0] = frame->workspace_m[1] = frame->workspace_m[2] = ws;
  frame->reel_rate_m_s = reel;
  frame->walk_m_s[0] = 6.0f;
  frame->walk_m_s[1] = 0.0f;
  frame->buttons = 0;
  kenka_net_PlayerInput s{};
  net::put(s.match_id, match);
  s.player = static_cast<std::int16_t>(player);
  s.token = token;
  s.serial = 1;
  s.frames._buffer = frame;
  s.frames._length = s.frames._maximum = 1;
  s.frames._release = false;
  return s;
}

void pump(MatchClient& c, double seconds) {
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    c.poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: kenka_rogue DOMAIN VICTIM\n");
    return 2;
  }
  const int domain = std::atoi(argv[1]);
  const int victim = std::atoi(argv[2]);
  try {
    net::use_loopback_config_unless_set();
    const AeroTable aero = AeroTable::load(asset_dir() + "/aero/flat_kite.aero");
    ClientSettings cs;
    cs.name = "rogue";
    cs.domain = domain;
    MatchClient c(cs, aero);
    c.join();
    const std::string match = c.match_id();
    const int me = c.player();
    const std::uint64_t token = c.token();
    const dds_entity_t w = net::make_writer(c.participant(), c.topics().input, net::QosKind::InputWriter);
    // A second participant that never joined.
    net::Owned stranger(net::make_participant(domain));
    const net::Topics st = net::make_topics(stranger.get());
    const dds_entity_t w2 = net::make_writer(stranger.get(), st.input, net::QosKind::InputWriter);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // let the host's reader match
    while (!c.running() || !c.world().has_snapshot()) pump(c, 0.05);
    pump(c, 1.0);
    const double victim_line_before = c.world().kite(victim).line_m;
    long sent = 0;
    const float nan = std::nanf("");
    auto burst = [&](dds_entity_t writer, int player, std::uint64_t tok, float reel, float ws, std::int64_t dtick,
                     double seconds, double rate_hz) {
      const auto end = Clock::now() + std::chrono::duration<double>(seconds);
      const auto period = std::chrono::duration<double>(1.0 / rate_hz);
      auto next = Clock::now();
      while (Clock::now() < end) {
        kenka_net_InputFrame f;
        const std::int64_t tick = static_cast<std::int64_t>(c.host_tick_estimate()) + dtick;
        kenka_net_PlayerInput s =
            input(match, player, tok, static_cast<std::uint64_t>(std::max<std::int64_t>(tick, 0)), &f, reel, ws);
        dds_write(writer, &s);
        ++sent;
        next += std::chrono::duration_cast<Clock::duration>(period);
        c.poll();
        std::this_thread::sleep_until(next);
      }
    };
    burst(w, victim, token, 5.0f, 0.2f, 1, 2.0, 240.0);        // another player, with its own token
    burst(w2, victim, token, 5.0f, 0.2f, 1, 1.0, 240.0);       // from a participant that never joined
    burst(w, me, token ^ 0x5555u, 5.0f, 0.2f, 1, 1.0, 240.0);  // its own player, a wrong token
    burst(w, me, token, nan, 0.0f, 1, 1.0, 240.0);             // NaN
    burst(w, me, token, 5.0f, 3.0f, 1, 1.0, 240.0);            // a device 3 m from its centre
    burst(w, me, token, 1.0f, 0.0f, -100000, 1.0, 240.0);      // ticks long past
    burst(w, me, token, 1.0f, 0.0f, 100000, 1.0, 240.0);       // ticks far ahead
    burst(w, me, token, 0.0f, 0.0f, 1, 3.0, 10000.0);          // a 10 kHz flood
    pump(c, 1.0);
    const double victim_line_after = c.world().kite(victim).line_m;
    std::printf(
        "{\"player\":%d,\"victim\":%d,\"sent\":%ld,\"victim_line_before_m\":%.2f,\"victim_line_after_m\":%.2f}\n", me,
        victim, sent, victim_line_before, victim_line_after);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kenka_rogue: %s\n", e.what());
    return 1;
  }
}
