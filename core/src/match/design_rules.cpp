#include "kenka/design_rules.hpp"

#include <algorithm>
#include <cstdio>

#include "kenka/asset_error.hpp"
#include "kenka/kite_model.hpp"

namespace kenka {

std::string design_problem(const KiteDesign& d, const DesignLimits& limits) {
  char b[200];
  if (d.outline.size() > limits.max_outline_points) {
    std::snprintf(b, sizeof b, "an outline of %zu points; a match allows at most %zu", d.outline.size(),
                  limits.max_outline_points);
    return b;
  }
  Vec2 lo = Vec2::Constant(1e300), hi = Vec2::Constant(-1e300);
  for (const Vec2& p : d.outline) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double size = (hi - lo).maxCoeff();
  if (!(size <= limits.max_size_m)) {
    std::snprintf(b, sizeof b, "%.2f m %s; a match allows at most %g m", size,
                  (hi - lo).x() >= (hi - lo).y() ? "across" : "tall", limits.max_size_m);
    return b;
  }
  double mass = 0.0;
  try {
    mass = build_kite_model(d).mass_kg;
  } catch (const AssetError& e) {
    return e.what();
  }
  for (const TailSpec& t : d.tails) mass += t.length_m * t.width_m * t.density_kg_m2;
  if (!(mass <= limits.max_mass_kg)) {
    std::snprintf(b, sizeof b, "%.2f kg with its spars and tails; a match allows at most %g kg", mass,
                  limits.max_mass_kg);
    return b;
  }
  return "";
}

}  // namespace kenka
