// The tracked crossings of lines (Hook, fight.hpp): which crossing a hook is, and keeping the
// hooks from substep to substep. Private to core.
#pragma once

#include <cstdint>
#include <vector>

#include "contact/contact_stats.hpp"
#include "kenka/segment_distance.hpp"
#include "kenka/world.hpp"

namespace kenka::detail {

constexpr double kOverlap = 0.05;  // a crossing at a node belongs to both segments
constexpr double kMatch_m = 0.5;   // a crossing within this of a hook, along both lines, is that hook's

inline bool segments_cross(const Vec3& a0, const Vec3& a1, const Vec3& b0, const Vec3& b1, double& t, double& u) {
  return line_parameters(a0, a1, b0, b1, t, u) && t >= -kOverlap && t <= 1.0 + kOverlap && u >= -kOverlap &&
         u <= 1.0 + kOverlap;
}

// Two hooks (or a hook and a crossing named as one) on the same chains of the same fliers.
inline bool same_chains(const Hook& a, const Hook& b) {
  return a.flier_a == b.flier_a && a.chain_a == b.chain_a && a.flier_b == b.flier_b && a.chain_b == b.chain_b;
}
// ... and at the same crossing: within kMatch_m of each other along both lines.
inline bool same_crossing(const Hook& a, const Hook& b) {
  return same_chains(a, b) && std::abs(a.s_a_m - b.s_a_m) < kMatch_m && std::abs(a.s_b_m - b.s_b_m) < kMatch_m;
}

// Keeps the hooks met this substep or still close, adds the new ones (pass.fresh), in a fixed
// order; those of fliers outside `active` (null: all) are kept as they are.
void merge_hooks(const Model& model, State& state, const HookPass& pass, const std::vector<std::uint8_t>* active);

}  // namespace kenka::detail
