#include "kenka/scenario.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "kenka/line_material.hpp"
#include "kenka/rng.hpp"
#include "step/step_scratch.hpp"

#ifndef KENKA_ASSET_DIR
#define KENKA_ASSET_DIR "assets"
#endif

namespace kenka {

namespace {

// The asset folder beside the running program, found once: a moved clone or an installed
// program finds its own assets, not the build machine's (a folder counts where it holds
// aero/flat_kite.aero, which every command reads).
const std::string& assets_beside_program() {
  static const std::string dir = [] {
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) return std::string();
    for (const std::filesystem::path& d : {exe.parent_path().parent_path() / "share" / "kenka" / "assets",
                                           exe.parent_path().parent_path().parent_path() / "assets"}) {
      if (std::filesystem::is_regular_file(d / "aero" / "flat_kite.aero", ec)) return d.string();
    }
    return std::string();
  }();
  return dir;
}

}  // namespace

std::string asset_dir() {
  if (const char* env = std::getenv("KENKA_ASSETS"); env != nullptr && *env != '\0') return env;
  if (const std::string& beside = assets_beside_program(); !beside.empty()) return beside;
  return KENKA_ASSET_DIR;
}

std::string resolve_kite_path(const std::string& name) {
  if (name.find('/') != std::string::npos || std::filesystem::exists(name)) return name;
  return asset_dir() + "/kites/" + name + ".kite";
}

bool is_asset_name(const std::string& name) {
  if (name.empty() || name.size() > 64 || name[0] == '.') return false;
  for (unsigned char c : name) {
    if (!std::isalnum(c) && c != '.' && c != '_' && c != '-') return false;
  }
  return true;
}

std::string asset_path(const std::string& folder, const std::string& name, const std::string& extension) {
  return asset_dir() + "/" + folder + "/" + name + extension;
}

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

Vec3 wind_direction(const FlyScenario& s) {
  const double a = s.wind_direction_deg / kDegPerRad;
  return Vec3(std::cos(a), std::sin(a), 0.0);
}

// The test rigs' kite: the design without its tails, on the given line.
FlyScenario tailless(const KiteDesign& kite, double wind_m_s, double line_m, int segments, const std::string& material,
                     double diameter_m) {
  FlyScenario sc;
  sc.design = kite;
  sc.design.tails.clear();
  sc.wind_m_s = wind_m_s;
  sc.line_m = line_m;
  sc.segments = segments;
  sc.line_material = material;
  sc.line_diameter_m = diameter_m;
  return sc;
}

}  // namespace

void add_flier(const FlyScenario& s, Flight& f) {
  const LineMaterialSpec* mat = find_line_material(s.line_material);
  require(mat != nullptr, "unknown line material '" + s.line_material + "' (polyester, nylon, dyneema)");
  const Vec3 wdir = wind_direction(s);
  FlierModel fm;
  fm.kite = build_kite_model(s.design);
  fm.line = make_line_material(*mat, s.line_diameter_m);
  for (const auto& t : fm.kite.tails) fm.tails.push_back(make_tail_material(t.width_m, t.density_kg_m2));
  fm.segment_m = s.line_m / s.segments;
  fm.max_line_m = std::max(1000.0, s.line_m);
  f.model.fliers.push_back(fm);

  FlierState fs;
  fs.hand = hand_start(s);
  const double elev = s.launch_elevation_deg / kDegPerRad;
  const Vec3 up(0.0, 0.0, 1.0);
  const Vec3 line_dir = std::cos(elev) * wdir + std::sin(elev) * up;
  const Vec3 bridle = fs.hand + s.line_m * line_dir;
  // Sail at launch_pitch to the wind, nose (body y) upwind and up, back (body z) downwind.
  const double a = s.launch_pitch_deg / kDegPerRad;
  const Vec3 ey = -std::cos(a) * wdir + std::sin(a) * up;
  const Vec3 ez = std::sin(a) * wdir + std::cos(a) * up;
  Mat3 R;
  R.col(0) = ey.cross(ez);
  R.col(1) = ey;
  R.col(2) = ez;
  Quat q(R);
  if (s.seed != 0) {
    Rng rng(s.seed);
    const double tilt = rng.uniform(-3.0, 3.0) / kDegPerRad;
    q = Quat(Eigen::AngleAxisd(tilt, line_dir)) * q;
  }
  fs.kite.q = q.normalized();
  fs.kite.x = bridle - fs.kite.q * fm.kite.bridle_body;
  fs.line = make_straight_chain(fs.hand, bridle, s.line_m, s.segments);
  fs.reel_material_m = s.line_m;
  for (const auto& t : fm.kite.tails) {
    const Vec3 anchor = fs.kite.x + fs.kite.q * t.anchor_body;
    fs.tails.push_back(make_straight_chain(anchor, anchor + t.length_m * wdir, t.length_m, t.segments));
  }
  f.state.fliers.push_back(std::move(fs));
}

Flight make_flight(const FlyScenario& s, const AeroTable& aero) {
  require(std::isfinite(s.wind_m_s) && s.wind_m_s >= 0.0 && s.wind_m_s <= 60.0, "wind must be between 0 and 60 m/s");
  require(std::isfinite(s.line_m) && s.line_m >= 1.0 && s.line_m <= 1000.0, "line must be 1 to 1000 m");
  require(s.segments >= 1 && s.segments <= 5000, "segments must be 1 to 5000");
  require(std::isfinite(s.seconds) && s.seconds > 0.0 && s.seconds <= 1.0e5, "seconds must be in (0, 100000]");
  require(std::isfinite(s.walk_m_s) && s.walk_m_s >= 0.0 && s.walk_m_s <= 10.0, "walk must be 0 to 10 m/s");
  require(std::isfinite(s.walk_after_s) && s.walk_after_s >= 0.0 && s.walk_after_s <= 1.0e5,
          "walk-after must be 0 to 100000 s");
  // The players' bound (FlierModel::max_reel_m_s): a match refuses a faster reel as input.
  require(std::isfinite(s.reel_m_s) && std::abs(s.reel_m_s) <= FlierModel{}.max_reel_m_s, "reel must be -5 to 5 m/s");
  require(std::isfinite(s.wind_direction_deg) && std::abs(s.wind_direction_deg) <= 360.0,
          "direction must be -360 to 360 degrees");
  require(std::isfinite(s.line_diameter_m) && s.line_diameter_m > 0.0 && s.line_diameter_m <= 0.02,
          "line diameter must be in (0, 20] mm");
  require(s.substeps >= 1 && s.substeps <= 64, "substeps must be 1 to 64");
  require(std::isfinite(s.dt_s) && s.dt_s > 0.0 && s.dt_s <= 0.05, "dt must be in (0, 0.05] s");
  const LineMaterialSpec* mat = find_line_material(s.line_material);
  require(mat != nullptr, "unknown line material '" + s.line_material + "' (polyester, nylon, dyneema)");

  Flight f;
  Model& m = f.model;
  m.aero = aero;
  m.dt_s = s.dt_s;
  m.substeps = s.substeps;
  const Vec3 wdir = wind_direction(s);
  m.wind.velocity_m_s = s.wind_m_s * wdir;

  if (s.arena) {
    require(std::isfinite(s.wind_spinup_s) && s.wind_spinup_s >= 0.0 && s.wind_spinup_s <= 600.0,
            "wind spin-up must be 0 to 600 s");
    m.wind.has_grid = true;
    m.wind.grid = build_arena_grid(*s.arena);
    require(std::isfinite(s.gustiness) && s.gustiness >= 0.0 && s.gustiness <= 0.5, "gustiness must be 0 to 0.5");
    m.wind.inflow = WindInflow{s.wind_m_s, s.wind_direction_deg, s.arena->roughness_m, 10.0};
    m.wind.inflow.gustiness = s.gustiness;
    m.wind.inflow.gust_seed = s.seed;
    f.state.wind = make_wind_state(m.wind.grid, m.wind.inflow);
    if (!s.arena->hills.empty() || !s.arena->terrain.empty()) {
      GroundModel& g = m.ground;
      g.cell_m = s.arena->cell_m;
      g.nx = m.wind.grid.nx;
      g.ny = m.wind.grid.ny;
      for (int j = 0; j <= g.ny; ++j) {
        for (int i = 0; i <= g.nx; ++i) {
          g.height_m.push_back(static_cast<float>(s.arena->ground_height_m(Vec2(i * g.cell_m, j * g.cell_m))));
        }
      }
    }
    const double wind_dt = m.dt_s * m.wind.ticks_per_step;
    const auto spinup = static_cast<int>(std::lround(s.wind_spinup_s / wind_dt));
    WindSolverSettings spinup_solver = m.wind.solver;
    spinup_solver.measure_divergence = false;            // nobody reads it: a pass over the grid a step saved
    WindWorkspace& caches = f.workspace.scratch().wind;  // the flight's own, warm for its steps
    for (int i = 0; i < spinup; ++i) {
      wind_step(m.wind.grid, f.state.wind, m.wind.inflow, wind_dt, spinup_solver, caches);
    }
  }

  add_flier(s, f);
  return f;
}

HangingFlight make_hanging_line(const HangingLine& spec, const KiteDesign& kite, const AeroTable& aero) {
  require(spec.span_m > 0.0 && spec.span_m <= spec.length_m, "the span must be positive and no longer than the line");
  HangingFlight h;
  FlyScenario& sc = h.scenario;
  sc = tailless(kite, 0.0, spec.length_m, spec.segments, spec.material, spec.diameter_m);
  sc.hand_height_m = spec.height_m;
  sc.launch_elevation_deg = 0.0;
  sc.dt_s = spec.dt_s;
  sc.substeps = spec.substeps;
  h.flight = make_flight(sc, aero);
  h.flight.model.fliers[0].kite_held = true;
  FlierState& s = h.flight.state.fliers[0];
  const Vec3 bridle = s.hand + Vec3(spec.span_m, 0.0, 0.0);
  s.kite.x += bridle - bridle_world(h.flight.model.fliers[0], s.kite);
  for (int j = 0; j <= spec.segments; ++j) {
    s.line.x[j] = s.hand + (bridle - s.hand) * (static_cast<double>(j) / spec.segments);
  }
  return h;
}

Flight make_crossed_lines(const CrossedLines& spec, const KiteDesign& kite, const AeroTable& aero) {
  require(spec.span_m > 0.0 && spec.length_a_m >= spec.span_m && spec.length_b_m >= spec.span_m,
          "the lines must be at least as long as the span");
  HangingLine a;
  a.length_m = spec.length_a_m;
  a.span_m = spec.span_m;
  a.segments = spec.segments;
  a.height_m = spec.height_m;
  a.material = spec.material;
  a.diameter_m = spec.diameter_a_m;
  HangingLine b = a;
  b.length_m = spec.length_b_m;
  b.diameter_m = spec.diameter_b_m;
  b.height_m = spec.height_m + spec.b_above_m;
  Flight f = make_hanging_line(a, kite, aero).flight;
  Flight g = make_hanging_line(b, kite, aero).flight;
  // b turned to run along +y, crossing a at the middle of both spans.
  const Vec3 pivot(0.0, 0.0, 0.0), shift(0.5 * spec.span_m, -0.5 * spec.span_m, 0.0);
  const Quat turn(Eigen::AngleAxisd(0.5 * kPi, Vec3::UnitZ()));
  FlierState fb = g.state.fliers[0];
  auto move = [&](Vec3& p) { p = turn * (p - pivot) + shift; };
  for (auto& x : fb.line.x) move(x);
  move(fb.hand);
  move(fb.kite.x);
  fb.kite.q = turn * fb.kite.q;
  for (auto& t : fb.tails) {
    for (auto& x : t.x) move(x);
  }
  f.model.fliers.push_back(g.model.fliers[0]);
  f.state.fliers.push_back(fb);
  f.model.fliers[0].line_abrasiveness = spec.abrasiveness_a;
  f.model.fliers[1].line_abrasiveness = spec.abrasiveness_b;
  f.model.contacts.enabled = true;
  return f;
}

Flight make_sawing_lines(const SawingLines& spec, const KiteDesign& kite, const AeroTable& aero) {
  require(spec.cross_at_m > 1.0 && spec.cross_at_m < spec.line_b_m - 1.0, "the crossing must be on line b");
  require(spec.span_a_m > 0.0 && spec.slack_a >= 0.0, "line a needs a span and no negative slack");
  require(std::isfinite(spec.settle_s) && spec.settle_s >= 0.0 && spec.settle_s <= 600.0, "settle for 0 to 600 s");
  require(std::isfinite(spec.press_m) && spec.press_m >= 0.0 && spec.press_m < spec.cross_at_m,
          "press a 0 m or more into b");
  FlyScenario b = tailless(kite, spec.wind_m_s, spec.line_b_m, spec.segments_b, spec.material, spec.diameter_b_m);
  b.wind_direction_deg = 90.0;
  b.seconds = spec.settle_s;
  b.substeps = spec.substeps;
  Flight f = make_flight(b, aero);
  for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(std::lround(spec.settle_s / f.model.dt_s)); ++k) {
    step(f.model, f.state, fly_inputs(b, f, k), f.workspace);
  }
  // Where b's line passes the crossing, and which way is up across it.
  const ChainState& lb = f.state.fliers[0].line;
  const double s_m = f.state.fliers[0].reel_material_m - spec.cross_at_m;
  int seg = 0;
  while (seg + 1 < lb.segments() && lb.material_m[seg + 1] > s_m) ++seg;
  const double t = (lb.material_m[seg] - s_m) / std::max(lb.material_m[seg] - lb.material_m[seg + 1], 1e-12);
  const Vec3 at = lb.x[seg] + std::clamp(t, 0.0, 1.0) * (lb.x[seg + 1] - lb.x[seg]);
  // a lies along x; it is pressed across b, along the normal of both that points up.
  const Vec3 up = Vec3::UnitX().cross((lb.x[seg + 1] - lb.x[seg]).normalized()).normalized();

  HangingLine a;
  a.span_m = spec.span_a_m;
  a.length_m = spec.span_a_m * (1.0 + spec.slack_a);
  a.segments = spec.segments_a;
  a.material = spec.material;
  a.diameter_m = spec.diameter_a_m;
  a.height_m = 0.0;
  Flight g = make_hanging_line(a, kite, aero).flight;
  FlierState fa = g.state.fliers[0];
  const Vec3 shift =
      at + Vec3(-0.5 * spec.span_a_m, 0.0, 0.0) + (0.5 * (spec.diameter_a_m + spec.diameter_b_m) + 0.02) * up - fa.hand;
  for (auto& x : fa.line.x) x += shift;
  fa.hand += shift;
  fa.kite.x += shift;
  // a first, so that its flier index is 0 as in CrossedLines.
  f.model.fliers.insert(f.model.fliers.begin(), g.model.fliers[0]);
  f.state.fliers.insert(f.state.fliers.begin(), fa);
  f.model.contacts.enabled = true;
  // The press, with both lines plain and the wear it made forgotten.
  const Vec3 hand_a = f.state.fliers[0].hand, hand_b = f.state.fliers[1].hand;
  const auto press_ticks = static_cast<int>(std::lround(1.0 / f.model.dt_s));
  Vec3 moved = Vec3::Zero();
  for (int k = 0; k < 2 * press_ticks; ++k) {
    const Vec3 down = -spec.press_m * std::min(1.0, static_cast<double>(k + 1) / press_ticks) * up;
    f.state.fliers[0].kite.x += down - moved;
    moved = down;
    Inputs in;
    in.fliers.push_back({hand_a + down, 0.0});
    in.fliers.push_back({hand_b, 0.0});
    step(f.model, f.state, in, f.workspace);
  }
  for (FlierState& fs : f.state.fliers) fs.wear.clear();
  f.model.fliers[0].line_abrasiveness = spec.abrasiveness_a;
  f.model.fliers[1].line_abrasiveness = spec.abrasiveness_b;
  return f;
}

Vec3 hand_start(const FlyScenario& s) {
  if (!s.arena) return Vec3(0.0, 0.0, s.hand_height_m);
  const Vec2 c = s.stand_m ? *s.stand_m : s.arena->spawn_centre();
  return Vec3(c.x(), c.y(), s.arena->ground_height_m(c) + s.hand_height_m);
}

Inputs fly_inputs(const FlyScenario& s, const Flight& f, std::uint64_t tick) {
  const double t_end = static_cast<double>(tick + 1) * f.model.dt_s;
  const double walked = s.walk_m_s * std::max(0.0, t_end - s.walk_after_s);
  Inputs in;
  in.fliers.push_back({hand_start(s) - walked * wind_direction(s), s.reel_m_s});
  return in;
}

FlightSample sample_flight(const Flight& f) {
  const FlierState& fs = f.state.fliers[0];
  return {static_cast<double>(f.state.tick) * f.model.dt_s,
          fs.kite.x,
          fs.kite.v,
          fs.kite.q,
          fs.kite.w_body,
          fs.hand,
          elevation_deg(fs),
          fs.kite.angle_of_attack_deg,
          hand_tension_n(fs),
          max_strain(fs.line),
          fs.line.length_m()};
}

namespace {

// A kite is down when it stayed under 2 m for the last 5 s (issue #35), or when its sail
// touches the ground: a corner within 2 cm of it (the ground's contact leaves it on the surface).
constexpr double kDownHeight_m = 2.0;
constexpr double kDownWindow_s = 5.0;
constexpr double kOnGround_m = 0.02;

double height_above_ground(const Flight& f) {
  const Vec3& x = f.state.fliers[0].kite.x;
  return x.z() - f.model.ground.height_at(x.x(), x.y());
}

bool sail_on_ground(const Flight& f) {
  const KiteBodyState& k = f.state.fliers[0].kite;
  const Mat3 R = k.q.toRotationMatrix();
  for (const Vec3& corner : f.model.fliers[0].kite.outline_body) {
    const Vec3 p = k.x + R * corner;
    if (p.z() - f.model.ground.height_at(p.x(), p.y()) < kOnGround_m) return true;
  }
  return false;
}

}  // namespace

FlightSummary run_flight(const FlyScenario& s, Flight& f, const std::function<void(const FlightSample&)>& on_sample) {
  FlightSummary out;
  const auto ticks = static_cast<std::uint64_t>(std::llround(s.seconds / f.model.dt_s));
  const auto window = static_cast<std::uint64_t>(std::llround(2.0 / f.model.dt_s));
  const auto down_window = static_cast<std::uint64_t>(std::llround(kDownWindow_s / f.model.dt_s));
  double rate = 0.0, speed = 0.0, high = 0.0;
  for (std::uint64_t i = 0; i < ticks; ++i) {
    const StepReport r = step(f.model, f.state, fly_inputs(s, f, f.state.tick), f.workspace);
    out.rejected_inputs += r.rejected_inputs;
    out.max_strain = std::max(out.max_strain, r.max_line_strain);
    for (const auto& e : r.errors) out.errors.push_back(e);
    if (!r.ok()) break;
    const FlightSample smp = sample_flight(f);
    if (on_sample) on_sample(smp);
    if (i + window >= ticks) {
      rate = std::max(rate, smp.w_body.norm());
      // Walking moves the hand; settling is judged relative to it.
      speed = std::max(speed, (smp.kite_v - f.state.fliers[0].hand_v).norm());
    }
    if (i + down_window >= ticks) high = std::max(high, height_above_ground(f));
  }
  const FlightSample last = sample_flight(f);
  out.elevation_deg = last.elevation_deg;
  out.height_m = last.kite_x.z();
  out.angle_of_attack_deg = last.angle_of_attack_deg;
  out.hand_tension_n = last.hand_tension_n;
  out.max_rate_last_2s = rate;
  out.max_height_last_5s_m = high;
  if (sail_on_ground(f)) {
    out.down_why = "the sail rests on the ground";
  } else if (high < kDownHeight_m) {
    out.down_why = "under " + std::to_string(static_cast<int>(kDownHeight_m)) + " m for the last " +
                   std::to_string(static_cast<int>(kDownWindow_s)) + " s";
  }
  out.down = !out.down_why.empty();
  out.settled = out.errors.empty() && rate < 0.05 && speed < 0.1 && !out.down;
  out.state_hash = state_hash(f.state);
  out.ticks = f.state.tick;
  return out;
}

}  // namespace kenka
