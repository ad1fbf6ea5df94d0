// Cost of flying one kite, per simulated second, for the scenario `kenka fly` runs: the
// rectangle with its two tails on a 100 m line. Reported as a ratio to real time
// (x_realtime = simulated seconds per wall-clock second), measured in the same run for 100
// and 200 segments. Goal (issue #2): 200 segments at >= 500x on one core.
#include <benchmark/benchmark.h>

#include "kenka/scenario.hpp"

namespace {

kenka::FlyScenario scenario(int segments) {
  kenka::FlyScenario sc;
  sc.design = kenka::load_kite_design(std::string(KENKA_BENCH_ASSET_DIR) + "/kites/rectangle.kite");
  sc.line_m = 100.0;
  sc.segments = segments;
  sc.wind_m_s = 6.0;
  return sc;
}

void fly_one_simulated_second(benchmark::State& bench, int substeps) {
  const int segments = static_cast<int>(bench.range(0));
  kenka::FlyScenario sc = scenario(segments);
  sc.substeps = substeps;
  const kenka::AeroTable aero = kenka::AeroTable::load(std::string(KENKA_BENCH_ASSET_DIR) + "/aero/flat_kite.aero");
  kenka::Flight f = kenka::make_flight(sc, aero);
  const int ticks_per_s = static_cast<int>(1.0 / f.model.dt_s + 0.5);
  // Launch transient first: the benchmark measures steady flight.
  for (int i = 0; i < 20 * ticks_per_s; ++i)
    kenka::step(f.model, f.state, kenka::fly_inputs(sc, f, f.state.tick), f.workspace);
  double strain = 0.0;
  int refined = 0;
  for (auto _ : bench) {
    for (int i = 0; i < ticks_per_s; ++i) {
      const kenka::StepReport r = kenka::step(f.model, f.state, kenka::fly_inputs(sc, f, f.state.tick), f.workspace);
      strain = std::max(strain, r.max_line_strain);
      refined += r.refined_ticks;
    }
  }
  bench.counters["x_realtime"] =
      benchmark::Counter(static_cast<double>(bench.iterations()), benchmark::Counter::kIsRate);
  bench.counters["max_strain"] = strain;
  bench.counters["refined_ticks"] = refined;
  bench.counters["nodes"] = static_cast<double>(f.state.fliers[0].line.x.size() + 20);
}
// `kenka fly`'s default: one substep a tick (it flies as eight do since the tension predictor).
void BM_FlyOneSimulatedSecond(benchmark::State& bench) {
  fly_one_simulated_second(bench, 1);
}
BENCHMARK(BM_FlyOneSimulatedSecond)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);
// Two substeps, the default before the predictor and still a match's.
void BM_FlyTwoSubsteps(benchmark::State& bench) {
  fly_one_simulated_second(bench, 2);
}
BENCHMARK(BM_FlyTwoSubsteps)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace
