// Viscosity of the wind grid against closed-form and published solutions:
// - the viscous 2-D Taylor-Green vortex u = U sin x cos y e^(-2 nu t), v = -U cos x sin y
//   e^(-2 nu t) (Taylor, Phil. Mag. 46, 1923) is exact in the free-slip box [0, pi]^2, so its
//   kinetic energy decays as e^(-4 nu t);
// - the lid-driven cavity at Re = U L / nu = 100: the minimum of the horizontal velocity on the
//   vertical centreline, -0.21090 U at y = 0.4531 L (Ghia, Ghia & Shin, J. Comput. Phys. 48,
//   1982, table I, 129 x 129 grid). Measured here at 32 x 32 with MacCormack advection: -0.2052
//   at z = 0.453 L.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "kenka/wind_grid.hpp"

namespace kenka {
namespace {

TEST(WindViscosity, TheViscousTaylorGreenVortexDecaysAtFourNu) {
  constexpr int n = 32;
  const double dx = kPi / n, nu = 0.1;
  WindGridModel g = make_wind_grid(n, n, 1, dx);
  g.boundaries.kind = WindBoundaries::Kind::Box;
  g.viscosity_m2_s = nu;
  WindInflow reference;
  reference.speed_m_s = 1.0;
  WindGridState s;
  s.u.assign((n + 1) * n, 0.0f);
  s.v.assign(n * (n + 1), 0.0f);
  s.w.assign(n * n * 2, 0.0f);
  s.pressure.assign(n * n, 0.0f);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= n; ++i) s.u[i + (n + 1) * j] = static_cast<float>(std::sin(i * dx) * std::cos((j + 0.5) * dx));
  }
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i < n; ++i) s.v[i + n * j] = static_cast<float>(-std::cos((i + 0.5) * dx) * std::sin(j * dx));
  }
  auto energy = [&] {
    double e = 0.0;
    for (float x : s.u) e += 0.5 * x * x;
    for (float x : s.v) e += 0.5 * x * x;
    return e;
  };
  WindSolverSettings settings;
  settings.advection = WindSolverSettings::Advection::MacCormack;  // little numerical loss
  const double e0 = energy(), dt = 0.25 * dx;
  const int steps = 40;
  for (int k = 0; k < steps; ++k) wind_step(g, s, reference, dt, settings);
  const double rate = -std::log(energy() / e0) / (steps * dt);
  EXPECT_NEAR(rate, 4.0 * nu, 0.05 * 4.0 * nu);
}

TEST(WindViscosity, TheLidDrivenCavityAtRe100MatchesGhiaGhiaAndShin) {
  // The cavity in the x-z plane, one cell thick in y; the lid (top) slides along +x.
  constexpr int n = 32;
  const double side_m = 1.0, lid_m_s = 1.0;
  WindGridModel g = make_wind_grid(n, 1, n, side_m / n);
  g.boundaries.kind = WindBoundaries::Kind::Box;
  g.boundaries.no_slip = true;
  g.boundaries.lid_velocity_m_s = Vec3(lid_m_s, 0.0, 0.0);
  g.viscosity_m2_s = lid_m_s * side_m / 100.0;
  WindInflow reference;
  reference.speed_m_s = lid_m_s;
  WindGridState s;
  s.u.assign((n + 1) * n, 0.0f);
  s.v.assign(n * 2 * n, 0.0f);
  s.w.assign(n * (n + 1), 0.0f);
  s.pressure.assign(n * n, 0.0f);
  WindSolverSettings settings;
  settings.advection = WindSolverSettings::Advection::MacCormack;
  const double dt = 0.5 * side_m / n / lid_m_s;
  // 20 s: the flow is steady after about 10 lid-lengths of travel at Re 100.
  for (int k = 0; k * dt < 20.0; ++k) {
    const WindStepStats st = wind_step(g, s, reference, dt, settings);
    ASSERT_LE(st.max_divergence, 1e-4);
  }
  double u_min = 0.0, z_min = 0.0;
  for (int k = 0; k < n; ++k) {
    const double u = s.u[n / 2 + (n + 1) * k];  // the u face at x = L/2
    if (u < u_min) u_min = u, z_min = (k + 0.5) / n;
  }
  EXPECT_NEAR(u_min, -0.21090, 0.1 * 0.21090) << "at z = " << z_min;
  EXPECT_NEAR(z_min, 0.4531, 0.1);
}

}  // namespace
}  // namespace kenka
