#include "kenka/match.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "io/regular_file.hpp"
#include "io/text_file.hpp"
#include "kenka/asset_error.hpp"
#include "kenka/design_rules.hpp"
#include "kenka/kite_design.hpp"
#include "kenka/line_material.hpp"
#include "platform/fnv1a.hpp"

namespace kenka {

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

}  // namespace

Match make_match(const MatchConfig& c, const AeroTable& aero) {
  const int n = static_cast<int>(c.players.size());
  require(n >= kMinPlayers && n <= kMaxPlayers, "a match needs 2 to 16 players, got " + std::to_string(n));
  require(std::isfinite(c.rules.match_s) && c.rules.match_s > 0.0 && c.rules.match_s <= 3600.0,
          "the match length must be in (0, 3600] s");
  require(c.wind_hz >= 1 && c.wind_hz <= 120, "the wind rate must be 1 to 120 Hz");
  if (c.grid_cells != Eigen::Vector3i::Zero()) {
    // The grid's x sets the cell (cubic cells over the arena): held to the arena file's own
    // bounds, 4 cells each way at least and 4 million in all (a `grid 4096 4096 4096` asked
    // for 69 billion).
    require(c.grid_cells.x() > 0, "the wind grid's cells across x must be positive");
    const Vec3 cells = c.arena.size_m / (c.arena.size_m.x() / c.grid_cells.x());
    require(cells.minCoeff() >= 4.0 && cells.prod() <= 4.0e6,
            "the wind grid must have 4 cells each way at least and 4 million in all");
  }
  Match m;
  m.config = c;
  const double a = c.wind_direction_deg / kDegPerRad;
  const Vec2 downwind(std::cos(a), std::sin(a)), across(-std::sin(a), std::cos(a));
  // A row across the wind through the spawn area's centre, 4 m apart at least (two arms'
  // lengths and a kite's span between neighbours).
  const Arena& arena = c.arena;
  const Vec2 centre = arena.spawn_centre();
  const double width = std::abs((arena.spawn_hi - arena.spawn_lo).dot(across.cwiseAbs()));
  const double spacing = std::max(4.0, width / n);
  std::vector<Vec2> stands;
  for (int i = 0; i < n; ++i) stands.push_back(centre + (i - 0.5 * (n - 1)) * spacing * across);
  const Vec2 size(arena.size_m.x(), arena.size_m.y());
  for (const Vec2& p : stands) {
    require((p.array() > 1.0).all() && (p.array() < size.array() - 1.0).all(),
            "the arena's spawn area is too narrow for " + std::to_string(n) + " players 4 m apart");
  }
  Flight f;
  for (int i = 0; i < n; ++i) {
    const PlayerConfig& p = c.players[i];
    require(p.line.abrasiveness >= 0.0 && p.line.abrasiveness <= 1.0,
            "player " + std::to_string(i + 1) + ": abrasiveness must be 0 (plain) to 1 (glass-coated)");
    require(p.line.length_m >= 5.0 && p.line.length_m <= 500.0,
            "player " + std::to_string(i + 1) + ": the line must be 5 to 500 m");
    FlyScenario s;
    // The design from the text the match carries; read once from the asset folder where it
    // carries none, and kept, so that a replay or an announcement holds what was flown.
    if (p.kite_text.empty()) {
      const std::string path = resolve_kite_path(p.kite);
      m.config.players[i].kite_text = detail::read_text_file(path, detail::kMaxKiteFileBytes, "a kite file");
      s.design = parse_kite_design(m.config.players[i].kite_text, path);
      if (!s.design.texture.empty() && p.texture_png.empty()) {
        // Its picture too, once, within the limits a match holds every picture to.
        const std::string png_path = (std::filesystem::path(path).parent_path() / s.design.texture).string();
        detail::FileBytes png = detail::read_regular_file(png_path, 64u << 20, "a sail's picture");
        if (!png.error.empty()) throw AssetError(path + ": its texture: " + png.error);
        if (const std::string why = texture_problem(png.bytes); !why.empty())
          throw AssetError(path + ": its texture " + png_path + ": " + why);
        m.config.players[i].texture_fnv = fnv1a(png.bytes);
        m.config.players[i].texture_png = std::move(png.bytes);
      }
    } else {
      s.design = parse_kite_design(p.kite_text, p.kite);
    }
    if (!m.config.players[i].texture_png.empty())
      m.config.players[i].texture_fnv = fnv1a(m.config.players[i].texture_png);
    s.wind_m_s = c.wind_m_s;
    s.wind_direction_deg = c.wind_direction_deg;
    s.line_m = p.line.length_m;
    s.segments = p.line.segments;
    s.line_material = p.line.material;
    s.line_diameter_m = p.line.diameter_m;
    s.seed = c.seed * 1000003ull + static_cast<std::uint64_t>(i) + 1;
    s.hand_height_m = PlayerModel{}.shoulder_height_m;
    s.substeps = c.substeps;
    s.dt_s = c.dt_s;
    s.arena = arena;
    s.stand_m = stands[i];
    s.gustiness = c.gustiness;
    s.wind_spinup_s = c.wind_spinup_s;
    if (i == 0) {
      if (c.grid_cells.x() > 0) s.arena->cell_m = arena.size_m.x() / c.grid_cells.x();
      f = make_flight(s, aero);  // the world: wind grid (spun up), ground
      f.model.wind.inflow.gust_seed = c.seed;
    } else {
      add_flier(s, f);
    }
    FlierModel& fm = f.model.fliers.back();
    fm.line_abrasiveness = p.line.abrasiveness;
    PlayerModel pm;
    pm.name = p.name.empty() ? "player " + std::to_string(i + 1) : p.name;
    pm.team = p.team;
    pm.home_m = stands[i];
    f.model.ground_players.players.push_back(pm);
    PlayerState ps;
    ps.x = stands[i];
    f.state.players.push_back(ps);
  }
  f.model.wind.schedule = c.schedule;
  f.model.wind.solver.divergence_tolerance = kMatchWindDivergence;
  f.model.wind.ticks_per_step = std::max(1, static_cast<int>(std::lround(1.0 / (c.dt_s * c.wind_hz))));
  f.model.contacts.enabled = true;
  f.model.ground_players.enabled = true;
  f.model.ground_players.lo = Vec2::Zero();
  f.model.ground_players.hi = size;
  for (const auto& b : arena.buildings) f.model.ground_players.obstacles.push_back({b.lo, b.hi});
  f.model.rules = c.rules;
  f.model.rules.enabled = true;
  m.model = std::move(f.model);
  m.state = std::move(f.state);
  return m;
}

MatchConfig standard_match(int players, std::uint64_t seed) {
  MatchConfig c;
  c.arena = load_arena(resolve_arena_path("meadow"));
  c.grid_cells = Eigen::Vector3i(64, 32, 64);
  c.wind_hz = 30;
  c.seed = seed;
  static const char* kites[4] = {"rectangle", "diamond", "yakko", "rokkaku"};
  for (int i = 0; i < players; ++i) {
    PlayerConfig p;
    p.kite = kites[i % 4];
    p.line.length_m = 100.0;
    p.line.segments = 100;
    p.bot = i % 2 == 0 ? "fighter" : "flier";
    c.players.push_back(p);
  }
  return c;
}

}  // namespace kenka
