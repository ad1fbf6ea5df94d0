// The standard match of issue #4 (match.hpp: kites of mixed shapes on 100 m lines in 100
// segments with their tails, the meadow's 64 x 32 x 64 wind at 30 Hz, fighters and fliers),
// one simulated second per iteration, for 2, 4 and 8 kites. Reported: wall time per simulated
// second and its inverse, the real-time factor (goal: 10 or more at 8 kites on one core), and
// the share of each stage of the step (stage_profile.hpp).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <thread>

#include "kenka/bots.hpp"
#include "kenka/match.hpp"
#include "kenka/replay.hpp"
#include "kenka/stage_profile.hpp"

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The standard match with its bots, stepped a simulated second at a time. `wind_ahead`: the
// wind's steps computed ahead on a second core (WindModel::run_ahead), the ticks on the first;
// the same states.
struct StandardMatchRun {
  kenka::Match m;
  std::vector<kenka::BotKind> kinds;
  kenka::BotSettings settings;
  StandardMatchRun(int players, bool wind_ahead, const kenka::AeroTable& aero) : m(make(players, aero)) {
    // The goal is for one core: the ticks get one either way; ahead, the wind takes a second.
    m.model.wind.solver.threads = wind_ahead ? 2 : 1;
    m.model.wind.run_ahead = wind_ahead;
    for (const auto& p : m.config.players) {
      kenka::BotKind k;
      kenka::parse_bot_kind(p.bot, k);
      kinds.push_back(k);
    }
  }
  static kenka::Match make(int players, const kenka::AeroTable& aero) {
    kenka::MatchConfig c = kenka::standard_match(players, 1);
    c.rules.match_s = 3600.0;
    return kenka::make_match(c, aero);
  }
  // Returns how many of its ticks were run again with finer substeps.
  int second() {
    const int players = static_cast<int>(kinds.size());
    int refined = 0;
    for (int t = 0; t < 120; ++t) {
      kenka::Inputs in;
      for (int i = 0; i < players; ++i) in.players.push_back(kenka::bot_input(kinds[i], m.model, m.state, i, settings));
      refined += kenka::step(m.model, m.state, in, m.workspace).refined_ticks > 0 ? 1 : 0;
    }
    return refined;
  }
};

void stage_shares(benchmark::State& bench, const kenka::StageProfile& profile) {
  double total = 0.0;
  for (double s : profile.seconds) total += s;
  for (int i = 0; i < static_cast<int>(kenka::Stage::Count); ++i) {
    bench.counters[std::string("pct_") + kenka::kStageNames[i]] = total > 0 ? 100.0 * profile.seconds[i] / total : 0.0;
  }
}

void standard_match_benchmark(benchmark::State& bench, bool wind_ahead) {
  const kenka::AeroTable aero = kenka::AeroTable::load(kenka::asset_dir() + "/aero/flat_kite.aero");
  StandardMatchRun run(static_cast<int>(bench.range(0)), wind_ahead, aero);
  run.second();  // launched
  kenka::StageProfile profile;
  profile.now_s = now_s;
  run.m.workspace.set_profile(&profile);
  for (auto _ : bench) run.second();
  run.m.workspace.set_profile(nullptr);
  bench.counters["x_real_time"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  stage_shares(bench, profile);
}
void BM_StandardMatch(benchmark::State& bench) {
  standard_match_benchmark(bench, false);
}
void BM_StandardMatchWindAhead(benchmark::State& bench) {
  standard_match_benchmark(bench, true);
}
// The standard match from its start, on one core: BM_StandardMatch times its seconds 2 to 4,
// before most lines have met; here the contacts, the wear and the tangles of the fight are in.
// The first minute at 8 and 16 kites; two minutes at 8, whose seconds 70-110 hold a tangle of
// five lines hooked round each other (bench/RESULTS.md, session 18), which the first minute does
// not. Reported beside the mean: the slowest simulated second, the slowest ten-second window
// and the ticks run again with finer substeps (step.cpp's retries).
void standard_match_from_start(benchmark::State& bench, int seconds) {
  const kenka::AeroTable aero = kenka::AeroTable::load(kenka::asset_dir() + "/aero/flat_kite.aero");
  constexpr int kWindow_s = 10;
  kenka::StageProfile profile;
  profile.now_s = now_s;
  double slowest_s = 0.0, slowest_window_s = 0.0;
  std::int64_t refined = 0;
  for (auto _ : bench) {
    bench.PauseTiming();
    StandardMatchRun run(static_cast<int>(bench.range(0)), false, aero);
    run.m.workspace.set_profile(&profile);
    bench.ResumeTiming();
    double window_start = now_s();
    for (int s = 0; s < seconds; ++s) {
      const double t0 = now_s();
      refined += run.second();
      slowest_s = std::max(slowest_s, now_s() - t0);
      if ((s + 1) % kWindow_s == 0) {
        slowest_window_s = std::max(slowest_window_s, now_s() - window_start);
        window_start = now_s();
      }
    }
    run.m.workspace.set_profile(nullptr);
  }
  bench.counters["ms_per_sim_s"] =
      benchmark::Counter(seconds / 1e3, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  bench.counters["x_real_time"] = benchmark::Counter(seconds, benchmark::Counter::kIsIterationInvariantRate);
  bench.counters["slowest_s_ms"] = 1e3 * slowest_s;
  bench.counters["slowest_10s_ms_per_s"] = 1e3 * slowest_window_s / kWindow_s;
  bench.counters["refined_ticks"] = static_cast<double>(refined) / static_cast<double>(bench.iterations());
  stage_shares(bench, profile);
}
void BM_StandardMatchFirstMinute(benchmark::State& bench) {
  standard_match_from_start(bench, 60);
}
void BM_StandardMatchTwoMinutes(benchmark::State& bench) {
  standard_match_from_start(bench, 120);
}

// A recorded match re-simulated from its start with its recorded inputs, on one core, the
// wind in place: for matches whose tangles the bots of BM_StandardMatch do not make (remote
// `kenka bot` processes: `KENKA_HOST_ARGS="--record FILE" bench/net_bench.sh 16 30 120`). The
// file is named by $KENKA_BENCH_REPLAY; without it the benchmark is skipped. Once this build's
// physics differs from the recording's the inputs are played open loop, as a workload.
// Reported beside the time per simulated second: the slowest ticks (p99, max, how many over
// the 120 Hz budget), which are what a host misses its tick rate by.
void BM_ReplayedMatch(benchmark::State& bench) {
  const char* path = std::getenv("KENKA_BENCH_REPLAY");
  if (!path || !*path) {
    bench.SkipWithError("set KENKA_BENCH_REPLAY to a recorded match (see bench/match_bench.cpp)");
    return;
  }
  const kenka::AeroTable aero = kenka::AeroTable::load(kenka::asset_dir() + "/aero/flat_kite.aero");
  const kenka::Replay replay = kenka::read_replay(path);
  const std::vector<kenka::Inputs> inputs = kenka::read_contents(replay).inputs;  // in memory: no reads in the timing
  std::int64_t refined = 0;
  std::vector<double> tick_ms;
  kenka::StageProfile profile;
  profile.now_s = now_s;
  const bool paced = bench.range(0) != 0;
  for (auto _ : bench) {
    bench.PauseTiming();
    kenka::Match m = kenka::seek_replay(replay, aero, 0);
    m.model.wind.solver.threads = 1;
    m.model.wind.run_ahead = false;
    m.workspace.set_profile(&profile);
    bench.ResumeTiming();
    for (const kenka::Inputs& in : inputs) {
      const double t0 = now_s();
      refined += kenka::step(m.model, m.state, in, m.workspace).refined_ticks > 0 ? 1 : 0;
      tick_ms.push_back(1e3 * (now_s() - t0));
      if (paced) {
        // As a host runs it: the rest of the 120 Hz tick asleep (kenka serve, issue #36).
        bench.PauseTiming();
        std::this_thread::sleep_for(std::chrono::microseconds(8333) -
                                    std::chrono::microseconds(static_cast<long>(1e3 * tick_ms.back())));
        bench.ResumeTiming();
      }
    }
    m.workspace.set_profile(nullptr);
  }
  // The host's tick budget is 8.33 ms at 120 Hz: the slow ticks are what it misses.
  double sum_ms = 0.0;
  for (double t : tick_ms) sum_ms += t;
  bench.counters["tick_mean_ms"] = sum_ms / static_cast<double>(tick_ms.size());
  std::sort(tick_ms.begin(), tick_ms.end());
  bench.counters["tick_p99_ms"] = tick_ms[tick_ms.size() * 99 / 100];
  bench.counters["tick_max_ms"] = tick_ms.back();
  bench.counters["ticks_over_8ms"] =
      static_cast<double>(tick_ms.end() - std::upper_bound(tick_ms.begin(), tick_ms.end(), 1e3 / 120.0));
  const double seconds = static_cast<double>(replay.ticks) * kenka::seek_replay(replay, aero, 0).model.dt_s;
  bench.counters["sim_s"] = seconds;
  bench.counters["ms_per_sim_s"] =
      benchmark::Counter(seconds / 1e3, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  bench.counters["refined_ticks"] = static_cast<double>(refined) / static_cast<double>(bench.iterations());
  stage_shares(bench, profile);
}
// paced:1 sleeps out each tick's 8.33 ms as a host does, so that each tick starts cold.
BENCHMARK(BM_ReplayedMatch)->ArgName("paced")->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

BENCHMARK(BM_StandardMatchWindAhead)
    ->ArgName("kites")
    ->Arg(8)
    ->Arg(16)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();
BENCHMARK(BM_StandardMatchFirstMinute)
    ->ArgName("kites")
    ->Arg(8)
    ->Arg(16)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK(BM_StandardMatchTwoMinutes)->ArgName("kites")->Arg(8)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_StandardMatch)
    ->ArgName("kites")
    ->Arg(2)
    ->Arg(4)
    ->Arg(8)
    ->Arg(16)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3)
    ->UseRealTime();

}  // namespace
