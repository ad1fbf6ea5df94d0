// The multigrid's leftover guess (Multigrid::leftover_guess), the rough approximate inverse the
// projection adds to the pressure it keeps: nothing to answer leaves the pressure as it is, and
// a leftover divergence of the kind the wind leaves must be partly answered (the warm start
// needs no more: what the guess misses is the next step's to answer, and the steps do not let it
// build up), on a grid with the wind's open outflow and top.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "wind/wind_poisson.hpp"

namespace kenka::detail {
namespace {

struct Grid {
  static constexpr int nx = 32, ny = 16, nz = 24;
  // The wind's sides: the outflow face (x high) and the top open (phi = 0 outside).
  Multigrid mg{nx, ny, nz, std::vector<std::uint8_t>(nx* ny* nz, 1), OpenSides{false, true, false, false, false, true}};
  const PoissonLevel& L = mg.finest();
  std::vector<float> padded() const { return std::vector<float>(L.size(), 0.0f); }
};

double rms(const PoissonLevel& L, const std::vector<float>& v) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t c = 0; c < v.size(); ++c) {
    if (L.diag[c] > 0.0f) {
      sum += static_cast<double>(v[c]) * v[c];
      ++n;
    }
  }
  return std::sqrt(sum / n);
}

double max_abs(const PoissonLevel& L, const std::vector<float>& v) {
  double m = 0.0;
  for (std::size_t c = 0; c < v.size(); ++c)
    m = L.diag[c] > 0.0f ? std::max(m, std::abs(static_cast<double>(v[c]))) : m;
  return m;
}

// r - A (guess - x): what the guess leaves of r.
std::vector<float> left_after(Grid& grid, const std::vector<float>& r, const std::vector<float>& x,
                              const std::vector<float>& out_unpadded) {
  const PoissonLevel& L = grid.L;
  std::vector<float> d = grid.padded(), ad = grid.padded();
  for (int k = 0; k < Grid::nz; ++k) {
    for (int j = 0; j < Grid::ny; ++j) {
      for (int i = 0; i < Grid::nx; ++i) {
        const int c = L.at(i, j, k);
        d[c] = out_unpadded[i + Grid::nx * (j + Grid::ny * k)] - x[c];
      }
    }
  }
  apply_poisson(L, d.data(), ad.data(), 0, L.rows(), false);
  for (std::size_t c = 0; c < r.size(); ++c) ad[c] = L.diag[c] > 0.0f ? r[c] - ad[c] : 0.0f;
  return ad;
}

TEST(WindMultigrid, NoLeftoverLeavesThePressureAsItIs) {
  Grid grid;
  std::vector<float> x = grid.padded(), r = grid.padded();
  for (int k = 0; k < Grid::nz; ++k) {
    for (int j = 0; j < Grid::ny; ++j) {
      for (int i = 0; i < Grid::nx; ++i) x[grid.L.at(i, j, k)] = 0.01f * static_cast<float>(i - 2 * j + k);
    }
  }
  std::vector<float> out(Grid::nx * Grid::ny * Grid::nz, -1.0f);
  grid.mg.leftover_guess(r.data(), x.data(), out.data(), 0.2f, 1.0f, 1, false);
  for (int k = 0; k < Grid::nz; ++k) {
    for (int j = 0; j < Grid::ny; ++j) {
      for (int i = 0; i < Grid::nx; ++i) ASSERT_EQ(out[i + Grid::nx * (j + Grid::ny * k)], x[grid.L.at(i, j, k)]);
    }
  }
}

// A grid of four cells a side or fewer has no coarser level: the guess is the Jacobi step alone.
TEST(WindMultigrid, AGridWithoutACoarserLevelGuessesByTheJacobiStepAlone) {
  constexpr int nx = 4, ny = 3, nz = 4;
  Multigrid mg(nx, ny, nz, std::vector<std::uint8_t>(nx * ny * nz, 1),
               OpenSides{false, true, false, false, false, true});
  const PoissonLevel& L = mg.finest();
  std::vector<float> x(L.size(), 0.0f), r(L.size(), 0.0f), out(nx * ny * nz, 0.0f);
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        x[L.at(i, j, k)] = 0.5f + static_cast<float>(i);
        r[L.at(i, j, k)] = 1e-3f * static_cast<float>(j + 1);
      }
    }
  }
  mg.leftover_guess(r.data(), x.data(), out.data(), 0.2f, 1.0f, 1, false);
  for (int k = 0; k < nz; ++k) {
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        const int c = L.at(i, j, k);
        ASSERT_EQ(out[i + nx * (j + ny * k)], x[c] + (0.2f * 0.0f + 1.0f * (L.inv_diag[c] * r[c])));
      }
    }
  }
}

// What a step of the standard match's wind leaves lies in the layers at its open faces (bench/
// RESULTS.md, session 21): here a checkerboard in the layer under the open top, and a bump a few
// cells wide against the outflow face. For a broad, smooth leftover the guess is poor (its coarse
// part, piecewise constant, leaves steps between the coarse cells: a swell spanning this grid
// has its rms residual doubled), which the match's leftovers do not have; a full V-cycle with the
// conjugate gradients' step would serve there, at three times the cost.
TEST(WindMultigrid, TheLeftoverGuessAnswersPartOfWhatTheWindsOpenFacesLeave) {
  Grid grid;
  const PoissonLevel& L = grid.L;
  std::vector<float> top = grid.padded(), outflow = grid.padded();
  for (int k = 0; k < Grid::nz; ++k) {
    for (int j = 0; j < Grid::ny; ++j) {
      for (int i = 0; i < Grid::nx; ++i) {
        if (k == Grid::nz - 1) top[L.at(i, j, k)] = ((i + j) % 2 == 0 ? 1e-3f : -1e-3f);
        const double d2 =
            (i - (Grid::nx - 1.0)) * (i - (Grid::nx - 1.0)) + (j - 8.0) * (j - 8.0) + (k - 12.0) * (k - 12.0);
        outflow[L.at(i, j, k)] = static_cast<float>(1e-3 * std::exp(-d2 / 4.0));
      }
    }
  }
  const std::vector<float> x = grid.padded();
  std::vector<float> out(Grid::nx * Grid::ny * Grid::nz);
  for (const std::vector<float>* r : {&top, &outflow}) {
    grid.mg.leftover_guess(r->data(), x.data(), out.data(), 0.2f, 1.0f, 1, false);
    const std::vector<float> left = left_after(grid, *r, x, out);
    // When written: under the top 1e-3 -> 7.3e-4 at worst, rms 0.68 of it; at the outflow 1e-3
    // -> 4.8e-4, rms 0.74.
    const char* what = r == &top ? "under the top" : "at the outflow";
    EXPECT_LT(max_abs(L, left), 0.8 * max_abs(L, *r)) << what;
    EXPECT_LT(rms(L, left), 0.8 * rms(L, *r)) << what;
  }
}

}  // namespace
}  // namespace kenka::detail
