// The shared wind (paper, section 4.1): Stam's stable fluids on a coarse regular grid over the
// arena, one-way coupled (the wind moves kites and lines, they do not move it), driven by an
// atmospheric boundary-layer inflow on the upwind faces. Staggered (MAC) grid: u on the faces
// normal to x, v normal to y, w normal to z; cell (i, j, k) spans [i, i+1) dx and so on from
// the origin. First increment of issue #3: advection, boundaries, projection, sampling.
#pragma once

#include <cstdint>
#include <vector>

#include "kenka/math.hpp"

namespace kenka {

// Immutable: the grid and the solid cells (terrain, buildings).
struct WindGridModel {
  int nx = 0, ny = 0, nz = 0;
  double dx_m = 1.0;
  Vec3 origin_m = Vec3::Zero();
  std::vector<std::uint8_t> solid;  // nx*ny*nz, 1 = solid cell

  int cell(int i, int j, int k) const { return i + nx * (j + ny * k); }
  bool is_solid(int i, int j, int k) const;  // outside the grid counts as not solid
};

WindGridModel make_wind_grid(int nx, int ny, int nz, double dx_m, const Vec3& origin_m = Vec3::Zero());
// Marks the cells whose centres lie inside the box [lo, hi] (world metres) as solid.
void add_solid_box(WindGridModel& grid, const Vec3& lo_m, const Vec3& hi_m);

// The wind arriving at the arena: a neutral atmospheric boundary layer, the log law
// u(z) = (u* / kappa) ln(z / z0), kappa = 0.4, toward `direction_deg` (from +x, counter-
// clockwise). `speed_m_s` is the weather's wind: what it blows at `reference_height_m` over
// open country (z0 = 0.03 m, where weather stations measure it). Over other ground the same
// weather blows the same speed at the blending height, above which the ground no longer
// matters, and follows that ground's log law below it; so a town has less wind than a field
// at every height below the blending height.
struct WindInflow {
  double speed_m_s = 6.0;
  double direction_deg = 0.0;
  double roughness_m = 0.03;  // z0: open farmland 0.03, mown grass 0.0024, water 0.0002, towns ~1
  double reference_height_m = 10.0;
  double blending_height_m = 100.0;
  // Gusts: the inflow's speed varies by this fraction (turbulence intensity sigma_u / U; open
  // country near the ground: ~0.15-0.2) as a seeded sum of waves travelling with the wind,
  // periods 4 to 60 s, so the same seed gives the same gusts. 0: steady.
  double gustiness = 0.0;
  std::uint64_t gust_seed = 1;
};
constexpr double kOpenCountryRoughness_m = 0.03;

// A change of the weather during a match (the paper's Fig. 11 turns the wind mid-flight): from
// `time_s` on, by the wind's own clock, the wind turns and changes speed linearly over
// `ramp_s` to the new values.
struct WindChange {
  double time_s = 0.0;
  double ramp_s = 5.0;
  double speed_m_s = 6.0;
  double direction_deg = 0.0;
};
// The inflow at wind time t: `base` with the changes applied in the order given (the shorter
// way round when turning).
WindInflow inflow_at(const WindInflow& base, const std::vector<WindChange>& schedule, double t_s);

// The gust multiplier of the inflow at time t and at a point across the inflow face
// (`across_m`) and height: mean 1, standard deviation `gustiness` over time.
double gust_factor(const WindInflow& inflow, double t_s, double across_m, double height_m);
double log_law_speed(const WindInflow& inflow, double height_m);
Vec3 inflow_velocity(const WindInflow& inflow, double height_m);

// The changing part: face velocities and the pressure (kept to warm-start the next solve).
struct WindGridState {
  std::vector<float> u, v, w;  // (nx+1)*ny*nz, nx*(ny+1)*nz, nx*ny*(nz+1)
  std::vector<float> pressure;  // nx*ny*nz, p dt / rho
  std::uint64_t steps = 0;
  double time_s = 0.0;  // the wind's own clock: gusts follow it
};

// The inflow profile everywhere (solid faces at rest), projected to be divergence-free.
WindGridState make_wind_state(const WindGridModel& grid, const WindInflow& inflow);

struct WindSolverSettings {
  double divergence_tolerance = 1e-4;  // max |div u| dx / U_ref after projection
  int max_iterations = 2000;
  int threads = 2;  // results are bit-identical whatever the count (parallel_chunks.hpp)
  // Conjugate gradients (the solver); Jacobi iteration only as the benchmarks' baseline.
  enum class Method { ConjugateGradient, Jacobi } method = Method::ConjugateGradient;
};

struct WindStepStats {
  int iterations = 0;
  double max_divergence = 0.0;  // max |div u| dx / U_ref after the step
  double rms_divergence = 0.0;
};

// One step of dt_s: boundaries, semi-Lagrangian advection (RK2 back-trace), boundaries,
// pressure projection (conjugate gradients, warm-started).
WindStepStats wind_step(const WindGridModel& grid, WindGridState& state, const WindInflow& inflow, double dt_s,
                        const WindSolverSettings& settings = {});

// Trilinear velocity at a world point (clamped to the grid).
Vec3 sample_wind(const WindGridModel& grid, const WindGridState& state, const Vec3& p_m);
// The same for many points at once (all the nodes of all lines and tails), on `threads`.
void sample_wind_batch(const WindGridModel& grid, const WindGridState& state, const std::vector<Vec3>& points_m,
                       std::vector<Vec3>& out, int threads = 1);

// max and RMS of |div u| dx / u_ref over the fluid cells.
void measure_divergence(const WindGridModel& grid, const WindGridState& state, double u_ref, double& max_out,
                        double& rms_out);

std::uint64_t wind_state_hash(const WindGridState& state);

}  // namespace kenka
