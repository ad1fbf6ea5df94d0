// The wind step (issue #3) beside this machine's memory bandwidth, measured in the same run by a
// STREAM-like triad (a = b + s c over arrays far larger than the caches). The step's bound is the
// least traffic it needs over the triad bandwidth, with float fields and vectors: advection reads
// and writes the three velocity fields (24 bytes a cell); the projection's set-up and velocity
// update read and write them again with the pressure (44 bytes); each conjugate-gradient
// iteration streams its vectors (68 bytes a cell with the diagonal preconditioner, 166 with the
// multigrid cycle: four smoothing passes, the residual, restriction and prolongation at the
// finest level, an eighth more for the coarser ones). Goal (issue #3): a 64^3 step within 2x of
// its bound and in 8 ms or less on 2 cores at divergence <= 1e-3.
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
                 kenka::WindSolverSettings::Method method = kenka::WindSolverSettings::Method::MultigridCG) {
  kenka::WindInflow inflow;
  kenka::WindSolverSettings settings;
  settings.divergence_tolerance = divergence_tolerance;
  settings.threads = static_cast<int>(bench.range(0));
  settings.method = method;
  settings.max_iterations = 100000;
  kenka::WindGridState s = kenka::make_wind_state(grid, inflow);
  kenka::WindWorkspace workspace;
  for (int i = 0; i < 20; ++i) kenka::wind_step(grid, s, inflow, 0.1, settings, workspace);  // warm: wakes formed
  double iterations = 0, divergence = 0;
  for (auto _ : bench) {
    const kenka::WindStepStats st = kenka::wind_step(grid, s, inflow, 0.1, settings, workspace);
    iterations += st.iterations;
    divergence = std::max(divergence, st.max_divergence);
  }
  const double cells = static_cast<double>(grid.nx) * grid.ny * grid.nz;
  const double it = iterations / bench.iterations();
  bench.counters["cells"] = cells;
  bench.counters["cg_iterations"] = it;
  bench.counters["max_divergence"] = divergence;
  const double per_iteration = method == kenka::WindSolverSettings::Method::MultigridCG  ? 166.0
                               : method == kenka::WindSolverSettings::Method::DiagonalCG ? 68.0
                                                                                         : 44.0;
  const double traffic = cells * (24.0 + 44.0 + per_iteration * it);
  bench.counters["traffic_MB"] = traffic / 1e6;
  // The bound from the triad measured in this run (0 if the triad was filtered out).
  bench.counters["bound_ms"] = g_triad_bytes_per_s > 0 ? 1e3 * traffic / g_triad_bytes_per_s : 0.0;
}

kenka::WindGridModel cube64() {
  kenka::WindGridModel g = kenka::make_wind_grid(64, 64, 64, 2.0);
  kenka::add_solid_box(g, kenka::Vec3(40, 48, 0), kenka::Vec3(56, 80, 20));
  return g;
}

void BM_WindStep64(benchmark::State& bench) {
  BM_WindStep(bench, cube64(), 1e-3);
}
// The same step with conjugate gradients preconditioned by the diagonal alone (the first
// version's solver), to show what the multigrid cycle buys.
void BM_WindStep64DiagonalCG(benchmark::State& bench) {
  BM_WindStep(bench, cube64(), 1e-3, kenka::WindSolverSettings::Method::DiagonalCG);
}

// The baseline beside the solver, at 32^3 (Jacobi needs thousands of sweeps at 64^3).
kenka::WindGridModel cube32() {
  kenka::WindGridModel g = kenka::make_wind_grid(32, 32, 32, 4.0);
  kenka::add_solid_box(g, kenka::Vec3(40, 48, 0), kenka::Vec3(56, 80, 20));
  return g;
}
void BM_WindStep32(benchmark::State& bench) {
  BM_WindStep(bench, cube32(), 1e-3);
}
void BM_WindStep32Jacobi(benchmark::State& bench) {
  BM_WindStep(bench, cube32(), 1e-3, kenka::WindSolverSettings::Method::Jacobi);
}
// An arena's own grid at the divergence the arenas are run to (kenka wind, kenka fly).
void BM_WindStepArena(benchmark::State& bench, const char* name) {
  const std::string path = std::string(KENKA_BENCH_ASSET_DIR) + "/arenas/" + name + ".arena";
  BM_WindStep(bench, kenka::build_arena_grid(kenka::load_arena(path)), 1e-4);
}
void BM_WindStepTown(benchmark::State& bench) {
  BM_WindStepArena(bench, "town");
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
// Each wind benchmark on the thread counts given, timed by the wall clock.
void wind_benchmark(benchmark::internal::Benchmark* b, std::initializer_list<int> threads, double min_time_s) {
  b->ArgName("threads");
  for (int t : threads) b->Arg(t);
  b->Unit(benchmark::kMillisecond)->MinTime(min_time_s)->UseRealTime();
}
BENCHMARK(BM_WindStep64)->Apply([](auto* b) { wind_benchmark(b, {1, 2}, 2.0); });
BENCHMARK(BM_WindStep64DiagonalCG)->Apply([](auto* b) { wind_benchmark(b, {2}, 2.0); });
BENCHMARK(BM_WindStep32)->Apply([](auto* b) { wind_benchmark(b, {2}, 1.0); });
BENCHMARK(BM_WindStep32Jacobi)->Apply([](auto* b) { wind_benchmark(b, {2}, 1.0); });
BENCHMARK(BM_WindStepTown)->Apply([](auto* b) { wind_benchmark(b, {1, 2}, 2.0); });
BENCHMARK_CAPTURE(BM_WindStepArena, riverbank, "riverbank")->Apply([](auto* b) { wind_benchmark(b, {1, 2}, 1.0); });
BENCHMARK_CAPTURE(BM_WindStepArena, hill, "hill")->Apply([](auto* b) { wind_benchmark(b, {1, 2}, 1.0); });
BENCHMARK_CAPTURE(BM_WindStepArena, valley, "valley")->Apply([](auto* b) { wind_benchmark(b, {1, 2}, 1.0); });
BENCHMARK_CAPTURE(BM_WindStepArena, meadow, "meadow")->Apply([](auto* b) { wind_benchmark(b, {1, 2}, 1.0); });

}  // namespace
