#include "kenka/chain.hpp"

#include <algorithm>
#include <cmath>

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

double max_strain(const ChainState& c) {
  // Called every substep on every line: the division only where the strain may be the
  // largest so far.
  double worst = 0.0;
  const Vec3* x = c.x.data();
  const double* rest = c.rest_m.data();
  for (std::size_t i = 0; i < c.rest_m.size(); ++i) {
    const double len = std::sqrt((x[i + 1] - x[i]).squaredNorm());
    if (len - rest[i] > worst * rest[i]) worst = std::max(worst, len / rest[i] - 1.0);
  }
  return worst;
}

}  // namespace kenka
