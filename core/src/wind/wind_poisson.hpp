// The pressure Poisson system of the wind grid, at one level of resolution, stored on the full
// grid with a layer of ghost cells around it that always hold zero. Unknowns live on the fluid
// cells; solid cells and the ghosts hold zero, so the 7-point stencil needs no branches:
//   (A x)_c = diag_c x_c - sum of the six neighbours' x,
// where diag_c counts the cell's open faces: faces to fluid neighbours, and faces that open to
// the outside, where phi = 0 (outflow sides, the open top: Dirichlet). Closed faces (walls, the
// ground, inflow faces, solid neighbours: Neumann) count for nothing and their neighbour is a
// zero. A = dx^2 times the negative Laplacian, symmetric, definite as long as one face opens
// to the outside, and semi-definite with the constants as null space in a closed box.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace kenka::detail {

// Which of the six outer sides open to the outside (phi = 0): x_lo, x_hi, y_lo, y_hi, z_lo, z_hi.
using OpenSides = std::array<bool, 6>;

struct PoissonLevel {
  int nx = 0, ny = 0, nz = 0;
  int sx = 0, sxy = 0;      // strides of the padded layout
  std::vector<float> diag;  // padded; 0 on solid cells and ghosts
  std::vector<float> inv_diag;
  int fluid_cells = 0;

  std::size_t size() const { return diag.size(); }
  int at(int i, int j, int k) const { return (i + 1) + sx * (j + 1) + sxy * (k + 1); }
  int rows() const { return ny * nz; }
  int row_start(int r) const { return at(0, r % ny, r / ny); }
};

// A level from its fluid flags (nx*ny*nz, unpadded) and the open sides.
PoissonLevel make_poisson_level(int nx, int ny, int nz, const std::vector<std::uint8_t>& fluid, const OpenSides& open);

// y = A x on the rows [row_begin, row_end); `wide`: eight cells at a time in AVX2 (the caller
// checks that the CPU has it), the same values to the bit.
void apply_poisson(const PoissonLevel& L, const float* x, float* y, int row_begin, int row_end, bool wide);

// The multigrid V-cycle used as the conjugate gradients' preconditioner (McAdams, Sifakis &
// Teran, SCA 2010, "A parallel multigrid Poisson solver for fluids simulation on large grids":
// coarse cells are fluid where any child is, operators rediscretised at each level). Red-black
// Gauss-Seidel smoothing, red then black before the coarse correction and black then red after,
// so that the cycle is a symmetric operator as conjugate gradients need.
class Multigrid {
 public:
  Multigrid() = default;
  Multigrid(int nx, int ny, int nz, const std::vector<std::uint8_t>& fluid, const OpenSides& open);

  const PoissonLevel& finest() const { return levels_.front().poisson; }
  // z = M^-1 r (both on the finest level's padded layout); `wide` as for apply_poisson. z's ghost
  // cells must hold zero (the cycle writes every cell but those, and never clears them).
  void precondition(const float* r, float* z, int threads, bool wide);
  // out = x + coarse_weight * P M1^-1 R r + jacobi_weight * D^-1 r on the finest level's fluid
  // cells (x elsewhere), `out` unpadded (nx * ny * nz, rows of nx): r restricted onto the next
  // level, a V-cycle there from zero, its value given to each child cell (piecewise constant),
  // and a Jacobi step for the part the coarse grid cannot hold. A rough approximate inverse at
  // about a third of a V-cycle's cost, for leftovers near the open faces as the wind's are
  // (wind_multigrid_test.cpp); a broad smooth one it answers badly (the coarse part's steps
  // between coarse cells). The projection keeps it as the next step's warm start
  // (wind_projection.cpp says why).
  void leftover_guess(const float* r, const float* x, float* out, float coarse_weight, float jacobi_weight, int threads,
                      bool wide);

 private:
  struct Level {
    PoissonLevel poisson;
    std::vector<float> x, b, r;  // the finest level's x and b are the caller's z and r
  };
  void cycle(int l, int threads, bool wide, const float* b, float* x);
  // The next level's b from level l's residual r (each coarse cell: half the sum of its children).
  void restrict_onto_next(int l, const float* fine_r, int threads, bool wide);
  std::vector<Level> levels_;
};

}  // namespace kenka::detail
