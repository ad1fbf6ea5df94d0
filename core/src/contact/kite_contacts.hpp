// Kites against the other fliers' segments and kites: FCL's narrow phase between a kite's thin
// box and a capsule or another box, pushed apart through the kite's effective mass and the
// segment's inverse masses, with Coulomb friction. Private to core.
#pragma once

#include <vector>

#include "contact/broadphase.hpp"
#include "contact/contact_stats.hpp"
#include "flier/flier_scratch.hpp"
#include "kenka/world.hpp"

namespace kenka::detail {

// The kite pairs among bp's candidates.
void kites_touch(const Model& model, State& state, std::vector<FlierScratch>& scratch, double h, bool first_pass,
                 const Broadphase& bp, ContactStats& stats);

}  // namespace kenka::detail
