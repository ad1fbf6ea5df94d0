// The shared wind (paper, section 4.1): Stam's stable fluids on a coarse regular grid over the
// arena, one-way coupled (the wind moves kites and lines, they do not move it), driven by an
// atmospheric boundary-layer inflow on the upwind faces. Staggered (MAC) grid: u on the faces
// normal to x, v normal to y, w normal to z; cell (i, j, k) spans [i, i+1) dx and so on from
// the origin.
#pragma once

#include <cstdint>
#include <vector>

#include "kenka/math.hpp"
#include "kenka/wind_workspace.hpp"

namespace kenka {

// What the grid's outer faces are. OpenAir (arenas): the wind comes in by the upwind sides and
// leaves by the others and by the top; the ground is closed. Box (a closed tank, for checks
// against laboratory flows: the Taylor-Green vortex, the lid-driven cavity): all six faces are
// walls and the top one slides at `lid_velocity_m_s`.
struct WindBoundaries {
  enum class Kind { OpenAir, Box } kind = Kind::OpenAir;
  Vec3 lid_velocity_m_s = Vec3::Zero();
  // Walls and solid cells hold the tangential wind at rest under viscosity (no slip); otherwise
  // it slides along them (free slip). Only matters with a viscosity. A grid one cell thick in a
  // direction is a 2-D flow, and its two walls across that direction always slide.
  bool no_slip = false;
};

// Immutable: the grid, the solid cells (terrain, buildings), the porous cells (trees) and the
// air's properties.
struct WindGridModel {
  int nx = 0, ny = 0, nz = 0;
  double dx_m = 1.0;
  Vec3 origin_m = Vec3::Zero();
  std::vector<std::uint8_t> solid;  // nx*ny*nz, 1 = solid cell
  // Trees as porous drag: per cell the drag coefficient times the leaf area per volume,
  // Cd * a (1/m); the wind in the cell loses speed as du/dt = -Cd a |u| u. 0: clear air. Empty
  // vector: no trees anywhere.
  std::vector<float> canopy_drag_per_m;
  // Kinematic viscosity, diffused implicitly. The air's own 1.5e-5 m^2/s does nothing at metre
  // cells, so arenas leave it 0 and rely on the advection's numerical viscosity.
  double viscosity_m2_s = 0.0;
  WindBoundaries boundaries;

  int cell(int i, int j, int k) const { return i + nx * (j + ny * k); }
  bool is_solid(int i, int j, int k) const;  // outside the grid counts as not solid
};

WindGridModel make_wind_grid(int nx, int ny, int nz, double dx_m, const Vec3& origin_m = Vec3::Zero());
// Marks the cells whose centres lie inside the box [lo, hi] (world metres) as solid.
void add_solid_box(WindGridModel& grid, const Vec3& lo_m, const Vec3& hi_m);
// Adds porous drag Cd * a (1/m) to the cells whose centres lie inside [lo, hi].
void add_canopy_box(WindGridModel& grid, const Vec3& lo_m, const Vec3& hi_m, double drag_per_m);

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

// The changing part: face velocities and the pressure (kept to warm-start the next solve: the
// last step's, corrected for the divergence it left unless WindSolverSettings::warm_start says
// otherwise).
struct WindGridState {
  std::vector<float> u, v, w;   // (nx+1)*ny*nz, nx*(ny+1)*nz, nx*ny*(nz+1)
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
  // Conjugate gradients preconditioned by a multigrid V-cycle (the solver); conjugate gradients
  // with the diagonal alone and plain Jacobi iteration as the benchmarks' baselines.
  enum class Method { MultigridCG, DiagonalCG, Jacobi } method = Method::MultigridCG;
  // Semi-Lagrangian advection (Stam 1999) or its MacCormack correction (Selle et al., J. Sci.
  // Comput. 35, 2008: one step forward, one back, half the round trip's error taken off, the
  // result limited to the values it was interpolated from), which diffuses much less.
  enum class Advection { SemiLagrangian, MacCormack } advection = Advection::SemiLagrangian;
  // The semi-Lagrangian back-trace: one Euler step with each face's own velocity, or a midpoint
  // (RK2) step through cell-centred velocities, three times the reads (MacCormack uses it).
  enum class Trace { Euler, Midpoint } trace = Trace::Euler;
  // The AVX2 kernels (the Euler trace's advection) where the CPU has them; they give the plain
  // kernels' values to the bit, so this changes the speed only.
  bool wide_kernels = true;
  // The pressure kept to warm-start the next step's solve: the one just applied (Last), or that
  // plus a rough estimate of what the divergence it leaves will ask of the next step
  // (WithLeftover: 61 % of the standard match's wind steps iterated without it, 1.6 % with it;
  // wind_projection.cpp).
  enum class WarmStart { Last, WithLeftover } warm_start = WarmStart::WithLeftover;
  // The divergence left after the step, in WindStepStats (a pass over the grid: about 5 % of a
  // step; the simulation's own steps skip it, as nothing reads it there).
  bool measure_divergence = true;
};
// Whether this CPU runs the wide kernels (AVX2 on x86-64).
bool wide_kernels_available();

struct WindStepStats {
  int iterations = 0;
  double max_divergence = 0.0;  // max |div u| dx / U_ref after the step (0 unless measured)
  double rms_divergence = 0.0;
};

// One step of dt_s: boundaries, advection (semi-Lagrangian), canopy drag, viscosity, boundaries,
// pressure projection (multigrid-preconditioned conjugate gradients, warm-started), in the
// scratch of `workspace` (kept for the next step of the same grid).
WindStepStats wind_step(const WindGridModel& grid, WindGridState& state, const WindInflow& inflow, double dt_s,
                        const WindSolverSettings& settings, WindWorkspace& workspace);
// The same in a workspace of its own, built for this one step (the multigrid hierarchy among
// it): for a single step; a loop holds a WindWorkspace.
WindStepStats wind_step(const WindGridModel& grid, WindGridState& state, const WindInflow& inflow, double dt_s,
                        const WindSolverSettings& settings = {});

// Trilinear velocity at a world point (clamped to the grid).
Vec3 sample_wind(const WindGridModel& grid, const WindGridState& state, const Vec3& p_m);
// The same for many points at once (all the nodes of all lines and tails), on `threads`.
void sample_wind_batch(const WindGridModel& grid, const WindGridState& state, const std::vector<Vec3>& points_m,
                       std::vector<Vec3>& out, int threads = 1);

// The speed that divergence is measured against: the inflow's speed, or a box's lid speed.
double reference_speed(const WindGridModel& grid, const WindInflow& inflow);
// max and RMS of |div u| dx / u_ref over the fluid cells (the same figures on any thread count).
void measure_divergence(const WindGridModel& grid, const WindGridState& state, double u_ref, double& max_out,
                        double& rms_out, int threads = 1);

// FNV-1a over the wind's fields, its clock aside (step/state_hash.cpp, as state_hash() takes
// them): bit-identical winds, same hash.
std::uint64_t wind_state_hash(const WindGridState& state);

}  // namespace kenka
