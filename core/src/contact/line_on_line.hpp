// Lines, tails and remnants of different fliers against each other: crossings kept on their
// side, closest points pushed apart, friction, and the wear deposits of lines rubbing. Private
// to core.
#pragma once

#include <vector>

#include "contact/broadphase.hpp"
#include "contact/contact_stats.hpp"
#include "flier/flier_scratch.hpp"
#include "kenka/world.hpp"

namespace kenka::detail {

// The segment pairs among bp's candidates: corrections, friction, stats (contacts, touches,
// moved, deepest overlap, new contacts and, on the first pass, wear); the crossings met go to
// `pass` for merge_hooks.
void lines_touch(const Model& model, State& state, std::vector<FlierScratch>& scratch, double h, bool first_pass,
                 const Broadphase& bp, ContactStats& stats, HookPass& pass);

}  // namespace kenka::detail
