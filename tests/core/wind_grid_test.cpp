// The wind grid (issue #3, first increment) against independent expectations:
// - incompressibility: after the projection max |div u| dx / U_in <= 1e-3;
// - over an empty arena the log-law profile u(z) = (u*/kappa) ln(z/z0) that enters arrives
//   unchanged at the outlet, within 5 %. This checks the numerics only (the advection and the
//   projection keep a steady flow steady), not the physics of the boundary layer: see the test;
// - a building's lee: behind a bluff body the flow is sheltered; at one building height
//   downstream and half its height the speed is at least 50 % below upstream (wind-tunnel
//   wakes of cubes, e.g. Castro & Robins, J. Fluid Mech. 79, 1977, show recirculation out to
//   about 1.5 heights).
#include "kenka/wind_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "kenka/rng.hpp"

namespace kenka {
namespace {

TEST(WindGrid, LogLawMatchesItsReferenceAndGrowsWithHeight) {
  WindInflow in;
  in.speed_m_s = 6.0;
  in.roughness_m = 0.03;
  EXPECT_NEAR(log_law_speed(in, 10.0), 6.0, 1e-12);
  // u(z2)/u(z1) = ln(z2/z0) / ln(z1/z0)
  EXPECT_NEAR(log_law_speed(in, 40.0) / log_law_speed(in, 5.0), std::log(40.0 / 0.03) / std::log(5.0 / 0.03), 1e-12);
  EXPECT_EQ(log_law_speed(in, 0.01), 0.0);
  in.direction_deg = 90.0;
  const Vec3 v = inflow_velocity(in, 10.0);
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.y(), 6.0, 1e-12);
}

TEST(WindGrid, ProjectionLeavesNoDivergence) {
  WindGridModel g = make_wind_grid(32, 16, 12, 2.0);
  add_solid_box(g, Vec3(20, 12, 0), Vec3(28, 20, 10));  // a 8 x 8 x 10 m building
  WindInflow in;
  WindGridState s = make_wind_state(g, in);
  for (int i = 0; i < 20; ++i) {
    const WindStepStats st = wind_step(g, s, in, 0.25);
    EXPECT_LE(st.max_divergence, 1e-3) << "step " << i;
  }
  double mx, rms;
  measure_divergence(g, s, in.speed_m_s, mx, rms);
  EXPECT_LE(mx, 1e-3);
  EXPECT_LE(rms, mx);
}

TEST(WindGrid, TheJacobiBaselineProjectsTooButNeedsManyMoreIterations) {
  WindGridModel g = make_wind_grid(16, 16, 16, 4.0);
  add_solid_box(g, Vec3(20, 24, 0), Vec3(36, 40, 20));
  WindInflow in;
  WindGridState a = make_wind_state(g, in), b = a;
  WindSolverSettings cg, jacobi;
  jacobi.method = WindSolverSettings::Method::Jacobi;
  jacobi.max_iterations = 100000;
  cg.divergence_tolerance = jacobi.divergence_tolerance = 1e-3;
  const WindStepStats sc = wind_step(g, a, in, 0.5, cg);
  const WindStepStats sj = wind_step(g, b, in, 0.5, jacobi);
  EXPECT_LE(sc.max_divergence, 1e-3);
  EXPECT_LE(sj.max_divergence, 1e-3);
  EXPECT_GT(sj.iterations, 3 * sc.iterations);
}

TEST(WindGrid, MultigridPreconditioningCutsTheIterationsAndAgreesWithTheDiagonal) {
  // Both solve the same system to the same tolerance: the winds agree to that tolerance, and
  // the multigrid cycle carries information across the grid in one application, so it needs
  // several times fewer iterations (McAdams et al. 2010 report iteration counts nearly
  // independent of the grid size).
  WindGridModel g = make_wind_grid(48, 32, 24, 2.0);
  add_solid_box(g, Vec3(30, 20, 0), Vec3(46, 44, 20));
  WindInflow in;
  WindGridState a = make_wind_state(g, in);
  for (int i = 0; i < 5; ++i) wind_step(g, a, in, 0.25);
  WindGridState b = a;
  WindSolverSettings mg, diagonal;
  diagonal.method = WindSolverSettings::Method::DiagonalCG;
  mg.divergence_tolerance = diagonal.divergence_tolerance = 1e-5;
  a.pressure.assign(a.pressure.size(), 0.0f);  // a cold start: no help from the last step
  b.pressure = a.pressure;
  const WindStepStats sm = wind_step(g, a, in, 0.25, mg);
  const WindStepStats sd = wind_step(g, b, in, 0.25, diagonal);
  EXPECT_LE(sm.max_divergence, 1e-5);
  EXPECT_LE(sd.max_divergence, 1e-5);
  EXPECT_LT(4 * sm.iterations, sd.iterations) << "multigrid " << sm.iterations << ", diagonal " << sd.iterations;
  double worst = 0.0;
  for (std::size_t f = 0; f < a.u.size(); ++f) worst = std::max(worst, static_cast<double>(std::abs(a.u[f] - b.u[f])));
  EXPECT_LT(worst, 0.01 * in.speed_m_s);
}

TEST(WindGrid, AClosedBoxProjectsWithoutAnOpenFace) {
  // All six faces walls: the pressure is defined up to a constant; the projection must still
  // remove all divergence (a random start, so nothing is divergence-free by construction).
  WindGridModel g = make_wind_grid(12, 10, 8, 1.0);
  g.boundaries.kind = WindBoundaries::Kind::Box;
  add_solid_box(g, Vec3(4, 3, 0), Vec3(7, 6, 4));
  WindInflow in;
  in.speed_m_s = 1.0;
  WindGridState s = make_wind_state(g, in);
  std::uint64_t x = 12345;
  auto next = [&] {
    x = x * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<float>((x >> 40) * (1.0 / (1 << 24)) - 0.5);
  };
  for (auto& e : s.u) e = next();
  for (auto& e : s.v) e = next();
  for (auto& e : s.w) e = next();
  const WindStepStats st = wind_step(g, s, in, 0.1);
  EXPECT_LE(st.max_divergence, 1e-4);
  EXPECT_GT(st.iterations, 0);
}

TEST(WindGrid, EmptyArenaKeepsTheLogLawProfileDownstream) {
  // What this checks: with no viscosity (WindGridModel::viscosity_m2_s = 0) and a free-slip
  // ground, a shear flow u(z) along x with v = w = 0 is an exact steady solution of the Euler
  // equations (u . grad u = u du/dx = 0, no divergence, no pressure), whatever its profile. So
  // this checks the numerics only: that the semi-Lagrangian advection, the boundaries and the
  // projection keep that steady flow as it is (measured: within 0.09 %, the trilinear sample
  // of the log profile between cell centres). It is not the horizontal homogeneity of the
  // atmospheric boundary layer of Richards & Hoxey (J. Wind Eng. Ind. Aerodyn. 46-47, 1993),
  // which is about an inflow kept in balance with the ground's shear stress by a turbulence
  // model and wall functions; the grid has neither, so it cannot test that.
  WindGridModel g = make_wind_grid(40, 8, 16, 2.0);
  WindInflow in;
  WindGridState s = make_wind_state(g, in);
  for (int i = 0; i < 60; ++i) wind_step(g, s, in, 0.25);  // 15 s: the inflow has crossed the 80 m arena
  for (double z : {3.0, 10.0, 25.0}) {
    const double inlet = log_law_speed(in, z);
    const double outlet = sample_wind(g, s, Vec3(76.0, 8.0, z)).x();
    EXPECT_NEAR(outlet, inlet, 0.05 * inlet) << "height " << z << " m";
  }
}

TEST(WindGrid, ABuildingShelteresItsLee) {
  // A 10 m building, 10 m deep and 16 m wide, in a 6 m/s wind.
  WindGridModel g = make_wind_grid(48, 24, 16, 2.0);
  const double front = 30.0, back = 40.0, height = 10.0;
  add_solid_box(g, Vec3(front, 16, 0), Vec3(back, 32, height));
  WindInflow in;
  WindGridState s = make_wind_state(g, in);
  for (int i = 0; i < 80; ++i) wind_step(g, s, in, 0.25);
  const double z = 0.5 * height;
  const double upstream = sample_wind(g, s, Vec3(front - 2 * height, 24, z)).norm();
  const double lee = sample_wind(g, s, Vec3(back + height, 24, z)).norm();
  EXPECT_LT(lee, 0.5 * upstream) << "upstream " << upstream << " m/s, lee " << lee << " m/s";
}

TEST(WindGrid, TreesSlowTheWindInsideTheirCrowns) {
  // A 10 m deep stand of trees (LAI 4, Cd 0.2: Cd a = 0.08 /m) across the wind. Inside dense
  // canopies the mean wind at half the canopy height is a small fraction of the wind above
  // them, typically 0.2-0.5 of it at the canopy top (Raupach, Finnigan & Brunet, Boundary-Layer
  // Meteorol. 78, 1996, fig. 2): here, 40 m into the stand at half its height, the wind must be
  // at most half of what blows at that height upstream of it.
  WindGridModel g = make_wind_grid(60, 8, 16, 2.0);
  add_canopy_box(g, Vec3(30, 0, 0), Vec3(90, 16, 10), 0.2 * 4.0 / 10.0);
  WindInflow in;
  WindGridState s = make_wind_state(g, in);
  for (int i = 0; i < 100; ++i) wind_step(g, s, in, 0.25);
  const double upstream = sample_wind(g, s, Vec3(20, 8, 5)).norm();
  const double inside = sample_wind(g, s, Vec3(70, 8, 5)).norm();
  const double above = sample_wind(g, s, Vec3(70, 8, 20)).norm();
  EXPECT_LT(inside, 0.5 * upstream) << "upstream " << upstream << " m/s, inside " << inside << " m/s";
  EXPECT_GT(above, upstream);  // the wind goes over the stand
}

TEST(WindGrid, SameInputsSameState) {
  WindGridModel g = make_wind_grid(24, 12, 10, 2.0);
  add_solid_box(g, Vec3(14, 8, 0), Vec3(20, 16, 8));
  WindInflow in;
  WindGridState a = make_wind_state(g, in), b = make_wind_state(g, in);
  for (int i = 0; i < 10; ++i) {
    wind_step(g, a, in, 0.25);
    wind_step(g, b, in, 0.25);
  }
  EXPECT_EQ(wind_state_hash(a), wind_state_hash(b));
  in.direction_deg = 10.0;
  wind_step(g, b, in, 0.25);
  wind_step(g, a, WindInflow{}, 0.25);
  EXPECT_NE(wind_state_hash(a), wind_state_hash(b));
}

TEST(WindGrid, TheFlowFollowsAWindThatTurns) {
  // The paper's Fig. 11: the wind turns from left-right to front-back during a flight. After
  // the turn the flow at the arena centre must follow within 15 deg. Stated settling time:
  // 30 s, one and a half times the new wind's crossing of the 96 m arena (measured: 57 deg
  // after 15 s, 83 after 25 s, 86 after 30 s); the old wind has to leave through the top.
  WindGridModel g = make_wind_grid(24, 24, 10, 4.0);  // 96 x 96 x 40 m
  WindInflow in;
  WindGridState s = make_wind_state(g, in);
  for (int i = 0; i < 40; ++i) wind_step(g, s, in, 0.25);
  const Vec3 centre(48.0, 48.0, 10.0);
  EXPECT_NEAR(std::atan2(sample_wind(g, s, centre).y(), sample_wind(g, s, centre).x()) * kDegPerRad, 0.0, 2.0);
  in.direction_deg = 90.0;
  for (int i = 0; i < 120; ++i) wind_step(g, s, in, 0.25);
  const Vec3 v = sample_wind(g, s, centre);
  EXPECT_NEAR(std::atan2(v.y(), v.x()) * kDegPerRad, 90.0, 15.0);
  EXPECT_GT(v.norm(), 0.5 * log_law_speed(in, centre.z()));
}

TEST(WindGrid, RougherGroundHasLessWindBelowTheBlendingHeight) {
  // The same weather over a field (z0 = 0.03 m) and a town (z0 = 0.5 m): equal at the blending
  // height, slower over the town below it; the field blows its reference speed at 10 m.
  WindInflow field, town;
  town.roughness_m = 0.5;
  EXPECT_NEAR(log_law_speed(field, 10.0), field.speed_m_s, 1e-12);
  EXPECT_NEAR(log_law_speed(town, 100.0), log_law_speed(field, 100.0), 1e-12);
  for (double z : {5.0, 10.0, 30.0, 60.0}) EXPECT_LT(log_law_speed(town, z), log_law_speed(field, z)) << z;
}

TEST(WindGrid, OneOrTwoThreadsGiveTheSameWind) {
  // Issue #3: bit-identical with 1 or 2 threads (fixed chunks, sums in chunk order). The grid
  // is large enough (73728 cells) that the solver does use a second thread.
  WindGridModel g = make_wind_grid(64, 32, 36, 2.5);
  add_solid_box(g, Vec3(60, 30, 0), Vec3(90, 50, 20));
  WindInflow in;
  WindSolverSettings one, two;
  one.threads = 1;
  two.threads = 2;
  WindGridState a = make_wind_state(g, in), b = make_wind_state(g, in);
  for (int i = 0; i < 4; ++i) {
    const WindStepStats sa = wind_step(g, a, in, 0.2, one);
    const WindStepStats sb = wind_step(g, b, in, 0.2, two);
    ASSERT_EQ(sa.iterations, sb.iterations);
  }
  EXPECT_EQ(wind_state_hash(a), wind_state_hash(b));
}

// The solver keeps its vectors with the grid's structure, shared by every state on that grid:
// each projection must start from its own state's pressure, whatever the one before left there
// (a match's wind and a copy of it stepped in turn, as a replay's seek or a rollback does).
TEST(WindGrid, StatesOnOneGridSteppedInTurnGiveTheWindEachGivesAlone) {
  WindGridModel g = make_wind_grid(48, 24, 24, 2.5);
  add_solid_box(g, Vec3(50, 20, 0), Vec3(70, 40, 15));
  WindInflow calm, gusty;
  gusty.gustiness = 0.3;
  gusty.gust_seed = 9;
  for (int threads : {1, 2}) {
    WindSolverSettings st;
    st.threads = threads;
    WindGridState a = make_wind_state(g, calm), b = make_wind_state(g, gusty);
    WindGridState a_alone = a, b_alone = b;
    for (int i = 0; i < 3; ++i) {
      wind_step(g, a, calm, 0.3, st);
      wind_step(g, b, gusty, 0.3, st);
    }
    for (int i = 0; i < 3; ++i) wind_step(g, a_alone, calm, 0.3, st);
    for (int i = 0; i < 3; ++i) wind_step(g, b_alone, gusty, 0.3, st);
    EXPECT_EQ(wind_state_hash(a), wind_state_hash(a_alone)) << threads << " threads";
    EXPECT_EQ(wind_state_hash(b), wind_state_hash(b_alone)) << threads << " threads";
  }
}

// The projection's AVX2 kernels (the Poisson stencil, the red-black smoother) do the plain
// loops' operations lane by lane, so the wind must be the same to the bit with them or without:
// on rows that do not split into eights, around a building, with gusts, on one thread (the
// smoother's blended stores) and on two (its masked ones: the level is shared out).
TEST(WindGrid, TheProjectionsWideKernelsGiveThePlainWindToTheBit) {
  if (!wide_kernels_available()) GTEST_SKIP() << "this CPU has no AVX2: only the plain kernels run";
  WindGridModel g = make_wind_grid(45, 37, 29, 2.5);
  add_solid_box(g, Vec3(40, 30, 0), Vec3(60, 52, 22));
  WindInflow in;
  in.gustiness = 0.2;
  for (int threads : {1, 2}) {
    WindSolverSettings wide, plain;
    wide.threads = plain.threads = threads;
    plain.wide_kernels = false;
    WindGridState a = make_wind_state(g, in), b = a;
    for (int i = 0; i < 4; ++i) {
      const WindStepStats sa = wind_step(g, a, in, 0.5, wide);
      const WindStepStats sb = wind_step(g, b, in, 0.5, plain);
      ASSERT_EQ(sa.iterations, sb.iterations) << threads << " threads, step " << i;
      ASSERT_GT(sa.iterations, 0);
    }
    EXPECT_EQ(wind_state_hash(a), wind_state_hash(b)) << threads << " threads";
  }
}

// The gusts as wind_grid.cpp's comments describe them, written out directly rather than split
// into a part of time and a part of place as the model does: eight waves, each with a period
// (4 to 60 s), a lateral wavelength (60 to 400 m) and a phase drawn in that order from the
// seed's Rng, of amplitude sqrt(2/8) sigma, sin(2 pi (t / period + across / wavelength) + phase
// + 0.02 z); the multiplier 1 + their sum, not below 0.
double gust_factor_by_hand(const WindInflow& in, double t, double across, double z) {
  Rng rng(in.gust_seed);
  double sum = 0.0;
  for (int m = 0; m < 8; ++m) {
    const double period = rng.uniform(4.0, 60.0), wavelength = rng.uniform(60.0, 400.0);
    const double phase = rng.uniform(0.0, 2.0 * kPi);
    sum += std::sqrt(2.0 / 8.0) * in.gustiness *
           std::sin(2.0 * kPi * (t / period + across / wavelength) + phase + 0.02 * z);
  }
  return std::max(0.0, 1.0 + sum);
}

TEST(WindGrid, GustsAreSeededAndHaveTheirIntensity) {
  WindInflow in;
  in.gustiness = 0.15;
  // Over a long record the multiplier averages 1 with standard deviation ~ the gustiness
  // (a sum of waves of amplitude sqrt(2/N) sigma has variance sigma^2).
  double sum = 0, sum2 = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double f = gust_factor(in, 0.1 * i, 30.0, 10.0);
    sum += f;
    sum2 += f * f;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.0, 0.02);
  EXPECT_NEAR(sd, 0.15, 0.03);
  // Reproducible from the seed: the same as the waves written out by hand from the seed alone,
  // for two seeds; different for another seed, varying across the face.
  WindInflow other = in;
  other.gust_seed = 2;
  for (const WindInflow& w : {in, other}) {
    for (const Vec3& p : {Vec3(12.3, 40.0, 10.0), Vec3(0.0, 0.0, 2.0), Vec3(250.7, -130.0, 35.0)}) {
      EXPECT_NEAR(gust_factor(w, p.x(), p.y(), p.z()), gust_factor_by_hand(w, p.x(), p.y(), p.z()), 1e-12)
          << "seed " << w.gust_seed << ", t " << p.x() << " s, across " << p.y() << " m, z " << p.z() << " m";
    }
  }
  EXPECT_NE(gust_factor(in, 12.3, 40.0, 10.0), gust_factor(other, 12.3, 40.0, 10.0));
  EXPECT_NE(gust_factor(in, 12.3, 40.0, 10.0), gust_factor(in, 12.3, 140.0, 10.0));
  in.gustiness = 0.0;
  EXPECT_EQ(gust_factor(in, 12.3, 40.0, 10.0), 1.0);
}

TEST(WindGrid, GustsMakeTheWindAliveInsideTheArena) {
  WindGridModel g = make_wind_grid(32, 16, 10, 4.0);
  for (double gustiness : {0.0, 0.15}) {
    WindInflow in;
    in.gustiness = gustiness;
    WindGridState s = make_wind_state(g, in);
    double lo = 1e9, hi = 0;
    for (int i = 0; i < 300; ++i) {
      wind_step(g, s, in, 0.2);
      if (i < 100) continue;  // the first gusts cross the arena
      const double v = sample_wind(g, s, Vec3(64, 32, 10)).norm();
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
    if (gustiness == 0.0) {
      EXPECT_LT(hi - lo, 0.01 * in.speed_m_s);
    } else {
      EXPECT_GT(hi - lo, 0.1 * in.speed_m_s) << "speed from " << lo << " to " << hi;
    }
  }
}

TEST(WindGrid, BatchedSamplingMatchesOnePointAtATime) {
  WindGridModel g = make_wind_grid(24, 12, 10, 2.0);
  add_solid_box(g, Vec3(14, 8, 0), Vec3(20, 16, 8));
  WindInflow in;
  in.gustiness = 0.1;
  WindGridState s = make_wind_state(g, in);
  for (int i = 0; i < 5; ++i) wind_step(g, s, in, 0.25);
  std::vector<Vec3> points, out;
  // Inside, outside on every side (the clamp), and a count that does not split into fours (the
  // AVX2 path takes four at a time).
  for (int i = 0; i < 503; ++i) points.emplace_back(0.1 * i - 3.0, 0.05 * i - 2.0, 0.03 * i - 1.0);
  sample_wind_batch(g, s, points, out, 2);
  ASSERT_EQ(out.size(), points.size());
  for (std::size_t i = 0; i < points.size(); ++i) EXPECT_EQ(out[i], sample_wind(g, s, points[i])) << i;
}

TEST(WindGrid, AScheduleTurnsAndChangesTheWindOverItsRamp) {
  WindInflow base;
  base.speed_m_s = 6.0;
  base.direction_deg = 350.0;
  const std::vector<WindChange> schedule = {{10.0, 4.0, 8.0, 20.0}, {30.0, 0.0, 4.0, 200.0}};
  EXPECT_EQ(inflow_at(base, schedule, 5.0).direction_deg, 350.0);
  // Halfway through the first ramp: the shorter way round, 350 -> 20 through 0.
  const WindInflow mid = inflow_at(base, schedule, 12.0);
  EXPECT_NEAR(mid.direction_deg, 365.0, 1e-12);
  EXPECT_NEAR(mid.speed_m_s, 7.0, 1e-12);
  EXPECT_NEAR(std::fmod(inflow_at(base, schedule, 20.0).direction_deg, 360.0), 20.0, 1e-12);
  // A change without a ramp is a step.
  EXPECT_NEAR(std::fmod(inflow_at(base, schedule, 30.5).direction_deg + 360.0, 360.0), 200.0, 1e-9);
  EXPECT_NEAR(inflow_at(base, schedule, 30.5).speed_m_s, 4.0, 1e-12);
}

}  // namespace
}  // namespace kenka
