// The projection's warm start (wind_projection.cpp): the pressure kept for the next step is the
// last phi plus a rough estimate of what the divergence it leaves will ask of that step. Both
// ways the projection must meet its tolerance on every step (incompressibility does not depend
// on the start), the two winds must agree to that tolerance (the same system solved twice, a
// second method), and the corrected start must need far fewer iterations in gusty wind, where
// the leftovers of accepted starts otherwise add up and swing from step to step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "kenka/wind_grid.hpp"

namespace kenka {
namespace {

struct GustyRun {
  int iterations = 0;
  double worst_divergence = 0.0;
  WindGridState state;
};

// The standard match's wind in miniature: 3.125 m cells, 6 m/s with gusts of 0.1, stepped at
// 30 Hz to the match's tolerance (1e-3).
GustyRun run_gusty(WindSolverSettings::WarmStart warm_start, int steps) {
  const WindGridModel g = make_wind_grid(40, 24, 32, 3.125);
  WindInflow in;
  in.speed_m_s = 6.0;
  in.gustiness = 0.1;
  in.gust_seed = 1;
  WindSolverSettings settings;
  settings.divergence_tolerance = 1e-3;
  settings.threads = 1;
  GustyRun run;
  run.state = make_wind_state(g, in);
  // Spun up the same way both times, so that only the steps measured differ.
  WindSolverSettings spin = settings;
  spin.warm_start = WindSolverSettings::WarmStart::Last;
  for (int i = 0; i < 60; ++i) wind_step(g, run.state, in, 1.0 / 30.0, spin);
  settings.warm_start = warm_start;
  for (int i = 0; i < steps; ++i) {
    const WindStepStats st = wind_step(g, run.state, in, 1.0 / 30.0, settings);
    run.iterations += st.iterations;
    run.worst_divergence = std::max(run.worst_divergence, st.max_divergence);
  }
  return run;
}

TEST(WindProjection, TheWarmStartCorrectedForTheLeftoverMeetsTheToleranceWithFarFewerIterations) {
  const int steps = 240;
  const GustyRun last = run_gusty(WindSolverSettings::WarmStart::Last, steps);
  const GustyRun corrected = run_gusty(WindSolverSettings::WarmStart::WithLeftover, steps);
  EXPECT_LE(last.worst_divergence, 1e-3);
  EXPECT_LE(corrected.worst_divergence, 1e-3);
  // 13 against 153 when written.
  EXPECT_LT(3 * corrected.iterations, last.iterations)
      << "corrected " << corrected.iterations << ", last " << last.iterations << " iterations in " << steps << " steps";
  // The same wind either way, to what the tolerance allows (each cell's divergence within a
  // thousandth of the wind's speed): within a hundredth of the 6 m/s after eight seconds (0.003
  // m/s when written).
  double worst = 0.0;
  for (std::size_t f = 0; f < last.state.u.size(); ++f) {
    worst = std::max(worst, static_cast<double>(std::abs(last.state.u[f] - corrected.state.u[f])));
  }
  EXPECT_LT(worst, 0.01 * 6.0);
}

}  // namespace
}  // namespace kenka
