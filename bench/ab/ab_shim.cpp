// One build of the core behind a C interface, so that bench/ab-match.sh can load two builds into
// one process (each its own shared object, its symbols kept to itself) and step their standard
// matches (or flights, or the match's wind alone) in turn.
#include <cstdint>

#include "kenka/arena.hpp"
#include "kenka/bots.hpp"
#include "kenka/match.hpp"
#include "kenka/scenario.hpp"
#include "kenka/wind_grid.hpp"

namespace {

struct Run {
  kenka::Match match;
  std::vector<kenka::BotKind> kinds;
  kenka::BotSettings settings;
};

// A build's step in the match's (or flight's) own workspace where it holds one (StepWorkspace),
// else the step of the builds before it, which kept their scratch per thread.
template <class M>
void step_in_place(M& m, const kenka::Inputs& in) {
  if constexpr (requires { m.workspace; }) {
    kenka::step(m.model, m.state, in, m.workspace);
  } else {
    kenka::step(m.model, m.state, in);
  }
}

// kenka fly's flight (BM_FlyOneSimulatedSecond's): the rectangle on 100 m of line in 200
// segments, 6 m/s, one substep a tick; 20 s of launch first.
struct FlightRun {
  kenka::FlyScenario scenario;
  kenka::Flight flight;
};

// The standard match's wind alone (the meadow at the match's grid and tolerance, one thread):
// 30 steps a simulated second.
struct WindRun {
  kenka::WindModel wind;
  kenka::WindGridState state;
#if __has_include("kenka/wind_workspace.hpp")
  kenka::WindWorkspace workspace;
  void step(double dt_s) {
    kenka::wind_step(wind.grid, state, wind.inflow, dt_s, wind.solver, workspace);
  }
#else
  void step(double dt_s) {
    kenka::wind_step(wind.grid, state, wind.inflow, dt_s, wind.solver);
  }
#endif
};

}  // namespace

extern "C" {

// The standard match of issue #4 (BM_StandardMatchFirstMinute's), on one thread, the wind in place.
void* kenka_ab_make(int players) {
  static const kenka::AeroTable aero = kenka::AeroTable::load(kenka::asset_dir() + "/aero/flat_kite.aero");
  kenka::MatchConfig config = kenka::standard_match(players, 1);
  config.rules.match_s = 3600.0;
  auto* run = new Run{kenka::make_match(config, aero), {}, {}};
  run->match.model.wind.solver.threads = 1;
  run->match.model.wind.run_ahead = false;
  for (const auto& p : config.players) {
    kenka::BotKind kind;
    kenka::parse_bot_kind(p.bot, kind);
    run->kinds.push_back(kind);
  }
  return run;
}

// One simulated second: 120 ticks, the bots' inputs included.
void kenka_ab_second(void* handle) {
  auto* run = static_cast<Run*>(handle);
  for (int t = 0; t < 120; ++t) {
    kenka::Inputs in;
    for (std::size_t i = 0; i < run->kinds.size(); ++i) {
      in.players.push_back(
          kenka::bot_input(run->kinds[i], run->match.model, run->match.state, static_cast<int>(i), run->settings));
    }
    step_in_place(run->match, in);
  }
}

std::uint64_t kenka_ab_hash(void* handle) {
  return kenka::state_hash(static_cast<Run*>(handle)->match.state);
}

void* kenka_ab_flight_make() {
  static const kenka::AeroTable aero = kenka::AeroTable::load(kenka::asset_dir() + "/aero/flat_kite.aero");
  kenka::FlyScenario sc;
  sc.design = kenka::load_kite_design(kenka::asset_dir() + "/kites/rectangle.kite");
  sc.line_m = 100.0;
  sc.segments = 200;
  sc.wind_m_s = 6.0;
  auto* run = new FlightRun{sc, kenka::make_flight(sc, aero)};
  for (int t = 0; t < 20 * 120; ++t)
    step_in_place(run->flight, kenka::fly_inputs(sc, run->flight, run->flight.state.tick));
  return run;
}

void kenka_ab_flight_second(void* handle) {
  auto* run = static_cast<FlightRun*>(handle);
  for (int t = 0; t < 120; ++t) {
    step_in_place(run->flight, kenka::fly_inputs(run->scenario, run->flight, run->flight.state.tick));
  }
}

std::uint64_t kenka_ab_flight_hash(void* handle) {
  return kenka::state_hash(static_cast<FlightRun*>(handle)->flight.state);
}

void* kenka_ab_wind_make() {
  static const kenka::AeroTable aero = kenka::AeroTable::load(kenka::asset_dir() + "/aero/flat_kite.aero");
  kenka::MatchConfig config = kenka::standard_match(2, 1);
  const kenka::Match m = kenka::make_match(config, aero);
  auto* run = new WindRun{m.model.wind, m.state.wind};
  run->wind.solver.threads = 1;
  run->wind.solver.measure_divergence = false;
  return run;
}

void kenka_ab_wind_second(void* handle) {
  auto* run = static_cast<WindRun*>(handle);
  for (int k = 0; k < 30; ++k) run->step(1.0 / 30.0);
}

std::uint64_t kenka_ab_wind_hash(void* handle) {
  return kenka::wind_state_hash(static_cast<WindRun*>(handle)->state);
}
}
