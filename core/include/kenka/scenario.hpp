// Scenarios, each defined once and used by the tests, the benchmarks and `kenka fly`.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "kenka/arena.hpp"
#include "kenka/kite_design.hpp"
#include "kenka/world.hpp"

namespace kenka {

// Where assets live (issue #36): $KENKA_ASSETS if set; else beside the program that runs, as
// `cmake --install` lays it out (<prefix>/bin/kenka, <prefix>/share/kenka/assets) or as the
// build tree has it (build/<preset>/kenka, assets/ two folders up); else the source tree's
// assets/ as compiled in (a test program elsewhere in the build tree).
std::string asset_dir();
// A kite design by file path, or by bare name ("rectangle" -> <assets>/kites/rectangle.kite).
std::string resolve_kite_path(const std::string& name_or_path);
// An asset's name as a replay's or a host's config may give it: 1 to 64 of letters, digits,
// '.', '_' and '-', not starting with '.', so that it can only name a file in its folder.
bool is_asset_name(const std::string& name);
// <assets>/<folder>/<name><extension>, for a name that is_asset_name.
std::string asset_path(const std::string& folder, const std::string& name, const std::string& extension);

// One kite flown from a hand held still or walking backwards, in uniform wind.
struct FlyScenario {
  KiteDesign design;
  double wind_m_s = 6.0;
  double wind_direction_deg = 0.0;  // the direction the wind blows toward, from +x
  double line_m = 30.0;
  int segments = 30;
  std::string line_material = "dyneema";
  double line_diameter_m = 0.8e-3;
  double seconds = 30.0;
  double walk_m_s = 0.0;      // backwards (upwind) walking speed of the hand
  double walk_after_s = 0.0;  // when the walk starts
  std::uint64_t seed = 0;     // 0: no launch perturbation; else a seeded tilt of up to 3 deg
  double launch_elevation_deg = 45.0;
  double launch_pitch_deg = 30.0;  // the sail's angle to the wind at launch
  double hand_height_m = 1.0;
  double reel_m_s = 0.0;
  // One substep a tick flies as eight do (tests/core/tension_predictor_test.cpp); matches keep
  // two for their contacts (MatchConfig).
  int substeps = 1;
  double dt_s = 1.0 / 120.0;
  // Over an arena the wind is the grid's (`wind_m_s` then blows at 10 m, the log law below and
  // above), the hand stands at the arena's spawn centre, and the wind runs alone for
  // `wind_spinup_s` first so that the kite meets a developed flow.
  std::optional<Arena> arena;
  double wind_spinup_s = 20.0;
  double gustiness = 0.0;       // over an arena: see WindInflow::gustiness; seeded by `seed`
  std::optional<Vec2> stand_m;  // over an arena: where the flier stands, instead of the spawn centre
};

// Where the hand starts: the origin, or the arena's spawn centre; hand_height_m above the ground.
Vec3 hand_start(const FlyScenario& scenario);

struct Flight {
  Model model;
  State state;
  StepWorkspace workspace;  // what its steps work in; not state (a copy of the flight starts its own)
};

// Builds the model and initial state. Throws std::invalid_argument naming the bad value.
Flight make_flight(const FlyScenario& scenario, const AeroTable& aero);
// Adds one more flier of the scenario (its kite, line and hand) to a flight's world.
void add_flier(const FlyScenario& scenario, Flight& flight);

// The hand's input for the given tick of a fly scenario.
Inputs fly_inputs(const FlyScenario& scenario, const Flight& flight, std::uint64_t tick);

struct FlightSample {
  double t_s;
  Vec3 kite_x;
  Vec3 kite_v;
  Quat q;
  Vec3 w_body;
  Vec3 hand;
  double elevation_deg;
  double angle_of_attack_deg;
  double hand_tension_n;
  double max_strain;
  double line_m;
};

struct FlightSummary {
  double elevation_deg = 0.0;
  double height_m = 0.0;
  double angle_of_attack_deg = 0.0;
  double hand_tension_n = 0.0;
  double max_strain = 0.0;  // over the whole flight
  // Attitude rates below 0.05 rad/s and speed below 0.1 m/s over the last 2 s, and not down.
  bool settled = false;
  // Down: the sail rests on the ground as the flight ends, or the kite stayed under 2 m above
  // the ground over the last 5 s (or all of a shorter flight). A kite lying still on the grass
  // was "settled" before (issue #35). down_why says which, empty when it flies.
  bool down = false;
  std::string down_why;
  double max_height_last_5s_m = 0.0;  // above the ground under the kite
  double max_rate_last_2s = 0.0;
  std::uint64_t state_hash = 0;
  std::uint64_t ticks = 0;
  int rejected_inputs = 0;
  std::vector<std::string> errors;
};

// A line hung between the hand and a held kite's bridle `span_m` apart at the hand's height,
// in still air, nodes starting evenly spaced on the straight chord: for the catenary test and
// the benchmark against Bullet's rope.
struct HangingLine {
  double length_m = 12.0;
  double span_m = 10.0;
  int segments = 48;
  double height_m = 10.0;
  std::string material = "polyester";
  double diameter_m = 3e-3;
  double dt_s = 1.0 / 120.0;
  int substeps = 2;
};
struct HangingFlight {
  FlyScenario scenario;  // its inputs hold the hand still
  Flight flight;
};
HangingFlight make_hanging_line(const HangingLine& spec, const KiteDesign& kite, const AeroTable& aero);

// Two lines crossed at right angles (issue #4's contact and wear tests): each hung between a
// hand and a kite held still (a test rig), line a along +x, line b along +y above it with more
// slack, so that b sags onto a at the middle of both. Contacts are on, there is no wind.
struct CrossedLines {
  double span_m = 10.0;
  double length_a_m = 10.1;  // a little slack: it sags about 0.3 m
  double length_b_m = 10.6;  // more: it drapes over a
  double height_m = 10.0;
  double b_above_m = 0.5;  // b's ends above a's
  int segments = 40;
  std::string material = "polyester";
  double diameter_a_m = 3e-3, diameter_b_m = 3e-3;
  double abrasiveness_a = 1.0, abrasiveness_b = 1.0;
};
Flight make_crossed_lines(const CrossedLines& spec, const KiteDesign& kite, const AeroTable& aero);

// A line pressed across a flying line (issue #4's wear tests): line b flies a kite in uniform
// wind (blowing along +y) from a hand at the origin; line a is hung across it along x between a
// hand and a held kite, just above b's line where b has `cross_at_m` of line below it, then
// pressed `press_m` into it across both lines (its two ends moved over a second, and a second more to
// settle, with wear off), so that b bends under a and presses on it with its kite's pull. The
// tests then let b out through the contact, saw with b's hand, or hold it. Flier 0 is a, 1 is b.
struct SawingLines {
  double wind_m_s = 6.0;
  double line_b_m = 30.0;
  int segments_b = 60;
  double cross_at_m = 12.0;  // along b from its hand
  double span_a_m = 8.0;
  double slack_a = 0.0005;  // a's length over its span, less one: nearly taut
  int segments_a = 40;
  double press_m = 1.0;
  std::string material = "polyester";
  double diameter_a_m = 0.8e-3, diameter_b_m = 0.8e-3;
  double abrasiveness_a = 1.0, abrasiveness_b = 1.0;
  double settle_s = 15.0;  // b flies alone this long first
  // A match's: wear needs finer steps than flight (a's worn fraction after 3 s of this rig's
  // sawing: 0.74, 0.92, 0.95, 0.96 at 1, 2, 4, 8 substeps).
  int substeps = 2;
};
Flight make_sawing_lines(const SawingLines& spec, const KiteDesign& kite, const AeroTable& aero);

// Runs the scenario to the end. `on_sample`, if given, sees every tick.
FlightSummary run_flight(const FlyScenario& scenario, Flight& flight,
                         const std::function<void(const FlightSample&)>& on_sample = {});

FlightSample sample_flight(const Flight& flight);

}  // namespace kenka
