#include "kenka/hand_feel.hpp"

#include <algorithm>

namespace kenka {

HandFeel hand_feel(const FlierModel& model, const FlierState& flier) {
  HandFeel out;
  out.tension_n = hand_tension_n(flier);
  out.stiffness_n_m = model.line.axial_stiffness_n / std::max(flier.line.length_m(), 1.0);
  Vec3 d = flier.line.x.size() > 1 ? Vec3(flier.line.x[1] - flier.line.x[0]) : Vec3(0, 0, 1);
  if (flier.line_cut) d = flier.remnant.x.size() > 1 ? Vec3(flier.remnant.x[1] - flier.remnant.x[0]) : d;
  out.direction = d.norm() > 1e-9 ? Vec3(d.normalized()) : Vec3(0, 0, 1);
  return out;
}

}  // namespace kenka
