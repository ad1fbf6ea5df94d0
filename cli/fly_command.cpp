// kenka fly: one kite, uniform wind, a hand held still or walking backwards.
#include <unistd.h>

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "cli/args.hpp"
#include "cli/atomic_file.hpp"
#include "cli/commands.hpp"
#include "cli/flight_svg.hpp"
#include "cli/json_out.hpp"
#include "kenka/asset_error.hpp"
#include "kenka/scenario.hpp"

namespace kenka::cli {

namespace {

const char* kHelp =
    "usage: kenka fly [options]\n"
    "\n"
    "Flies one kite on a line from a hand in uniform wind and prints how it flew: the kite's\n"
    "elevation seen from the hand, its height, angle of attack, the line tension at the hand,\n"
    "the largest line strain, whether it is down (its sail rests on the ground, or it stayed\n"
    "under 2 m for the last 5 s), whether it settled (not down, and over the last 2 s its\n"
    "rotation stayed below 0.05 rad/s and its speed relative to the hand below 0.1 m/s), and\n"
    "the state hash (equal hashes mean bit-identical runs).\n"
    "\n"
    "options:\n"
    "  --kite NAME|PATH   kite design: a name from assets/kites (rectangle, diamond, yakko,\n"
    "                     rokkaku) or a .kite file (default rectangle)\n"
    "  --arena NAME|PATH  fly over an arena (riverbank, town, hill, or an .arena file) in the\n"
    "                     simulated wind over it; without, the wind is uniform\n"
    "  --spinup S         over an arena, let the wind run alone this long first (default 20)\n"
    "  --turn DEG@S[:R]   over an arena, turn the wind toward DEG S seconds into the flight,\n"
    "                     over R seconds (default 5); several: 90@20,180@60\n"
    "  --gusts F          over an arena, gusts of this intensity (sigma_u / U, 0..0.5; open\n"
    "                     country ~0.15), seeded by --seed (default 0.1)\n"
    "  --wind M/S         wind speed, 0..60 (default 6); over an arena, at 10 m height\n"
    "  --direction DEG    direction the wind blows toward, from +x, -360..360 (default 0)\n"
    "  --line M           line length, 1..1000 (default 30)\n"
    "  --segments N       line segments (default 30)\n"
    "  --material NAME    line material: polyester, nylon, dyneema (default dyneema)\n"
    "  --diameter MM      line diameter (default 0.8)\n"
    "  --seconds S        simulated time (default 30)\n"
    "  --walk M/S         walk backwards (upwind) at this speed, 0..10 (default 0)\n"
    "  --walk-after S     start walking after this many seconds (default 0)\n"
    "  --reel M/S         let line out (>0) or reel it in (<0) at this rate, -5..5 (default 0)\n"
    "  --seed N           tilts the kite at launch by a seeded angle up to 3 deg; 0: none\n"
    "                     (default 1)\n"
    "  --no-tails         fly the design without its tails\n"
    "  --substeps N       physics substeps per 1/120 s tick (default 1)\n"
    "  --json             print the summary as one JSON object\n"
    "  --csv FILE         write the trajectory, one row per tick (written atomically; a FIFO\n"
    "                     directly; '-' for standard output, the summary then on stderr)\n"
    "  --svg FILE         draw the flight: side and top views of the line, kite and tails at\n"
    "                     the end, the kite's path, elevation and tension over time\n"
    "  --assets DIR       asset folder (default $KENKA_ASSETS or the source tree's assets/)\n"
    "\n"
    "Exit status: 0 flown, 1 the simulation failed, 2 bad arguments or kite file.\n";

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

int fly_command(const std::vector<std::string>& argv) {
  FlyScenario sc;
  std::string csv_path, svg_path, turns;
  bool json = false;
  try {
    Args a(argv,
           {"kite", "wind", "direction", "line", "segments", "material", "diameter", "seconds", "walk",  "walk-after",
            "reel", "seed", "substeps",  "csv",  "svg",      "assets",   "arena",    "spinup",  "gusts", "turn"},
           {"json", "no-tails", "help"});
    if (a.has("help")) {
      std::fputs(kHelp, stdout);
      return 0;
    }
    if (a.has("assets")) ::setenv("KENKA_ASSETS", a.str("assets", "").c_str(), 1);
    sc.design = load_kite_design(resolve_kite_path(a.str("kite", "rectangle")));
    if (a.has("no-tails")) sc.design.tails.clear();
    if (a.has("arena")) sc.arena = load_arena(resolve_arena_path(a.str("arena", "")));
    sc.wind_spinup_s = a.num("spinup", 20.0);
    sc.gustiness = a.num("gusts", 0.1);
    turns = a.str("turn", "");
    sc.wind_m_s = a.num("wind", 6.0);
    sc.wind_direction_deg = a.num("direction", 0.0);
    sc.line_m = a.num("line", 30.0);
    sc.segments = static_cast<int>(a.integer_in("segments", 30, 1, 5000));
    sc.line_material = a.str("material", "dyneema");
    sc.line_diameter_m = a.num("diameter", 0.8) * 1e-3;
    sc.seconds = a.num("seconds", 30.0);
    sc.walk_m_s = a.num("walk", 0.0);
    sc.walk_after_s = a.num("walk-after", 0.0);
    sc.reel_m_s = a.num("reel", 0.0);
    sc.seed = static_cast<std::uint64_t>(a.integer_at_least("seed", 1, 0));
    sc.substeps = static_cast<int>(a.integer_in("substeps", 1, 1, 64));
    csv_path = a.str("csv", "");
    svg_path = a.str("svg", "");
    if (!csv_path.empty()) require_writable("csv", csv_path);
    if (!svg_path.empty()) require_writable("svg", svg_path);
    if (csv_path == "-" && svg_path == "-") throw UsageError("--csv - and --svg -: only one can go to standard output");
    if (json && (csv_path == "-" || svg_path == "-"))
      throw UsageError("--json and '-' both write to standard output: give the file a name");
    json = a.has("json");
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka fly: %s\n", e.what());
    return 2;
  } catch (const AssetError& e) {
    std::fprintf(stderr, "kenka fly: bad kite or arena file: %s\n", e.what());
    return 2;
  }

  Flight flight;
  try {
    flight = make_flight(sc, AeroTable::load(asset_dir() + "/aero/flat_kite.aero"));
    if (!turns.empty()) {
      if (!sc.arena) throw UsageError("--turn needs --arena (the uniform wind does not turn)");
      flight.model.wind.schedule = parse_turns(turns, sc.wind_m_s, flight.state.wind.time_s);
    }
  } catch (const AssetError& e) {
    std::fprintf(stderr, "kenka fly: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "kenka fly: %s\n", e.what());
    return 2;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "kenka fly: %s\n", e.what());
    return 2;
  }

  std::ostringstream csv;
  if (!csv_path.empty()) {
    csv << "t_s,kite_x_m,kite_y_m,kite_z_m,kite_vx_m_s,kite_vy_m_s,kite_vz_m_s,hand_x_m,hand_y_m,hand_z_m,"
           "q_w,q_x,q_y,q_z,w_body_x_rad_s,w_body_y_rad_s,w_body_z_rad_s,elevation_deg,angle_of_attack_deg,hand_"
           "tension_n,max_strain,line_m\n";
    csv.precision(9);
  }
  const bool progress = ::isatty(2) && !json;
  const auto total = static_cast<long long>(sc.seconds / flight.model.dt_s);
  long long done = 0;
  std::vector<FlightSample> samples;
  const FlightSummary s = run_flight(sc, flight, [&](const FlightSample& p) {
    if (!svg_path.empty()) samples.push_back(p);
    if (!csv_path.empty()) {
      csv << p.t_s << ',' << p.kite_x.x() << ',' << p.kite_x.y() << ',' << p.kite_x.z() << ',' << p.kite_v.x() << ','
          << p.kite_v.y() << ',' << p.kite_v.z() << ',' << p.hand.x() << ',' << p.hand.y() << ',' << p.hand.z() << ','
          << p.q.w() << ',' << p.q.x() << ',' << p.q.y() << ',' << p.q.z() << ',' << p.w_body.x() << ',' << p.w_body.y()
          << ',' << p.w_body.z() << ',' << p.elevation_deg << ',' << p.angle_of_attack_deg << ',' << p.hand_tension_n
          << ',' << p.max_strain << ',' << p.line_m << '\n';
    }
    if (progress && (++done % 1200 == 0)) {
      std::fprintf(stderr, "\rflying: %5.1f / %.1f s simulated (%3lld%%)", p.t_s, sc.seconds, 100 * done / total);
    }
  });
  if (progress && done >= 1200) std::fputs("\r\033[K", stderr);

  try {
    if (!csv_path.empty()) write_file_atomically(csv_path, csv.str());
    if (!svg_path.empty()) {
      char title[160];
      std::snprintf(title, sizeof title, "kenka fly: %s, %g m/s wind, %g m line, %g s", sc.design.name.c_str(),
                    sc.wind_m_s, sc.line_m, sc.seconds);
      write_file_atomically(svg_path, flight_svg(title, samples, flight));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kenka fly: %s\n", e.what());
    return 1;
  }

  char hash[32];
  std::snprintf(hash, sizeof hash, "%016" PRIx64, s.state_hash);
  // With the CSV or the SVG on standard output, the summary goes to standard error.
  std::FILE* report = csv_path == "-" || svg_path == "-" ? stderr : stdout;
  if (json) {
    print_json({{"kite", sc.design.name},
                {"wind_m_s", sc.wind_m_s},
                {"line_m", sc.line_m},
                {"segments", sc.segments},
                {"seconds", sc.seconds},
                {"walk_m_s", sc.walk_m_s},
                {"elevation_deg", s.elevation_deg},
                {"height_m", s.height_m},
                {"angle_of_attack_deg", s.angle_of_attack_deg},
                {"hand_tension_n", s.hand_tension_n},
                {"max_strain", s.max_strain},
                {"down", s.down},
                {"down_why", s.down_why},
                {"max_height_last_5s_m", s.max_height_last_5s_m},
                {"settled", s.settled},
                {"max_rate_last_2s_rad_s", s.max_rate_last_2s},
                {"line_out_m", flight.state.fliers[0].line.length_m()},
                {"ticks", s.ticks},
                {"state_hash", hex16(s.state_hash)},
                {"errors", s.errors.size()}});
  } else {
    std::fprintf(report, "kite %s, %g m/s wind, %g m line in %d segments, %g s%s\n", sc.design.name.c_str(),
                 sc.wind_m_s, sc.line_m, sc.segments, sc.seconds,
                 sc.walk_m_s > 0 ? (", walking back at " + fmt("%g", sc.walk_m_s) + " m/s").c_str() : "");
    std::fprintf(report, "  elevation        %8.2f deg (seen from the hand)\n", s.elevation_deg);
    std::fprintf(report, "  height           %8.2f m\n", s.height_m);
    std::fprintf(report, "  angle of attack  %8.2f deg\n", s.angle_of_attack_deg);
    std::fprintf(report, "  tension at hand  %8.3f N\n", s.hand_tension_n);
    std::fprintf(report, "  max line strain  %8.2e\n", s.max_strain);
    if (sc.reel_m_s != 0.0)
      std::fprintf(report, "  line out         %8.2f m\n", flight.state.fliers[0].line.length_m());
    if (s.down) std::fprintf(report, "  down             %8s (%s)\n", "yes", s.down_why.c_str());
    std::fprintf(report, "  settled          %8s (max attitude rate over the last 2 s: %.3g rad/s)\n",
                 s.settled ? "yes" : "no", s.max_rate_last_2s);
    std::fprintf(report, "  state hash       %s\n", hash);
  }
  for (const auto& e : s.errors) std::fprintf(stderr, "kenka fly: %s\n", e.c_str());
  return s.errors.empty() ? 0 : 1;
}

}  // namespace kenka::cli
