// Spar bending, paper section 3.5, equation (4), checked against the textbook beam: a simply
// supported beam with a central load P deflects P l^3 / (48 E I) at its middle (e.g. Gere &
// Timoshenko, Mechanics of Materials, table of beam deflections), with I = b h^3 / 12 for a
// rectangular section.
#include "kenka/spar_bending.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace kenka {
namespace {

TEST(SparBending, MidpointDeflectionIsTheCentralLoadFormula) {
  const double b = 0.008, h = 0.004, E = 13e9, l = 0.8, P = 10.0;
  const double I = rectangle_second_moment_m4(b, h);
  EXPECT_NEAR(I, 0.008 * 0.004 * 0.004 * 0.004 / 12.0, 1e-20);
  const SparBeam beam{l, E * I};
  EXPECT_NEAR(spar_deflection_m(beam, P, 0.0), P * l * l * l / (48.0 * E * I), 1e-12);
  EXPECT_NEAR(bend_spar(beam, P).mid_deflection_m, P * l * l * l / (48.0 * E * I), 1e-12);
  // Supports at the ends do not move.
  EXPECT_NEAR(spar_deflection_m(beam, P, 0.5 * l), 0.0, 1e-15);
  EXPECT_NEAR(spar_deflection_m(beam, P, -0.5 * l), 0.0, 1e-15);
  // Quarter point: P x (3 l^2 - 4 x^2) / (48 E I) measured from a support, x = l / 4.
  const double x = 0.25 * l;
  EXPECT_NEAR(spar_deflection_m(beam, P, 0.25 * l), P * x * (3 * l * l - 4 * x * x) / (48 * E * I), 1e-12);
}

TEST(SparBending, KeepsTheSparLengthAndDrawsItsEndsIn) {
  const SparBeam beam{0.8, 13e9 * rectangle_second_moment_m4(0.010, 0.007)};
  const BentSpar bent = bend_spar(beam, 30.0);
  // The sampled half shape is as long as half the spar (its chords a little shorter).
  double arc = 0.0;
  for (int k = 1; k < BentSpar::kSamples; ++k) arc += (bent.half_shape[k] - bent.half_shape[k - 1]).norm();
  EXPECT_LE(arc, 0.4 + 1e-12);
  EXPECT_NEAR(arc, 0.4, 1e-4);
  // The middle stands forward of the tips by d(0) of equation (4).
  EXPECT_NEAR(bent.mid_deflection_m, spar_deflection_m(beam, 30.0, 0.0), 1e-6);
  EXPECT_LT(bent.projected_ratio, 1.0);
  EXPECT_NEAR(bent.half_shape.back().x(), 0.4 * bent.projected_ratio, 1e-12);
  EXPECT_NEAR(bent.half_shape.back().y(), bent.mid_deflection_m, 1e-12);  // tips stand back by d(0)
}

TEST(SparBending, ProjectedAreaFallsAsTensionRises) {
  const SparBeam beam{0.8, 13e9 * rectangle_second_moment_m4(0.008, 0.004)};
  EXPECT_DOUBLE_EQ(bend_spar(beam, 0.0).projected_ratio, 1.0);
  double last = 1.0;
  for (double p : {1.0, 5.0, 10.0, 20.0, 40.0}) {
    const double r = bend_spar(beam, p).projected_ratio;
    EXPECT_LT(r, last) << "load " << p;
    last = r;
  }
}

}  // namespace
}  // namespace kenka
