// Shared helpers for the core tests: assets, flights, and a step that fails the test on any
// engine error.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "kenka/aero_table.hpp"
#include "kenka/kite_design.hpp"
#include "kenka/match.hpp"
#include "kenka/scenario.hpp"
#include "kenka/world.hpp"

namespace kenka::test {

inline std::string asset(const std::string& rel) {
  return std::string(KENKA_TEST_ASSET_DIR) + "/" + rel;
}

inline const AeroTable& aero() {
  static const AeroTable table = AeroTable::load(asset("aero/flat_kite.aero"));
  return table;
}

inline KiteDesign design(const std::string& name) {
  return load_kite_design(asset("kites/" + name + ".kite"));
}

// The line's strain bound (issue #2): every test holds the line within 1 % of its length.
constexpr double kMaxLineStrain = 0.01;

// Steps the flight `ticks` times with the scenario's inputs; an engine error or a line
// stretched beyond the bound fails the test. Returns the largest line strain seen.
inline double fly_ticks(const FlyScenario& sc, Flight& f, std::uint64_t ticks) {
  double worst = 0.0;
  for (std::uint64_t i = 0; i < ticks; ++i) {
    const StepReport r = step(f.model, f.state, fly_inputs(sc, f, f.state.tick), f.workspace);
    EXPECT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors.front());
    if (!r.ok()) break;
    EXPECT_LT(r.max_line_strain, kMaxLineStrain) << "at tick " << f.state.tick;
    if (r.max_line_strain >= kMaxLineStrain) break;
    worst = std::max(worst, r.max_line_strain);
  }
  return worst;
}

// A short match between bots on 20 m lines of full manja, over `arena` with its wind spun up
// `spinup_s` first: the replay, state-check and arena tests' match.
inline MatchConfig short_match(const std::string& arena, std::initializer_list<const char*> bots, double match_s,
                               double spinup_s = 5.0) {
  MatchConfig c;
  c.arena = load_arena(resolve_arena_path(arena));
  c.wind_spinup_s = spinup_s;
  c.rules.match_s = match_s;
  for (const char* bot : bots) {
    PlayerConfig p;
    p.bot = bot;
    p.line.length_m = 20.0;
    p.line.segments = 20;
    p.line.abrasiveness = 1.0;
    c.players.push_back(p);
  }
  return c;
}

inline std::uint64_t seconds_to_ticks(const Flight& f, double s) {
  return static_cast<std::uint64_t>(s / f.model.dt_s + 0.5);
}

}  // namespace kenka::test
