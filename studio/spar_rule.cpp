#include "studio/spar_rule.hpp"

namespace kenka::studio {

SparSizes spar_sizes(double area_m2) {
  // assets/kites/README.md, "Spars by sail area": diamond (0.40 m^2), yakko and rectangle
  // (0.80, 0.96 m^2), rokkaku (2.3 m^2), and one row beyond.
  if (area_m2 < 0.5) return {{0.007, 0.005}, {0.010, 0.006}};
  if (area_m2 < 1.2) return {{0.008, 0.005}, {0.010, 0.007}};
  if (area_m2 < 2.5) return {{0.010, 0.006}, {0.012, 0.010}};
  return {{0.012, 0.008}, {0.015, 0.012}};
}

}  // namespace kenka::studio
