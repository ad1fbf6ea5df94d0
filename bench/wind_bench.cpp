// The wind step (issue #3) beside this machine's memory bandwidth, measured in the same run by a
// STREAM-like triad (a = b + s c over arrays far larger than the caches). The step's bound is the
// least traffic it needs: advection reads and writes the three float velocity fields (24 bytes
// a cell), and each conjugate-gradient iteration streams about ten double vectors (80 bytes a
// cell); bound = traffic / triad bandwidth. Goal (issue #3): a 64^3 step within 2x of its bound
// and in 8 ms or less on 2 cores at divergence <= 1e-3.
#include <benchmark/benchmark.h>

#include <chrono>
#include <vector>

#include "kenka/arena.hpp"
#include "kenka/wind_grid.hpp"

namespace {

double g_triad_bytes_per_s = 0.0;

void BM_StreamTriad(benchmark::State& bench) {
  const std::size_t n = 1 << 24;  // 3 x 128 MiB
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  for (auto _ : bench) {
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 3.0 * c[i];
    benchmark::DoNotOptimize(a.data());
    benchmark::ClobberMemory();
  }
  const double bytes = 3.0 * sizeof(double) * n * bench.iterations();
  bench.SetBytesProcessed(static_cast<int64_t>(bytes));
  bench.counters["GB_per_s"] = benchmark::Counter(bytes / 1e9, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StreamTriad)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_WindStep(benchmark::State& bench, kenka::WindGridModel grid, double divergence_tolerance,
                 kenka::WindSolverSettings::Method method = kenka::WindSolverSettings::Method::ConjugateGradient) {
  kenka::WindInflow inflow;
  kenka::WindSolverSettings settings;
  settings.divergence_tolerance = divergence_tolerance;
  settings.threads = static_cast<int>(bench.range(0));
  settings.method = method;
  settings.max_iterations = 100000;
  kenka::WindGridState s = kenka::make_wind_state(grid, inflow);
  for (int i = 0; i < 20; ++i) kenka::wind_step(grid, s, inflow, 0.1, settings);  // warm: wakes formed
  double iterations = 0, divergence = 0;
  for (auto _ : bench) {
    const kenka::WindStepStats st = kenka::wind_step(grid, s, inflow, 0.1, settings);
    iterations += st.iterations;
    divergence = std::max(divergence, st.max_divergence);
  }
  const double cells = static_cast<double>(grid.nx) * grid.ny * grid.nz;
  const double it = iterations / bench.iterations();
  bench.counters["cells"] = cells;
  bench.counters["cg_iterations"] = it;
  bench.counters["max_divergence"] = divergence;
  const double traffic = cells * (24.0 + 80.0 * it);
  bench.counters["traffic_MB"] = traffic / 1e6;
  // The bound from the triad measured in this run (0 if the triad was filtered out).
  bench.counters["bound_ms"] = g_triad_bytes_per_s > 0 ? 1e3 * traffic / g_triad_bytes_per_s : 0.0;
}

kenka::WindGridModel cube64() {
  kenka::WindGridModel g = kenka::make_wind_grid(64, 64, 64, 2.0);
  kenka::add_solid_box(g, kenka::Vec3(40, 48, 0), kenka::Vec3(56, 80, 20));
  return g;
}

void BM_WindStep64(benchmark::State& bench) { BM_WindStep(bench, cube64(), 1e-3); }

// The baseline beside the solver, at 32^3 (Jacobi needs thousands of sweeps at 64^3).
kenka::WindGridModel cube32() {
  kenka::WindGridModel g = kenka::make_wind_grid(32, 32, 32, 4.0);
  kenka::add_solid_box(g, kenka::Vec3(40, 48, 0), kenka::Vec3(56, 80, 20));
  return g;
}
void BM_WindStep32(benchmark::State& bench) { BM_WindStep(bench, cube32(), 1e-3); }
void BM_WindStep32Jacobi(benchmark::State& bench) {
  BM_WindStep(bench, cube32(), 1e-3, kenka::WindSolverSettings::Method::Jacobi);
}
void BM_WindStepTown(benchmark::State& bench) {
  BM_WindStep(bench, kenka::build_arena_grid(kenka::load_arena(std::string(KENKA_BENCH_ASSET_DIR) + "/arenas/town.arena")),
              1e-4);
}

// Measures the triad once, so the wind benchmarks after it can report their bound.
void BM_MeasureBandwidth(benchmark::State& bench) {
  const std::size_t n = 1 << 24;
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  double best = 1e30;
  for (auto _ : bench) {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 3.0 * c[i];
    benchmark::DoNotOptimize(a.data());
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
  }
  g_triad_bytes_per_s = 3.0 * sizeof(double) * n / best;
  bench.counters["best_GB_per_s"] = g_triad_bytes_per_s / 1e9;
}
BENCHMARK(BM_MeasureBandwidth)->Iterations(10)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WindStep64)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_WindStep32)->ArgName("threads")->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(1.0)->UseRealTime();
BENCHMARK(BM_WindStep32Jacobi)->ArgName("threads")->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(1.0)->UseRealTime();
BENCHMARK(BM_WindStepTown)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

}  // namespace
