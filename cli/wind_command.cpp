// kenka wind: the arena's wind alone, with its cost, its divergence and a look at it.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <vector>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/json_out.hpp"
#include "cli/wind_picture.hpp"
#include "kenka/arena.hpp"
#include "kenka/asset_error.hpp"
#include "kenka/percentile.hpp"
#include "kenka/wind_grid.hpp"

namespace kenka::cli {

namespace {

const char* kHelp =
    "usage: kenka wind --arena NAME|PATH [options]\n"
    "\n"
    "Runs the wind over an arena alone (stable fluids on the arena's grid, the log-law inflow on\n"
    "the upwind faces) and reports the cost of a step, the divergence left after the pressure\n"
    "projection (max and RMS of |div u| dx / U), and the wind speed at a few heights above the\n"
    "arena's centre.\n"
    "\n"
    "options:\n"
    "  --arena NAME|PATH  riverbank, town, hill, valley, meadow, pocket (assets/arenas) or an\n"
    "                     .arena file (required)\n"
    "  --grid NXxNYxNZ    cells each way instead of the arena's; cells stay cubic, so NY and NZ\n"
    "                     must match the arena's proportions\n"
    "  --wind M/S         the weather's wind at 10 m over open country (default 6)\n"
    "  --direction DEG    direction the wind blows toward, from +x (default 0)\n"
    "  --seconds S        simulated time (default 20)\n"
    "  --step S           wind time step (default 0.1, the rate kenka fly uses)\n"
    "  --gusts F          gust intensity on the inflow (sigma_u / U, 0..0.5; default 0.1)\n"
    "  --seed N           seeds the gusts (default 1)\n"
    "  --turn DEG@S[:R]   turn the wind toward DEG at S seconds, over R seconds (default 5);\n"
    "                     several: 90@20,180@60\n"
    "  --advection A      semi-lagrangian (default) or maccormack (less numerical diffusion;\n"
    "                     two midpoint traces: about 3x the step's time over the riverbank)\n"
    "  --trace T          the semi-Lagrangian back-trace: euler (default: one step by each\n"
    "                     face's own velocity) or midpoint (RK2: three times the reads, about\n"
    "                     1.7x the step's time over the riverbank)\n"
    "  --solver S         pressure solver: multigrid (multigrid-preconditioned conjugate\n"
    "                     gradients, default), diagonal (conjugate gradients, diagonal\n"
    "                     preconditioner) or jacobi (plain Jacobi iteration; slow, a baseline)\n"
    "  --tolerance D      the projection's stop: max |div u| dx / U after it (1e-6..0.1,\n"
    "                     default 1e-4; a match projects to 1e-3)\n"
    "  --warm-start W     the solver's start: leftover (default: the last step's pressure\n"
    "                     and a guess at what the divergence it left will need) or last (the\n"
    "                     last step's pressure alone); both meet the tolerance, leftover with\n"
    "                     fewer iterations where steps are short and the tolerance loose\n"
    "                     (--step 0.0333 --tolerance 1e-3, as in a match)\n"
    "  --threads N        threads for the solver, 1..16 (default 2); the wind is the same\n"
    "                     to the last bit whatever the number\n"
    "  --kernels K        wide (default: the Euler trace's advection in AVX2 where the CPU\n"
    "                     has it, about twice as fast) or plain; the same wind to the last bit\n"
    "  --json             print the report as one JSON object\n"
    "  --png PREFIX       write PREFIX-plan.png (wind speed 10 m above the ground) and\n"
    "                     PREFIX-section.png (a vertical cut along the wind through the centre)\n"
    "  --assets DIR       asset folder (default $KENKA_ASSETS or the source tree's assets/)\n"
    "\n"
    "Exit status: 0 done, 1 the run failed, 2 bad arguments or arena file.\n";

const char* warm_start_name(const WindSolverSettings& s) {
  return s.warm_start == WindSolverSettings::WarmStart::Last ? "last" : "leftover";
}

}  // namespace

int wind_command(const std::vector<std::string>& argv) {
  Arena arena;
  WindInflow inflow;
  double seconds = 20.0, dt = 0.1;
  bool json = false;
  std::string png;
  WindGridModel grid;
  WindSolverSettings settings;
  std::vector<WindChange> schedule;
  try {
    Args a(argv,
           {"arena", "grid", "wind", "direction", "seconds", "step", "png", "assets", "gusts", "seed", "threads",
            "turn", "advection", "trace", "solver", "kernels", "tolerance", "warm-start"},
           {"json", "help"});
    if (a.has("help")) {
      std::fputs(kHelp, stdout);
      return 0;
    }
    if (a.has("assets")) ::setenv("KENKA_ASSETS", a.str("assets", "").c_str(), 1);
    if (!a.has("arena")) throw UsageError("--arena is required (try --arena riverbank)");
    arena = load_arena(resolve_arena_path(a.str("arena", "")));
    inflow.speed_m_s = a.num("wind", 6.0);
    if (inflow.speed_m_s < 0.0 || inflow.speed_m_s > 60.0) throw UsageError("--wind must be 0 to 60 m/s");
    inflow.direction_deg = a.num("direction", 0.0);
    inflow.roughness_m = arena.roughness_m;
    inflow.gustiness = a.num("gusts", 0.1);
    if (inflow.gustiness < 0.0 || inflow.gustiness > 0.5) throw UsageError("--gusts must be 0 to 0.5");
    inflow.gust_seed = static_cast<std::uint64_t>(a.integer_at_least("seed", 1, 0));
    settings.threads = static_cast<int>(a.integer_in("threads", 2, 1, 16));
    const std::string advection = a.str("advection", "semi-lagrangian");
    if (advection == "maccormack") {
      settings.advection = WindSolverSettings::Advection::MacCormack;
    } else if (advection != "semi-lagrangian") {
      throw UsageError("--advection must be semi-lagrangian or maccormack, got '" + advection + "'");
    }
    const std::string trace = a.str("trace", "euler");
    if (trace == "midpoint") {
      settings.trace = WindSolverSettings::Trace::Midpoint;
    } else if (trace != "euler") {
      throw UsageError("--trace must be euler or midpoint, got '" + trace + "'");
    }
    const std::string kernels = a.str("kernels", "wide");
    if (kernels == "plain") {
      settings.wide_kernels = false;
    } else if (kernels != "wide") {
      throw UsageError("--kernels must be wide or plain, got '" + kernels + "'");
    }
    const std::string solver = a.str("solver", "multigrid");
    if (solver == "diagonal") {
      settings.method = WindSolverSettings::Method::DiagonalCG;
    } else if (solver == "jacobi") {
      settings.method = WindSolverSettings::Method::Jacobi;
      settings.max_iterations = 100000;
    } else if (solver != "multigrid") {
      throw UsageError("--solver must be multigrid, diagonal or jacobi, got '" + solver + "'");
    }
    settings.divergence_tolerance = a.num("tolerance", 1e-4);
    if (!(settings.divergence_tolerance >= 1e-6 && settings.divergence_tolerance <= 0.1)) {
      throw UsageError("--tolerance must be 1e-6 to 0.1");
    }
    const std::string warm = a.str("warm-start", "leftover");
    if (warm == "last") {
      settings.warm_start = WindSolverSettings::WarmStart::Last;
    } else if (warm != "leftover") {
      throw UsageError("--warm-start must be leftover or last, got '" + warm + "'");
    }
    if (a.has("turn")) schedule = parse_turns(a.str("turn", ""), inflow.speed_m_s, 0.0);
    seconds = a.num("seconds", 20.0);
    if (!(seconds > 0.0 && seconds <= 3600.0)) throw UsageError("--seconds must be in (0, 3600]");
    dt = a.num("step", 0.1);
    if (!(dt > 0.0 && dt <= 2.0)) throw UsageError("--step must be in (0, 2] s");
    if (a.has("grid")) {
      int nx = 0, ny = 0, nz = 0;
      const std::string g = a.str("grid", "");
      if (std::sscanf(g.c_str(), "%dx%dx%d", &nx, &ny, &nz) != 3 || nx < 4 || ny < 4 || nz < 4 || nx > 1024 ||
          ny > 1024 || nz > 512) {
        throw UsageError("--grid must be NXxNYxNZ with 4 to 1024 cells each way, got '" + g + "'");
      }
      const double cell = arena.size_m.x() / nx;
      const int want_y = static_cast<int>(std::lround(arena.size_m.y() / cell));
      const int want_z = static_cast<int>(std::lround(arena.size_m.z() / cell));
      if (ny != want_y || nz != want_z) {
        throw UsageError("--grid " + g + " would stretch the cells; for this arena use " + std::to_string(nx) + "x" +
                         std::to_string(want_y) + "x" + std::to_string(want_z));
      }
      arena.cell_m = cell;
    }
    if (a.has("png")) {
      png = a.str("png", "");
      require_writable("png", png + "-plan.png");
      require_writable("png", png + "-section.png");
    }
    json = a.has("json");
    grid = build_arena_grid(arena);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka wind: %s\n", e.what());
    return 2;
  } catch (const AssetError& e) {
    std::fprintf(stderr, "kenka wind: bad arena file: %s\n", e.what());
    return 2;
  }

  WindGridState state = make_wind_state(grid, inflow);
  std::uint64_t hash = 0;
  const int steps = std::max(1, static_cast<int>(std::lround(seconds / dt)));
  std::vector<double> ms;
  ms.reserve(steps);
  WindStepStats last;
  long iterations = 0;
  double worst_div = 0.0;
  const bool progress = ::isatty(2) && !json;
  WindWorkspace workspace;
  for (int i = 0; i < steps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();  // wall clock: for the report only, never in the core
    last = wind_step(grid, state, inflow_at(inflow, schedule, state.time_s), dt, settings, workspace);
    const auto t1 = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    iterations += last.iterations;
    worst_div = std::max(worst_div, last.max_divergence);
    if (progress && i % 10 == 9) std::fprintf(stderr, "\rwind: step %d / %d", i + 1, steps);
  }
  if (progress) std::fputs("\r\033[K", stderr);
  hash = wind_state_hash(state);

  const Vec2 c = 0.5 * Vec2(arena.size_m.x(), arena.size_m.y());
  const double ground = arena.ground_height_m(c);
  const double heights[] = {2.0, 10.0, 30.0, 50.0};
  double speed[4];
  for (int h = 0; h < 4; ++h) speed[h] = sample_wind(grid, state, Vec3(c.x(), c.y(), ground + heights[h])).norm();
  const Vec3 at10 = sample_wind(grid, state, Vec3(c.x(), c.y(), ground + 10.0));
  const double direction10 = std::atan2(at10.y(), at10.x()) * kDegPerRad;
  const double mean_ms = std::accumulate(ms.begin(), ms.end(), 0.0) / ms.size();
  const double p95_ms = percentile(ms, 0.95);

  if (!png.empty()) {
    try {
      write_wind_pictures(png, arena, grid, state, inflow);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kenka wind: %s\n", e.what());
      return 1;
    }
  }
  if (json) {
    print_json({{"arena", arena.name},
                {"grid", {grid.nx, grid.ny, grid.nz}},
                {"cell_m", grid.dx_m},
                {"steps", steps},
                {"step_s", dt},
                {"step_ms_mean", mean_ms},
                {"step_ms_p95", p95_ms},
                {"cg_iterations_mean", static_cast<double>(iterations) / steps},
                {"tolerance", settings.divergence_tolerance},
                {"warm_start", warm_start_name(settings)},
                {"divergence_max", last.max_divergence},
                {"divergence_rms", last.rms_divergence},
                {"divergence_max_over_run", worst_div},
                {"speed_at_height_m_s", {{"2", speed[0]}, {"10", speed[1]}, {"30", speed[2]}, {"50", speed[3]}}},
                {"direction_at_10m_deg", direction10},
                {"threads", settings.threads},
                {"wide_kernels", settings.wide_kernels && wide_kernels_available()},
                {"state_hash", hex16(hash)}});
  } else {
    std::printf("wind over %s: %dx%dx%d cells of %g m, %d steps of %g s, %g m/s at 10 m toward %g deg\n",
                arena.name.c_str(), grid.nx, grid.ny, grid.nz, grid.dx_m, steps, dt, inflow.speed_m_s,
                inflow_at(inflow, schedule, state.time_s).direction_deg);
    std::printf("  step time        %8.2f ms mean, %.2f ms p95 (%.2f solver iterations, %s start)\n", mean_ms, p95_ms,
                static_cast<double>(iterations) / steps, warm_start_name(settings));
    std::printf("  divergence       %8.2e max, %.2e rms (|div u| dx / U, last step; worst %.2e; stop %g)\n",
                last.max_divergence, last.rms_divergence, worst_div, settings.divergence_tolerance);
    std::printf("  wind at centre   ");
    for (int h = 0; h < 4; ++h) std::printf("%s%.2f m/s at %g m", h ? ", " : "", speed[h], heights[h]);
    std::printf("\n  wind direction   %8.1f deg at 10 m above the centre\n", direction10);
    std::printf("  state hash       %016llx (%d threads, %s kernels)\n", static_cast<unsigned long long>(hash),
                settings.threads, settings.wide_kernels && wide_kernels_available() ? "AVX2" : "plain");
    if (!png.empty()) std::printf("  pictures         %s-plan.png, %s-section.png\n", png.c_str(), png.c_str());
  }
  return 0;
}

}  // namespace kenka::cli
