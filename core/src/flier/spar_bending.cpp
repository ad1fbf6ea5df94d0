#include "kenka/spar_bending.hpp"

#include <algorithm>
#include <cmath>

namespace kenka {

namespace {

// Beam theory holds for small slopes; past this the deflection formula means nothing, so
// the slope is capped (the spar would have broken long before).
constexpr double kMaxSlope = 0.9;

double slope(const SparBeam& beam, double load_n, double x) {
  // d'(x) for equation (4): d = P/(48EI) (l^3 - 6 l x^2 + 4 x^3).
  const double l = beam.length_m;
  const double d = load_n / (48.0 * beam.flexural_rigidity_n_m2) * (-12.0 * l * x + 12.0 * x * x);
  return std::clamp(d, -kMaxSlope, kMaxSlope);
}

}  // namespace

double rectangle_second_moment_m4(double width_m, double thickness_m) {
  return width_m * thickness_m * thickness_m * thickness_m / 12.0;
}

double spar_deflection_m(const SparBeam& beam, double load_n, double x_m) {
  const double l = beam.length_m;
  const double x = std::min(std::abs(x_m), 0.5 * l);
  return load_n / (48.0 * beam.flexural_rigidity_n_m2) * (l - 2.0 * x) * (l * l + 2.0 * l * x - 2.0 * x * x);
}

BentSpar bend_spar(const SparBeam& beam, double load_n) {
  BentSpar out;
  const double half = 0.5 * beam.length_m;
  const double p = std::max(0.0, load_n);
  // Walk along the spar by arc length s from the middle: the slope d'(s) of equation (4)
  // tilts each piece, so it advances sqrt(1 - d'^2) ds across and |d'| ds back. Simpson's rule
  // on each interval between samples, 4 sub-intervals each.
  constexpr int kSub = 4;
  double across = 0.0, back = 0.0;
  out.half_shape[0] = Vec2(0.0, 0.0);
  const double ds = half / (BentSpar::kSamples - 1);
  for (int k = 1; k < BentSpar::kSamples; ++k) {
    const double s0 = (k - 1) * ds;
    const double h = ds / kSub;
    double acc_x = 0.0, acc_z = 0.0;
    for (int j = 0; j <= kSub; ++j) {
      const double sl = slope(beam, p, s0 + j * h);
      const double w = (j == 0 || j == kSub) ? 1.0 : (j % 2 == 1 ? 4.0 : 2.0);
      acc_x += w * std::sqrt(1.0 - sl * sl);
      acc_z += w * std::abs(sl);
    }
    across += acc_x * h / 3.0;
    back += acc_z * h / 3.0;
    out.half_shape[k] = Vec2(across, back);
  }
  out.projected_ratio = across / half;
  out.mid_deflection_m = back;  // equals d(0) of equation (4) while the slope stays moderate
  return out;
}

}  // namespace kenka
