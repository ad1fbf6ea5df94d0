// Bending of a bamboo cross spar under the line's pull (paper, section 3.5, equation 4):
// a beam of length l, simply supported at its ends and loaded by P at its middle, deflects
// d(x) = P / (48 E I) (l - 2x)(l^2 + 2 l x - 2 x^2) at distance x from the middle, with
// I = b h^3 / 12. The spar keeps its length, so its ends draw in: projected length l' < l.
#pragma once

#include <array>

#include "kenka/math.hpp"

namespace kenka {

struct SparBeam {
  double length_m = 0.0;
  double flexural_rigidity_n_m2 = 0.0;  // E I
};

// Second moment of area of a rectangular section b x h bending across h: b h^3 / 12.
double rectangle_second_moment_m4(double width_m, double thickness_m);

// Equation (4); x_m is the distance from the middle, |x_m| <= l / 2.
double spar_deflection_m(const SparBeam& beam, double load_n, double x_m);

struct BentSpar {
  static constexpr int kSamples = 9;  // points from the middle to one tip
  double projected_ratio = 1.0;       // l' / l
  double mid_deflection_m = 0.0;      // deflection of the middle relative to the ends (eq. 4 at x = 0)
  // Half of the bent spar, middle first: (projected distance from the middle, how far the
  // spar stands back from its middle, toward the back of the sail). Mirror for the other half.
  std::array<Vec2, kSamples> half_shape{};
};

// The spar's bent shape with its length kept: a point at arc length s from the middle lies
// at projected distance x'(s) = integral of sqrt(1 - d'(s)^2), which gives l'.
BentSpar bend_spar(const SparBeam& beam, double load_n);

}  // namespace kenka
