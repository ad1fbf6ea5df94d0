// Contacts between fliers (issue #4): every line, tail and remnant segment is a capsule and
// every kite a thin box, in FCL broad-phase managers (a dynamic AABB tree per flier, the trees
// met pairwise) updated each substep; FCL's narrow phase gives the kites' contacts, the segments' closest points come
// from kenka/segment_distance.hpp (checked against FCL's capsule distance in the tests).
//
// Line on line: where two segments cross (the closest points of their infinite lines lie on
// both), the signed distance along the common normal t_a x t_b must keep the side the lines
// had when they first met (a `Hook` in the state) and at least the sum of their radii: so a
// line pulled across another under tension stays hooked and slides along it, and a fast line
// cannot pass through another between two substeps, whatever it moved. Elsewhere (ends,
// parallel runs) the closest points are pushed apart to the sum of the radii. Corrections are
// position-level and shared by the four nodes by their barycentric weights and inverse masses
// (as edge-edge contacts in position-based dynamics: Mueller et al., "Position Based Dynamics",
// 2007). Friction: the tangential slide of the contact during the substep is undone up to mu
// times the normal correction (Mueller, Macklin et al., "Detailed Rigid Body Simulation with
// Extended Position Based Dynamics", 2020). The normal force, for the wear, is the larger of the
// correction's multiplier over h^2 and the pull of the lines' tensions where they bend round
// each other.
//
// Kites: a kite's box against another flier's segment or kite, FCL's deepest contact each
// substep, pushed apart through the kite's effective mass (a held kite does not move: it pushes
// like a wall) and the segment's barycentric inverse masses, with Coulomb friction as above.
//
// Wear (Archard): V = K F_n s / H on each line of a line-line contact, K from the other line's
// abrasiveness, laid uniformly over the stretch of the line's own material that passed through
// the contact during the substep, or over the other line's diameter when that is shorter (a
// line held still wears at one spot).
//
// One pass, in the files named after its parts: the broad phase (broadphase.cpp), lines against
// lines (line_on_line.cpp), kites (kite_contacts.cpp), the hooks kept (hooks.cpp).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "contact/broadphase.hpp"
#include "contact/contact_stages.hpp"
#include "contact/hooks.hpp"
#include "contact/kite_contacts.hpp"
#include "contact/line_on_line.hpp"

namespace kenka::detail {

void line_contacts(const Model& model, State& state, std::vector<FlierScratch>& scratch, double h, ContactStats& stats,
                   ContactWork& work, ContactPass pass, const std::vector<std::uint8_t>* active) {
  const bool first_pass = pass == ContactPass::First;
  if (first_pass) std::fill(stats.moved.begin(), stats.moved.end(), 0);
  const Broadphase& bp = broad_phase(model, state, scratch, stats, work, active);
  lines_touch(model, state, scratch, h, first_pass, bp, stats, work.hooks);
  kites_touch(model, state, scratch, h, first_pass, bp, stats);
  merge_hooks(model, state, work.hooks, active);
}

void apply_wear(const Model& model, State& state, const std::vector<WearDeposit>& deposits, ContactWork& work) {
  const double bin_m = model.contacts.wear_bin_m;
  for (const WearDeposit& d : deposits) {
    if (!(d.volume_m3 > 0.0)) continue;
    WearRecord& record = state.fliers[d.flier].wear;
    const auto b0 = static_cast<std::int64_t>(std::floor(d.lo_m / bin_m));
    const auto b1 = static_cast<std::int64_t>(std::floor(d.hi_m / bin_m));
    const double span = std::max(d.hi_m - d.lo_m, 1e-12);
    // The deposit's stretch rebuilt beside the record and put in at once (a line let out through
    // a contact lays hundreds of millimetre spots a substep on a record of tens of thousands).
    std::vector<WearSpot>&old = work.wear_old, &stretch = work.wear_stretch;
    record.spots_in(b0, b1, old);
    stretch.clear();
    auto old_spot = old.cbegin();
    const auto hi = old.cend();
    for (std::int64_t b = b0; b <= b1; ++b) {
      const bool present = old_spot != hi && old_spot->bin == b;
      const double overlap = std::min(d.hi_m, (b + 1) * bin_m) - std::max(d.lo_m, b * bin_m);
      if (overlap <= 0.0 && b0 != b1) {
        if (present) stretch.push_back(*old_spot++);
        continue;
      }
      const double share = b0 == b1 ? d.volume_m3 : d.volume_m3 * overlap / span;
      WearSpot spot = present ? *old_spot++ : WearSpot{b, 0.0, d.cutter};
      spot.worn_m3 += share;
      spot.last_cutter = d.cutter;
      stretch.push_back(spot);
    }
    record.replace(b0, b1, stretch);
  }
}

}  // namespace kenka::detail
