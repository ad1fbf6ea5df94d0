// What the trust model costs (issue #33): the host's MACs and signatures a tick, and a
// client's checks, against the work they ride on. A tick of the host's streams at 8 players
// (each player's snapshot planned and encoded, the public one every other tick, each player's
// haptic feed) is timed without and with their seals in the same run; the ratio is what the
// MACs add. Each primitive is timed alone too: an input's MAC and its check on the host, a
// snapshot's MAC check on a player's client, a public snapshot's signature and its check on a
// spectator's, an announcement's signature.
#include <benchmark/benchmark.h>

#include <chrono>
#include <vector>

#include "kenka/match.hpp"
#include "protocol/dds_util.hpp"
#include "protocol/snapshot_codec.hpp"
#include "protocol/snapshot_planner.hpp"
#include "protocol/wire_auth.hpp"

namespace {

using namespace kenka;

// The standard match at 8 players after 2 simulated seconds: kites up, lines out.
const Match& standard_eight() {
  static const Match m = [] {
    MatchConfig c = standard_match(8, 1);
    Match match = make_match(c, AeroTable::load(KENKA_BENCH_ASSET_DIR "/aero/flat_kite.aero"));
    Inputs in;
    in.players.resize(8);
    for (int t = 0; t < 240; ++t) step(match.model, match.state, in, match.workspace);
    return match;
  }();
  return m;
}

struct Streams {
  const Match& m = standard_eight();
  Vec3 origin = net::quantisation_origin(m.config.arena.size_m);
  std::vector<net::SnapshotPlanner> planners;
  net::SnapshotPlanner public_plan{-1, 60};
  net::SnapshotBuffers buf;
  net::SigningKey host = net::SigningKey::generate();
  std::vector<net::SessionKey> keys;
  net::Bytes scratch;
  std::vector<int> age = std::vector<int>(8, 0);
  std::vector<bool> connected = std::vector<bool>(8, true);
  Streams() {
    for (int i = 0; i < 8; ++i) {
      planners.emplace_back(i, 120);
      net::SessionKey k;
      k.fill(static_cast<std::uint8_t>(i + 1));
      keys.push_back(k);
    }
  }
  // One tick: 8 players' snapshots at 206 bytes each (120 Hz, 256 kbit/s), the public one
  // every other tick (60 Hz, 533 bytes), 8 haptic feeds.
  void tick(std::uint64_t t, bool seal) {
    for (int i = 0; i < 8; ++i) {
      const net::SnapshotPlan plan = planners[i].next(m.state, 11, 206);
      net::encode_snapshot("meadow-1a2b", origin, m.state, age, connected, Vec3(6, 0, 0), 100.0, plan, buf);
      if (seal) net::seal_mac(buf.sample, keys[i], buf.scratch, buf.auth);
      benchmark::DoNotOptimize(buf.sample);
      kenka_net_HapticFeed h{};
      h.player = static_cast<std::int16_t>(i);
      h.tick = t;
      h.tension_n = 12.0f;
      if (seal) net::seal(h, "meadow-1a2b", keys[i], scratch);
      benchmark::DoNotOptimize(h);
    }
    if (t % 2 == 0) {
      const net::SnapshotPlan plan = public_plan.next(m.state, 11, 533);
      net::encode_snapshot("meadow-1a2b", origin, m.state, age, connected, Vec3(6, 0, 0), 100.0, plan, buf);
      if (seal) net::seal_signature(buf.sample, host, buf.scratch, buf.auth);
      benchmark::DoNotOptimize(buf.sample);
    }
  }
};

// Both in one benchmark, alternating, so that the ratio is of the same minutes of the machine.
void BM_HostTickStreams(benchmark::State& bench) {
  Streams s;
  std::uint64_t t = 0;
  double plain_s = 0, sealed_s = 0;
  for (auto _ : bench) {
    for (int k = 0; k < 2; ++k) {
      const bool seal = (t + k) % 2 == 1;
      const auto t0 = std::chrono::steady_clock::now();
      s.tick(t, seal);
      const double d = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      (seal ? sealed_s : plain_s) += d;
    }
    ++t;
  }
  const double n = static_cast<double>(bench.iterations());
  bench.counters["plain_us_a_tick"] = 1e6 * plain_s / n;
  bench.counters["sealed_us_a_tick"] = 1e6 * sealed_s / n;
  bench.counters["sealed_over_plain"] = sealed_s / plain_s;
  bench.counters["seals_pct_of_8333us_tick"] = 100.0 * (sealed_s - plain_s) / n / 8333e-6;
}
BENCHMARK(BM_HostTickStreams)->Unit(benchmark::kMicrosecond);

kenka_net_PlayerInput input_sample(std::vector<kenka_net_InputFrame>& frames) {
  frames.assign(4, kenka_net_InputFrame{});
  for (std::size_t i = 0; i < frames.size(); ++i) frames[i].tick = 1000 + i;
  kenka_net_PlayerInput s{};
  net::put(s.match_id, "meadow-1a2b");
  s.player = 3;
  s.serial = 99;
  s.frames._buffer = frames.data();
  s.frames._length = s.frames._maximum = 4;
  return s;
}

void BM_InputMac(benchmark::State& bench) {  // the client, each input it sends
  std::vector<kenka_net_InputFrame> f;
  kenka_net_PlayerInput s = input_sample(f);
  net::SessionKey k{};
  net::Bytes scratch;
  for (auto _ : bench) {
    net::seal(s, k, scratch);
    benchmark::DoNotOptimize(s.mac);
  }
}
BENCHMARK(BM_InputMac);

void BM_InputCheck(benchmark::State& bench) {  // the host, each input it takes
  std::vector<kenka_net_InputFrame> f;
  kenka_net_PlayerInput s = input_sample(f);
  net::SessionKey k{};
  net::Bytes scratch;
  net::seal(s, k, scratch);
  for (auto _ : bench) benchmark::DoNotOptimize(net::authentic(s, k, scratch));
}
BENCHMARK(BM_InputCheck);

void BM_PlayerSnapshotCheck(benchmark::State& bench) {  // a player's client, each snapshot
  Streams s;
  const net::SnapshotPlan plan = s.planners[3].next(s.m.state, 11, 206);
  net::encode_snapshot("meadow-1a2b", s.origin, s.m.state, s.age, s.connected, Vec3(6, 0, 0), 100.0, plan, s.buf);
  net::seal_mac(s.buf.sample, s.keys[3], s.buf.scratch, s.buf.auth);
  for (auto _ : bench) benchmark::DoNotOptimize(net::authentic_mac(s.buf.sample, s.keys[3], s.scratch));
}
BENCHMARK(BM_PlayerSnapshotCheck);

void BM_PublicSnapshotSign(benchmark::State& bench) {  // the host, 60 a second
  Streams s;
  const net::SnapshotPlan plan = s.public_plan.next(s.m.state, 11, 533);
  net::encode_snapshot("meadow-1a2b", s.origin, s.m.state, s.age, s.connected, Vec3(6, 0, 0), 100.0, plan, s.buf);
  for (auto _ : bench) net::seal_signature(s.buf.sample, s.host, s.buf.scratch, s.buf.auth);
}
BENCHMARK(BM_PublicSnapshotSign)->Unit(benchmark::kMicrosecond);

void BM_PublicSnapshotCheck(benchmark::State& bench) {  // a spectator, 60 a second
  Streams s;
  const net::SnapshotPlan plan = s.public_plan.next(s.m.state, 11, 533);
  net::encode_snapshot("meadow-1a2b", s.origin, s.m.state, s.age, s.connected, Vec3(6, 0, 0), 100.0, plan, s.buf);
  net::seal_signature(s.buf.sample, s.host, s.buf.scratch, s.buf.auth);
  for (auto _ : bench) benchmark::DoNotOptimize(net::authentic_signature(s.buf.sample, s.host.public_key, s.scratch));
}
BENCHMARK(BM_PublicSnapshotCheck)->Unit(benchmark::kMicrosecond);

}  // namespace
