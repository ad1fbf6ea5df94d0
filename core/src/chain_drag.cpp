// Air drag on the nodes of lines and tails, as coefficients for an implicit update.
// Line (cylinder): Hoerner's cross-flow principle, only the flow normal to the line drags,
// F = 1/2 rho C_D d l |U_n| U_n, with C_D(Re) for a circular cylinder from White (1991):
// 1.45 at Re 100, 1.2 at Re 300, 1.0 at Re 1000 (linear in log10 Re, held outside).
// Tail (ribbon): no published tail drag data was found, so a ribbon segment is a small flat
// plate: normal force 1/2 rho C_N(a) S |U|^2 with Hoerner's C_N and Lindenburg's aspect-ratio
// term, C_N = C_d90 [1/(0.56 + 0.44 sin a) - 0.41 (1 - exp(-17/AR))] sin a, C_d90 = 2.0
// (the 2-D plate), plus skin friction on both faces, C_f = 0.455 / (log10 Re)^2.58.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "stages.hpp"

namespace kenka::detail {

namespace {

// log10 of a normal positive x to about 1e-13, inline: the line's drag takes one per node and
// substep, and the library's log10 was a tenth of a flight's time. x = m 2^e with m in
// [1/sqrt 2, sqrt 2), ln m = 2 atanh s = 2 (s + s^3/3 + s^5/5 + ...) with s = (m - 1)/(m + 1),
// |s| <= 0.1716: the terms to s^13 leave less than 5e-13.
double log10_inline(double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  int e = static_cast<int>((bits >> 52) & 0x7ff) - 1023;
  double m = std::bit_cast<double>((bits & 0x000fffffffffffffull) | 0x3ff0000000000000ull);  // [1, 2)
  if (m > 1.4142135623730951) {
    m *= 0.5;
    ++e;
  }
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  const double series =
      s * (1.0 + s2 * (1.0 / 3 + s2 * (1.0 / 5 + s2 * (1.0 / 7 + s2 * (1.0 / 9 + s2 * (1.0 / 11 + s2 / 13))))));
  constexpr double kLn2 = 0.6931471805599453, kInvLn10 = 0.4342944819032518;
  return (2.0 * series + e * kLn2) * kInvLn10;
}

double cylinder_cd(double re) {
  // Points of White (1991), linear in log10(Re) between them: log10 100 = 2, log10 300 = 2.477,
  // log10 1000 = 3.
  if (re <= 100.0) return 1.45;
  if (re >= 1000.0) return 1.0;
  constexpr double kLg300 = 2.4771212547196624;
  constexpr double kSlopeLow = (1.2 - 1.45) / (kLg300 - 2.0), kSlopeHigh = (1.0 - 1.2) / (3.0 - kLg300);
  const double lg = log10_inline(re);
  if (lg < kLg300) return 1.45 + (lg - 2.0) * kSlopeLow;
  return 1.2 + (lg - kLg300) * kSlopeHigh;
}

}  // namespace

NodeDrag chain_node_drag(const Model& model, const ChainMaterial& mat, const ChainState& c, int j, const Vec3& wind) {
  const int last = static_cast<int>(c.x.size()) - 1;
  const Vec3 a = c.x[std::max(0, j - 1)];
  const Vec3 b = c.x[std::min(last, j + 1)];
  Vec3 t = b - a;
  const double tn = t.norm();
  t = tn > 0.0 ? Vec3(t / tn) : Vec3(0.0, 0.0, 1.0);
  const double len = 0.5 * ((j > 0 ? c.rest_m[j - 1] : 0.0) + (j < last ? c.rest_m[j] : 0.0));
  const Vec3 u = wind - c.v[j];
  const double ut = u.dot(t);
  const Vec3 un = u - ut * t;
  const double un_norm = un.norm();
  const double rho = model.env.air_density_kg_m3;
  const double nu = model.env.air_kinematic_viscosity_m2_s;
  NodeDrag d{t, 0.0, 0.0};
  if (mat.drag == ChainDrag::Cylinder) {
    const double re = un_norm * mat.width_m / nu;
    d.normal_coef = 0.5 * rho * cylinder_cd(re) * mat.width_m * len * un_norm;
    return d;
  }
  const double speed = u.norm();
  if (speed < 1e-9 || len <= 0.0) return d;
  const double sin_a = un_norm / speed;
  const double ar = mat.width_m / len;
  const double cn = 2.0 * (1.0 / (0.56 + 0.44 * sin_a) - 0.41 * (1.0 - std::exp(-17.0 / ar))) * sin_a;
  const double area = mat.width_m * len;
  // Normal force 1/2 rho C_N S |U|^2 along U_n: as a coefficient on U_n.
  if (un_norm > 1e-9) d.normal_coef = 0.5 * rho * cn * area * speed * speed / un_norm;
  const double re = std::max(speed * len / nu, 10.0);
  const double lg = std::log10(re);
  const double cf = 0.455 / std::pow(lg, 2.58);
  d.tangent_coef = 0.5 * rho * cf * 2.0 * area * speed;
  return d;
}

}  // namespace kenka::detail
