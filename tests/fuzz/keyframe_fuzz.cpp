// The keyframe decoder and what seek does with a keyframe (issue #34): deserialize_state on the
// bytes of a keyframe's State (docs/replay-format.md, "The State") and the state hash over what
// came back; then, as `kenka replay seek` does, the state checked against a real match's model
// (kenka/state_check.hpp) and, where the check lets it through, stepped once. The step must
// never crash on a state the check passed: that is the promise the check makes (crafted
// keyframes crashed the step four ways before it). The seeds are the keyframes of real
// replays; the replay harness reaches the decoder behind the chunks. A ReplayError is the
// keyframe refused, a correct outcome; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "kenka/aero_table.hpp"
#include "kenka/match.hpp"
#include "kenka/replay.hpp"
#include "kenka/state_check.hpp"
#include "kenka/world.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

// The golden replay's match (pocket, two players on 25 m lines), built once: the model a
// keyframe is checked against and stepped with.
std::unique_ptr<kenka::Match> g_match;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  kenka::fuzz::use_source_assets();
  const kenka::Replay r =
      kenka::read_replay(std::string(KENKA_FUZZ_SOURCE) + "/tests/replays/pocket-fighter-flier.kenkarpl");
  std::string arena;
  const kenka::AeroTable aero = kenka::AeroTable::load(kenka::fuzz::assets() + "/aero/flat_kite.aero");
  g_match =
      std::make_unique<kenka::Match>(kenka::make_match(kenka::config_from_text(r.config_text, "golden", arena), aero));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  kenka::State s;
  try {
    s = kenka::deserialize_state(std::string(reinterpret_cast<const char*>(data), size), "keyframe");
  } catch (const kenka::ReplayError& e) {
    kenka::fuzz::note(std::string("keyframe refused: ") + e.what());
    return 0;
  }
  volatile std::uint64_t h = kenka::state_hash(s);
  (void)h;
  const std::string problem = kenka::state_problem(g_match->model, s);
  if (!problem.empty()) {
    kenka::fuzz::note("keyframe read, refused by the state check: " + problem);
    return 0;
  }
  kenka::Inputs in;
  in.players.resize(s.players.size());
  kenka::step(g_match->model, s, in, g_match->workspace);
  kenka::fuzz::note("keyframe read, checked and stepped");
  return 0;
}
