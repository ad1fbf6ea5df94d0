// What a hosted match allows of a kite (issue #35): a design shared by someone else must load
// (kite_design.hpp's bounds already hold every number to something a kite can be) and must also
// be fair to fly against: no larger, heavier or more detailed than the game allows.
#pragma once

#include <cstddef>
#include <string>

#include "kenka/kite_design.hpp"

namespace kenka {

// The game's limits, not the physics': the issue's, chosen above every shipped design (the
// rokkaku, 1.8 m and 0.2 kg, is the largest) and the kites of a fight (a battle rokkaku is
// 1.8 m; an edo-dako can be far larger, but not over a crowded field).
struct DesignLimits {
  double max_size_m = 3.0;              // the outline's larger side
  double max_mass_kg = 1.0;             // sail, spars and tails
  std::size_t max_outline_points = 64;  // what `kenka kite from-image` makes at most
};

// "" when the design is within the limits; else one line saying which it breaks, with its
// figure and the limit ("3.40 m across; a match allows at most 3 m").
std::string design_problem(const KiteDesign& design, const DesignLimits& limits = {});

}  // namespace kenka
