// Where the time of a step goes, for the benchmarks. The core never reads a clock: a benchmark
// gives a workspace a profile with its own clock function (StepWorkspace::set_profile), and
// step() charges the time between its stage boundaries to the stage that just ran. Nothing it
// measures feeds back into the state.
//
// The stages, in the order step() runs them; this enum is their one numbering (step.cpp,
// stages.hpp and docs/architecture.md refer to it):
//   Wind             the shared wind grid's own step (every WindModel::ticks_per_step ticks)
//   Players          inputs validated; the players' bodies walk on the ground and carry the hands
//   Fliers           each flier alone, every substep: hand and reel, spars, forces, integration,
//                    the line's tension predicted, inextensibility (the fast projection)
//   Contacts         the fliers touch: lines, tails and kites, friction, wear, the extra rounds
//   GroundAndFinish  the ground, then velocities and tensions; the retry's checks
//   CutsAndRules     once the tick's tries are done: wear laid, worn lines cut, the rules
#pragma once

#include <array>

namespace kenka {

enum class Stage : int { Wind, Players, Fliers, Contacts, GroundAndFinish, CutsAndRules, Count };
constexpr const char* kStageNames[] = {"wind", "players", "fliers", "contacts", "ground_finish", "cuts_rules"};

struct StageProfile {
  double (*now_s)() = nullptr;  // the benchmark's clock
  std::array<double, static_cast<int>(Stage::Count)> seconds{};
};

}  // namespace kenka
