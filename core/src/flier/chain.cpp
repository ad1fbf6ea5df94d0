#include "kenka/chain.hpp"

#include <algorithm>
#include <cmath>

#include "platform/wide_kernels.hpp"

namespace kenka {

double ChainState::length_m() const {
  double l = 0.0;
  for (double r : rest_m) l += r;
  return l;
}

ChainState make_straight_chain(const Vec3& a, const Vec3& b, double rest_length_m, int segments) {
  ChainState c;
  const int n = std::max(1, segments);
  for (int j = 0; j <= n; ++j) {
    c.x.push_back(a + (b - a) * (static_cast<double>(j) / n));
    c.v.push_back(Vec3::Zero());
    c.material_m.push_back(rest_length_m * (1.0 - static_cast<double>(j) / n));
  }
  c.rest_m.assign(n, rest_length_m / n);
  c.tension_n.assign(n, 0.0);
  return c;
}

KENKA_CHAIN_CLONES double max_strain(const ChainState& c) {
  // Called every substep on every line: the square root and the division only where the
  // strain may be the largest so far. The squared test lets through every segment the exact
  // one would take, and a few more (its margin, 1e-12 of the squared length, is far above the
  // rounding of either), so the result is that of the exact test on every segment.
  double worst = 0.0;
  double bound = 1.0 - 1e-12;  // (1 + worst)^2 (1 - 1e-12)
  const Vec3* x = c.x.data();
  const double* rest = c.rest_m.data();
  for (std::size_t i = 0; i < c.rest_m.size(); ++i) {
    const double len2 = (x[i + 1] - x[i]).squaredNorm();
    if (!(len2 > bound * (rest[i] * rest[i]))) continue;
    const double len = std::sqrt(len2);
    if (len - rest[i] > worst * rest[i]) {
      worst = std::max(worst, len / rest[i] - 1.0);
      bound = (1.0 + worst) * (1.0 + worst) * (1.0 - 1e-12);
    }
  }
  return worst;
}

}  // namespace kenka
