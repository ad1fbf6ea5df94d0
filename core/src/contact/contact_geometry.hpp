// What the contact passes share about the things that touch: a broad-phase object's name, which
// chains are lines, their radii, a kite's box, and which fliers a pass is for. Private to core.
#pragma once

#include <cstdint>
#include <vector>

#include "kenka/world.hpp"

namespace kenka::detail {

// What one broad-phase object is.
struct Ref {
  int flier = 0;
  int chain = 0;  // scratch slot: 0 line, 1 + t tail, 1 + tails the remnant; -1 the kite
  int segment = 0;
};

inline bool is_line(const FlierState& f, int slot) {
  return slot == 0 || slot == static_cast<int>(1 + f.tails.size());
}

inline double radius_of(const Model& m, const FlierState& f, int flier, int slot) {
  if (is_line(f, slot)) return 0.5 * m.fliers[flier].line.width_m;
  return 0.25 * m.fliers[flier].tails[slot - 1].width_m;  // a ribbon twists: a quarter of its width
}

// The kite as a box around its outline in the body frame (sail plane x-y, normal z).
inline void kite_box(const KiteModel& km, double thickness, Vec3& centre_body, Vec3& size) {
  Vec3 lo = Vec3::Constant(1e9), hi = Vec3::Constant(-1e9);
  for (const auto& p : km.outline_body) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  centre_body = 0.5 * (lo + hi);
  size = (hi - lo).cwiseMax(Vec3::Constant(thickness));
  size.z() = thickness;
}

// Whether flier i takes part in a pass for the fliers in `active` (null: all of them).
inline bool is_active(const std::vector<std::uint8_t>* active, int i) {
  return !active || (*active)[i];
}

}  // namespace kenka::detail
