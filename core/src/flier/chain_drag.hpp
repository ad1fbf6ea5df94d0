// Air drag on the nodes of lines and tails, as coefficients for an implicit update.
// Line (cylinder): Hoerner's cross-flow principle, only the flow normal to the line drags,
// F = 1/2 rho C_D d l |U_n| U_n, with C_D(Re) for a circular cylinder from White (1991):
// 1.45 at Re 100, 1.2 at Re 300, 1.0 at Re 1000 (linear in log10 Re, held outside).
// Tail (ribbon): no published tail drag data was found, so a ribbon segment is a small flat
// plate: normal force 1/2 rho C_N(a) S |U|^2 with Hoerner's C_N and Lindenburg's aspect-ratio
// term, C_N = C_d90 [1/(0.56 + 0.44 sin a) - 0.41 (1 - exp(-17/AR))] sin a, C_d90 = 2.0
// (the 2-D plate), plus skin friction on both faces, C_f = 0.455 / (log10 Re)^2.58.
// Private to chain_drag.cpp and its tests.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "flier/flier_stages.hpp"

namespace kenka::detail {

// log10 of a normal positive x to about 1e-13. x = m 2^e with m in [1/sqrt 2, sqrt 2),
// ln m = 2 atanh s = 2 (s + s^3/3 + s^5/5 + ...) with s = (m - 1)/(m + 1), |s| <= 0.1716:
// the terms to s^13 leave less than 5e-13. The polynomial in s^2 is summed in pairs (Estrin's
// scheme), so its multiplications do not wait on each other one by one.
inline double log10_inline(double x) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  int e = static_cast<int>((bits >> 52) & 0x7ff) - 1023;
  double m = std::bit_cast<double>((bits & 0x000fffffffffffffull) | 0x3ff0000000000000ull);  // [1, 2)
  if (m > 1.4142135623730951) {
    m *= 0.5;
    ++e;
  }
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  const double s4 = s2 * s2;
  const double s8 = s4 * s4;
  const double low = (1.0 + s2 * (1.0 / 3)) + s4 * (1.0 / 5 + s2 * (1.0 / 7));
  const double high = (1.0 / 9 + s2 * (1.0 / 11)) + s4 * (1.0 / 13);
  const double series = s * (low + s8 * high);
  constexpr double kLn2 = 0.6931471805599453, kInvLn10 = 0.4342944819032518;
  return (2.0 * series + e * kLn2) * kInvLn10;
}

inline double cylinder_cd(double re) {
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

#if defined(__SSE2__)
// log10_inline and cylinder_cd for two values at once (SSE2, baseline on x86-64), each operation
// the scalar one's in the same order, so the same bits: the exponent field is read as a double
// through 2^52 + e (exact), and the branches are masks.
inline __m128d log10_inline2(__m128d x) {
  const __m128i bits = _mm_castpd_si128(x);
  const __m128i mantissa = _mm_and_si128(bits, _mm_set1_epi64x(0x000fffffffffffffll));
  __m128d m = _mm_castsi128_pd(_mm_or_si128(mantissa, _mm_set1_epi64x(0x3ff0000000000000ll)));  // [1, 2)
  const __m128i field = _mm_and_si128(_mm_srli_epi64(bits, 52), _mm_set1_epi64x(0x7ff));
  const __m128d two52 = _mm_set1_pd(4503599627370496.0);
  const __m128d field_d = _mm_sub_pd(_mm_castsi128_pd(_mm_or_si128(field, _mm_castpd_si128(two52))), two52);
  const __m128d above = _mm_cmpgt_pd(m, _mm_set1_pd(1.4142135623730951));
  m = _mm_or_pd(_mm_and_pd(above, _mm_mul_pd(m, _mm_set1_pd(0.5))), _mm_andnot_pd(above, m));
  const __m128d e = _mm_add_pd(_mm_sub_pd(field_d, _mm_set1_pd(1023.0)), _mm_and_pd(above, _mm_set1_pd(1.0)));
  const __m128d one = _mm_set1_pd(1.0);
  const __m128d s = _mm_div_pd(_mm_sub_pd(m, one), _mm_add_pd(m, one));
  const __m128d s2 = _mm_mul_pd(s, s);
  const __m128d s4 = _mm_mul_pd(s2, s2);
  const __m128d s8 = _mm_mul_pd(s4, s4);
  const __m128d low =
      _mm_add_pd(_mm_add_pd(one, _mm_mul_pd(s2, _mm_set1_pd(1.0 / 3))),
                 _mm_mul_pd(s4, _mm_add_pd(_mm_set1_pd(1.0 / 5), _mm_mul_pd(s2, _mm_set1_pd(1.0 / 7)))));
  const __m128d high = _mm_add_pd(_mm_add_pd(_mm_set1_pd(1.0 / 9), _mm_mul_pd(s2, _mm_set1_pd(1.0 / 11))),
                                  _mm_mul_pd(s4, _mm_set1_pd(1.0 / 13)));
  const __m128d series = _mm_mul_pd(s, _mm_add_pd(low, _mm_mul_pd(s8, high)));
  constexpr double kLn2 = 0.6931471805599453, kInvLn10 = 0.4342944819032518;
  return _mm_mul_pd(_mm_add_pd(_mm_mul_pd(_mm_set1_pd(2.0), series), _mm_mul_pd(e, _mm_set1_pd(kLn2))),
                    _mm_set1_pd(kInvLn10));
}

inline __m128d select2(__m128d mask, __m128d yes, __m128d no) {
  return _mm_or_pd(_mm_and_pd(mask, yes), _mm_andnot_pd(mask, no));
}

inline __m128d cylinder_cd2(__m128d re) {
  constexpr double kLg300 = 2.4771212547196624;
  constexpr double kSlopeLow = (1.2 - 1.45) / (kLg300 - 2.0), kSlopeHigh = (1.0 - 1.2) / (3.0 - kLg300);
  const __m128d lg = log10_inline2(re);
  const __m128d low =
      _mm_add_pd(_mm_set1_pd(1.45), _mm_mul_pd(_mm_sub_pd(lg, _mm_set1_pd(2.0)), _mm_set1_pd(kSlopeLow)));
  const __m128d high =
      _mm_add_pd(_mm_set1_pd(1.2), _mm_mul_pd(_mm_sub_pd(lg, _mm_set1_pd(kLg300)), _mm_set1_pd(kSlopeHigh)));
  __m128d cd = select2(_mm_cmplt_pd(lg, _mm_set1_pd(kLg300)), low, high);
  cd = select2(_mm_cmple_pd(re, _mm_set1_pd(100.0)), _mm_set1_pd(1.45), cd);
  return select2(_mm_cmpge_pd(re, _mm_set1_pd(1000.0)), _mm_set1_pd(1.0), cd);
}
#endif

// What a chain's drag needs that is the same at every node.
struct ChainDragConstants {
  bool cylinder = true;
  double half_rho = 0.0;        // 1/2 rho, kg/m^3
  double width_m = 0.0;         // diameter of a line, width of a ribbon
  double re_per_speed = 0.0;    // width / nu, s/m: Re of a line at 1 m/s across it
  double inv_nu = 0.0;          // 1 / nu, s/m^2
  double half_rho_width = 0.0;  // 1/2 rho width
  ChainDragConstants(const Model& model, const ChainMaterial& mat)
      : cylinder(mat.drag == ChainDrag::Cylinder),
        half_rho(0.5 * model.env.air_density_kg_m3),
        width_m(mat.width_m),
        re_per_speed(mat.width_m / model.env.air_kinematic_viscosity_m2_s),
        inv_nu(1.0 / model.env.air_kinematic_viscosity_m2_s),
        half_rho_width(0.5 * model.env.air_density_kg_m3 * mat.width_m) {}
};

// Lindenburg's 0.41 (1 - exp(-17 / AR)) for a ribbon node's aspect ratio AR = width / len.
inline double ribbon_aspect_term(const ChainDragConstants& k, double len) {
  return 0.41 * (1.0 - std::exp(-17.0 / (k.width_m / len)));
}

// A ribbon node's coefficients from the flow past it: `speed` |U|, `un_norm` |U_n| across the
// ribbon, `len` the length of ribbon it stands for, `ar_term` ribbon_aspect_term of it. The
// formulas one node at a time: the step works them in passes over a tail's nodes
// (chain_drag.cpp, operation for operation), and the tests compare the two to the bit.
inline void ribbon_coefficients(const ChainDragConstants& k, double speed, double un_norm, double len, double ar_term,
                                double& normal_coef, double& tangent_coef) {
  normal_coef = 0.0;
  tangent_coef = 0.0;
  if (speed < 1e-9 || len <= 0.0) return;
  const double sin_a = un_norm / speed;
  const double cn = 2.0 * (1.0 / (0.56 + 0.44 * sin_a) - ar_term) * sin_a;
  const double area = k.width_m * len;
  // Normal force 1/2 rho C_N S |U|^2 along U_n: as a coefficient on U_n.
  if (un_norm > 1e-9) normal_coef = k.half_rho * cn * area * speed * speed / un_norm;
  const double re = std::max(speed * len * k.inv_nu, 10.0);
  const double lg = log10_inline(re);
  const double cf = 0.455 / std::pow(lg, 2.58);
  tangent_coef = k.half_rho * cf * 2.0 * area * speed;
}

}  // namespace kenka::detail
