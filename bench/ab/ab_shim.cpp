// One build of the core behind a C interface, so that bench/ab-match.sh can load two builds into
// one process (each its own shared object, its symbols kept to itself) and step their standard
// matches in turn.
#include <cstdint>

#include "kenka/bots.hpp"
#include "kenka/match.hpp"

namespace {

struct Run {
  kenka::Match match;
  std::vector<kenka::BotKind> kinds;
  kenka::BotSettings settings;
};

// A build's step in the match's own workspace where its Match holds one (StepWorkspace), else
// the step of the builds before it, which kept their scratch per thread.
template <class M>
void step_in_place(M& m, const kenka::Inputs& in) {
  if constexpr (requires { m.workspace; }) {
    kenka::step(m.model, m.state, in, m.workspace);
  } else {
    kenka::step(m.model, m.state, in);
  }
}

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
}
