// The standard match of issue #4 (match.hpp: kites of mixed shapes on 100 m lines in 100
// segments with their tails, the meadow's 64 x 32 x 64 wind at 30 Hz, fighters and fliers),
// one simulated second per iteration, for 2, 4 and 8 kites. Reported: wall time per simulated
// second and its inverse, the real-time factor (goal: 10 or more at 8 kites on one core), and
// the share of each stage of the step (stage_profile.hpp).
#include <benchmark/benchmark.h>

#include <chrono>

#include "kenka/bots.hpp"
#include "kenka/match.hpp"
#include "kenka/stage_profile.hpp"

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// `wind_ahead`: the wind's steps computed ahead on a second core (WindModel::run_ahead), the
// ticks on the first; the same states.
void standard_match_benchmark(benchmark::State& bench, bool wind_ahead) {
  const int players = static_cast<int>(bench.range(0));
  const kenka::AeroTable aero = kenka::AeroTable::load(kenka::asset_dir() + "/aero/flat_kite.aero");
  kenka::MatchConfig c = kenka::standard_match(players, 1);
  c.rules.match_s = 3600.0;
  kenka::Match m = kenka::make_match(c, aero);
  // The goal is for one core: the ticks get one either way; ahead, the wind takes a second.
  m.model.wind.solver.threads = wind_ahead ? 2 : 1;
  m.model.wind.run_ahead = wind_ahead;
  std::vector<kenka::BotKind> kinds;
  for (const auto& p : c.players) {
    kenka::BotKind k;
    kenka::parse_bot_kind(p.bot, k);
    kinds.push_back(k);
  }
  const kenka::BotSettings settings;
  auto second = [&] {
    for (int t = 0; t < 120; ++t) {
      kenka::Inputs in;
      for (int i = 0; i < players; ++i) in.players.push_back(kenka::bot_input(kinds[i], m.model, m.state, i, settings));
      kenka::step(m.model, m.state, in);
    }
  };
  second();  // launched
  kenka::StageProfile profile;
  profile.now_s = now_s;
  kenka::set_stage_profile(&profile);
  for (auto _ : bench) second();
  kenka::set_stage_profile(nullptr);
  bench.counters["x_real_time"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
  double total = 0.0;
  for (double s : profile.seconds) total += s;
  for (int i = 0; i < static_cast<int>(kenka::Stage::Count); ++i) {
    bench.counters[std::string("pct_") + kenka::kStageNames[i]] = total > 0 ? 100.0 * profile.seconds[i] / total : 0.0;
  }
}
void BM_StandardMatch(benchmark::State& bench) {
  standard_match_benchmark(bench, false);
}
void BM_StandardMatchWindAhead(benchmark::State& bench) {
  standard_match_benchmark(bench, true);
}
BENCHMARK(BM_StandardMatchWindAhead)->ArgName("kites")->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();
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
