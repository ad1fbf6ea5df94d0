// Advection of the wind grid against the numerical viscosity of semi-Lagrangian transport.
// The 2-D Taylor-Green vortex u = U sin x cos y, v = -U cos x sin y in the box [0, pi]^2 with
// free-slip walls is a steady solution of the inviscid equations, so all its loss of kinetic
// energy is the scheme's. Linear interpolation at a fraction a of a cell diffuses like a
// viscosity nu = dx^2 a (1 - a) / (2 dt) along each axis (the modified equation of the upwind
// scheme it is equivalent to: e.g. Leveque, "Finite Volume Methods for Hyperbolic Problems",
// 2002, section 8.6; for semi-Lagrangian transport, Stam 1999 and Selle et al. 2008), with a
// from the local velocity. The interpolation error is local, d phi/dt = nu_x(x) phi_xx +
// nu_y(x) phi_yy at each face, so the predicted loss is dE/dt = sum phi (nu_x phi_xx + nu_y phi_yy)
// over both components; for this vortex phi_xx = phi_yy = -phi. The MacCormack correction
// removes the leading error term and must lose much less.
// Measured here (32 cells, Euler trace): at CFL 0.05 the loss is 0.0866/s against 0.0853/s
// predicted, at 0.25 0.0844 against 0.0731; at larger steps the scheme loses more than the
// estimate (CFL 0.5: 0.082 against 0.058), so the check is made where the estimate holds, at
// small steps.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>

#include "kenka/rng.hpp"
#include "kenka/wind_grid.hpp"
#include "wind/wind_grid_detail.hpp"

namespace kenka {
namespace {

constexpr int kN = 32;
constexpr double kU = 1.0;

struct Vortex {
  WindGridModel grid;
  WindGridState state;
  WindInflow reference;  // only its speed: divergence is measured against U
};

Vortex taylor_green() {
  Vortex t;
  const double dx = kPi / kN;
  t.grid = make_wind_grid(kN, kN, 1, dx);
  t.grid.boundaries.kind = WindBoundaries::Kind::Box;
  t.reference.speed_m_s = kU;
  WindGridState& s = t.state;
  s.u.assign((kN + 1) * kN, 0.0f);
  s.v.assign(kN * (kN + 1), 0.0f);
  s.w.assign(kN * kN * 2, 0.0f);
  s.pressure.assign(kN * kN, 0.0f);
  for (int j = 0; j < kN; ++j) {
    for (int i = 0; i <= kN; ++i) {
      s.u[i + (kN + 1) * j] = static_cast<float>(kU * std::sin(i * dx) * std::cos((j + 0.5) * dx));
    }
  }
  for (int j = 0; j <= kN; ++j) {
    for (int i = 0; i < kN; ++i) {
      s.v[i + kN * j] = static_cast<float>(-kU * std::cos((i + 0.5) * dx) * std::sin(j * dx));
    }
  }
  return t;
}

double kinetic_energy(const WindGridState& s) {
  double e = 0.0;
  for (float x : s.u) e += 0.5 * x * x;
  for (float x : s.v) e += 0.5 * x * x;
  return e;
}

// The predicted rate of loss over the energy, -dE/dt / E, from the analytic field.
double predicted_loss_rate(double dt) {
  const double dx = kPi / kN;
  auto nu = [&](double speed) {
    const double a = std::abs(speed) * dt / dx;  // below one cell: dt is chosen so
    return dx * dx * a * (1.0 - a) / (2.0 * dt);
  };
  double loss = 0.0, energy = 0.0;
  for (int j = 0; j < kN; ++j) {
    for (int i = 0; i <= kN; ++i) {  // u faces
      const double x = i * dx, y = (j + 0.5) * dx;
      const double u = kU * std::sin(x) * std::cos(y), v = -kU * std::cos(x) * std::sin(y);
      loss += (nu(u) + nu(v)) * u * u;
      energy += 0.5 * u * u;
    }
  }
  for (int j = 0; j <= kN; ++j) {
    for (int i = 0; i < kN; ++i) {  // v faces
      const double x = (i + 0.5) * dx, y = j * dx;
      const double u = kU * std::sin(x) * std::cos(y), v = -kU * std::cos(x) * std::sin(y);
      loss += (nu(u) + nu(v)) * v * v;
      energy += 0.5 * v * v;
    }
  }
  return loss / energy;
}

double measured_loss_rate(WindSolverSettings::Advection scheme, double dt, int steps,
                          WindSolverSettings::Trace trace = WindSolverSettings::Trace::Euler,
                          WindGridState* end = nullptr) {
  Vortex t = taylor_green();
  WindSolverSettings settings;
  settings.advection = scheme;
  settings.trace = trace;
  settings.divergence_tolerance = 1e-5;
  const double e0 = kinetic_energy(t.state);
  for (int n = 0; n < steps; ++n) {
    const WindStepStats st = wind_step(t.grid, t.state, t.reference, dt, settings);
    EXPECT_LE(st.max_divergence, 1e-5);
  }
  if (end) *end = t.state;
  return -std::log(kinetic_energy(t.state) / e0) / (steps * dt);
}

TEST(WindAdvection, TheDiscreteTaylorGreenVortexIsDivergenceFree) {
  Vortex t = taylor_green();
  double mx, rms;
  measure_divergence(t.grid, t.state, kU, mx, rms);
  EXPECT_LT(mx, 1e-5);
}

TEST(WindAdvection, SemiLagrangianLosesTaylorGreenEnergyAsItsNumericalViscosityPredicts) {
  const double dx = kPi / kN;
  for (double cfl : {0.05, 0.25}) {
    const double dt = cfl * dx / kU;
    const double predicted = predicted_loss_rate(dt);
    const double measured = measured_loss_rate(WindSolverSettings::Advection::SemiLagrangian, dt, 5.0 / cfl);
    EXPECT_NEAR(measured, predicted, 0.25 * predicted) << "CFL " << cfl;
  }
}

TEST(WindAdvection, TheEulerAndMidpointTracesAgreeAtTheWindsCourantNumbers) {
  // The Euler trace (the default) against the midpoint (RK2) one, over 5 s of the vortex: their
  // energy losses and their fields agree at the Courant numbers the wind runs at (a third of a
  // cell a step), so the cheaper trace costs no accuracy there. Measured: losses 0.0866 and
  // 0.0864/s at CFL 0.05, 0.0844 and 0.0841 at 0.25, 0.0816 and 0.0812 at 0.5; the fields differ
  // by 0.04 %, 0.18 % and 0.36 % (RMS of u).
  using Adv = WindSolverSettings::Advection;
  using Trace = WindSolverSettings::Trace;
  const double dx = kPi / kN;
  for (double cfl : {0.05, 0.25, 0.5}) {
    const double dt = cfl * dx / kU;
    const int steps = static_cast<int>(5.0 / cfl);
    WindGridState euler, midpoint;
    const double loss_e = measured_loss_rate(Adv::SemiLagrangian, dt, steps, Trace::Euler, &euler);
    const double loss_m = measured_loss_rate(Adv::SemiLagrangian, dt, steps, Trace::Midpoint, &midpoint);
    double diff2 = 0.0, norm2 = 0.0;
    for (std::size_t q = 0; q < euler.u.size(); ++q) {
      diff2 += (euler.u[q] - midpoint.u[q]) * (euler.u[q] - midpoint.u[q]);
      norm2 += midpoint.u[q] * midpoint.u[q];
    }
    EXPECT_NEAR(loss_e, loss_m, 0.02 * loss_m) << "CFL " << cfl;
    EXPECT_LT(std::sqrt(diff2 / norm2), 0.01) << "CFL " << cfl;
  }
}

TEST(WindAdvection, MacCormackLosesMuchLessThanSemiLagrangian) {
  const double dt = 0.5 * (kPi / kN) / kU;
  const double plain = measured_loss_rate(WindSolverSettings::Advection::SemiLagrangian, dt, 20);
  const double corrected = measured_loss_rate(WindSolverSettings::Advection::MacCormack, dt, 20);
  EXPECT_GT(corrected, 0.0);  // it still may not create energy
  EXPECT_LT(corrected, 0.3 * plain) << "semi-Lagrangian " << plain << "/s, MacCormack " << corrected << "/s";
}

// The AVX2 advection does the plain kernel's operations lane by lane, so it must give its values
// to the bit: on an odd-sized grid (rows that do not split into eights), on rows of exactly
// eights two and three faces across (the near path's smallest lattices), on rows of eight cells
// (a u row of nine faces: its first and last blocks, whose face velocities repeat the row's end
// values, overlap) and of seven (a u row of eight faces, left to the plain path), and on a flat
// grid one cell thick (where u and w, one value across, do not take it), each with a random field whose traces end
// within a cell (the near path, with its clamped edges) and a few fast faces whose traces go further (their blocks are
// gathered, or fall back to the plain path where they leave the interior).
class WideKernels : public ::testing::TestWithParam<std::array<int, 3>> {};
TEST_P(WideKernels, GiveThePlainValuesToTheBit) {
  if (!wide_kernels_available()) GTEST_SKIP() << "this CPU has no AVX2: only the plain kernels run";
  const WindGridModel grid = make_wind_grid(GetParam()[0], GetParam()[1], GetParam()[2], 2.0);
  int differing = 0;
  // Signs mixed at random, and all one way (a steady wind: whole blocks then trace back, or
  // on, along every axis, which the near path reads from two rows instead of three).
  for (double mean_m_s : {0.0, 4.0, -4.0}) {
    WindGridState start = make_wind_state(grid, WindInflow{});
    Rng rng(7);
    const double spread_m_s = mean_m_s == 0.0 ? 6.0 : 3.0;
    for (std::vector<float>* f : {&start.u, &start.v, &start.w}) {
      for (float& x : *f) x = static_cast<float>(mean_m_s + rng.uniform(-spread_m_s, spread_m_s));
      for (std::size_t q = 0; q < f->size(); q += 97) (*f)[q] = static_cast<float>(rng.uniform(-80.0, 80.0));
    }
    for (int threads : {1, 2}) {
      WindSolverSettings wide, plain;
      wide.threads = plain.threads = threads;
      plain.wide_kernels = false;
      WindGridState a = start, b = start;
      WindWorkspace ws_a, ws_b;
      for (int step = 0; step < 3; ++step) {
        detail::advect_wind(grid, a, 0.1, wide, ws_a);
        detail::advect_wind(grid, b, 0.1, plain, ws_b);
      }
      for (int axis = 0; axis < 3; ++axis) {
        const std::vector<float>& fa = axis == 0 ? a.u : axis == 1 ? a.v : a.w;
        const std::vector<float>& fb = axis == 0 ? b.u : axis == 1 ? b.v : b.w;
        ASSERT_EQ(fa.size(), fb.size());
        for (std::size_t q = 0; q < fa.size(); ++q) differing += std::memcmp(&fa[q], &fb[q], sizeof(float)) != 0;
      }
      EXPECT_NE(a.u, start.u);  // it did move the wind
    }
  }
  EXPECT_EQ(differing, 0);
}
INSTANTIATE_TEST_SUITE_P(WindAdvection, WideKernels,
                         ::testing::Values(std::array<int, 3>{37, 21, 13}, std::array<int, 3>{16, 2, 3},
                                           std::array<int, 3>{8, 5, 6}, std::array<int, 3>{7, 4, 5},
                                           std::array<int, 3>{24, 1, 9}));

}  // namespace
}  // namespace kenka
