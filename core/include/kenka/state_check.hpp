// Whether a State is one the core could have made for a Model: what a keyframe read from a
// replay must pass before it is stepped or shown (issue #34). The keyframe's reader checks the
// bytes (counts, chains' segments against their nodes, wear spots in order); this checks the
// State against the Model it is to be stepped with: as many fliers, tails and players, wind
// arrays of the grid's sizes, every number finite, indices that point at something, players
// inside the arena. A crafted keyframe that passed the checksum crashed the step four ways
// before (a heap overflow, a use-after-free, a SEGV in the contacts, a read outside the wind).
#pragma once

#include <string>

#include "kenka/world.hpp"

namespace kenka {

// The first problem found, as a phrase ("flier 2: tail 1 has 3 nodes where its kite has 11"),
// or "" when there is none.
std::string state_problem(const Model& model, const State& state);

}  // namespace kenka
