// What a player's hand feels of its line, for the haptic feed (docs/protocol.md, `kenka_haptic`):
// the tension at the hand, the line's axial stiffness, and the line's direction at the hand. The
// host sends it to the player's client, whose force loop models the line's end between feeds
// from it (client/line_end_model.hpp).
#pragma once

#include "kenka/math.hpp"
#include "kenka/world.hpp"

namespace kenka {

struct HandFeel {
  double tension_n = 0.0;      // the line's tension at the hand (hand_tension_n)
  double stiffness_n_m = 0.0;  // E A / L, L the whole line's rest length (at least 1 m)
  // Unit, from the hand along the first segment of what it holds: the line, or after a cut the
  // remnant (the line where the remnant has no segment); straight up where there is none.
  Vec3 direction = Vec3::UnitZ();
};

HandFeel hand_feel(const FlierModel& model, const FlierState& flier);

}  // namespace kenka
