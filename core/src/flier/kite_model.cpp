#include "kenka/kite_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kenka/asset_error.hpp"

namespace kenka {

namespace {

// Lowest and highest y where the vertical line at x meets the outline; false if it misses.
bool vertical_extent(const std::vector<Vec2>& poly, double x, double& y_lo, double& y_hi) {
  bool hit = false;
  y_lo = std::numeric_limits<double>::infinity();
  y_hi = -y_lo;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % poly.size()];
    if ((a.x() <= x && x <= b.x()) || (b.x() <= x && x <= a.x())) {
      const double dx = b.x() - a.x();
      const double t = dx == 0.0 ? 0.0 : (x - a.x()) / dx;
      for (double y : {a.y() + t * (b.y() - a.y()), dx == 0.0 ? b.y() : a.y() + t * (b.y() - a.y())}) {
        y_lo = std::min(y_lo, y);
        y_hi = std::max(y_hi, y);
      }
      hit = true;
    }
  }
  return hit;
}

// Mirror image of vertical_extent, for horizontal lines.
bool horizontal_extent(const std::vector<Vec2>& poly, double y, double& x_lo, double& x_hi) {
  std::vector<Vec2> swapped;
  swapped.reserve(poly.size());
  for (const auto& p : poly) swapped.emplace_back(p.y(), p.x());
  return vertical_extent(swapped, y, x_lo, x_hi);
}

// Each strip's rectangle keeps the outline's area inside the strip (its height is the mean
// height) and reaches the outline at the mean of its top and bottom edges (paper, 3.6).
constexpr int kSamplesPerStrip = 256;

struct Extent {
  double centre, width, hi, lo;
};

template <typename ExtentFn>
std::vector<Extent> strips(int count, double from, double to, ExtentFn&& extent) {
  std::vector<Extent> out;
  const double w = (to - from) / count;
  for (int i = 0; i < count; ++i) {
    double sum_len = 0.0, sum_hi = 0.0;
    int hits = 0;
    for (int k = 0; k < kSamplesPerStrip; ++k) {
      const double u = from + w * (i + (k + 0.5) / kSamplesPerStrip);
      double lo, hi;
      if (extent(u, lo, hi)) {
        sum_len += hi - lo;
        sum_hi += hi;
        ++hits;
      }
    }
    if (hits == 0) continue;
    const double len = sum_len / kSamplesPerStrip;
    const double hi = sum_hi / hits;
    out.push_back({from + w * (i + 0.5), w, hi, hi - len});
  }
  return out;
}

}  // namespace

KiteModel build_kite_model(const KiteDesign& d) {
  KiteModel m;
  m.name = d.name;
  const auto& poly = d.outline;

  // Sail lamina: area, first and second moments by the polygon (shoelace) formulas.
  double a2 = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2& p = poly[i];
    const Vec2& q = poly[(i + 1) % poly.size()];
    const double c = p.x() * q.y() - q.x() * p.y();
    a2 += c;
    sx += (p.x() + q.x()) * c;
    sy += (p.y() + q.y()) * c;
    sxx += (p.x() * p.x() + p.x() * q.x() + q.x() * q.x()) * c;
    syy += (p.y() * p.y() + p.y() * q.y() + q.y() * q.y()) * c;
    sxy += (p.x() * q.y() + 2 * p.x() * p.y() + 2 * q.x() * q.y() + q.x() * p.y()) * c;
  }
  const double area = 0.5 * a2;
  m.area_m2 = area;
  const double sail_mass = d.sail_density_kg_m2 * area;
  // Mass-weighted sums about the design origin: M, M x, M y, M x^2, M y^2, M x y.
  double M = sail_mass;
  double Mx = d.sail_density_kg_m2 * sx / 6.0, My = d.sail_density_kg_m2 * sy / 6.0;
  double Mxx = d.sail_density_kg_m2 * sxx / 12.0, Myy = d.sail_density_kg_m2 * syy / 12.0;
  double Mxy = d.sail_density_kg_m2 * sxy / 24.0;
  for (const auto& s : d.spars) {
    const Vec2 a = s.from;
    const Vec2 e = s.to - s.from;
    const double ms = s.density_kg_m3 * s.width_m * s.thickness_m * e.norm();
    M += ms;
    Mx += ms * (a.x() + 0.5 * e.x());
    My += ms * (a.y() + 0.5 * e.y());
    Mxx += ms * (a.x() * a.x() + a.x() * e.x() + e.x() * e.x() / 3.0);
    Myy += ms * (a.y() * a.y() + a.y() * e.y() + e.y() * e.y() / 3.0);
    Mxy += ms * (a.x() * a.y() + 0.5 * (a.x() * e.y() + a.y() * e.x()) + e.x() * e.y() / 3.0);
  }
  if (!(M > 0.0)) throw AssetError(d.name + ": the kite has no mass");
  m.mass_kg = M;
  const Vec2 cg(Mx / M, My / M);
  m.cg_design = cg;
  const double ixx = Myy - M * cg.y() * cg.y();  // integral of y^2 about the centre
  const double iyy = Mxx - M * cg.x() * cg.x();
  const double ixy = Mxy - M * cg.x() * cg.y();
  m.inertia_body << ixx, -ixy, 0.0, -ixy, iyy, 0.0, 0.0, 0.0, ixx + iyy;
  m.inertia_body_inv = m.inertia_body.inverse();

  Vec2 lo = poly[0], hi = poly[0];
  for (const auto& p : poly) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  m.span_m = hi.x() - lo.x();
  m.height_m = hi.y() - lo.y();
  m.aspect_ratio_pitch = m.span_m * m.span_m / area;
  m.aspect_ratio_roll = m.height_m * m.height_m / area;

  for (const auto& e : strips(d.pitch_strips, lo.x(), hi.x(),
                              [&](double x, double&a, double&b) { return vertical_extent(poly, x, a, b); })) {
    m.pitch_strips.push_back({e.centre - cg.x(), e.width, e.hi - cg.y(), e.lo - cg.y()});
  }
  for (const auto& e : strips(d.roll_strips, lo.y(), hi.y(),
                              [&](double y, double&a, double&b) { return horizontal_extent(poly, y, a, b); })) {
    m.roll_strips.push_back({e.centre - cg.y(), e.width, e.lo - cg.x(), e.hi - cg.x()});
  }

  for (const auto& s : d.spars) {
    if (!s.bows) continue;
    const double i_m4 = rectangle_second_moment_m4(s.width_m, s.thickness_m);
    m.bow_spars.push_back({{(s.to - s.from).norm(), s.youngs_pa * i_m4}, s.from.y() - cg.y()});
  }
  for (const auto& p : poly) m.outline_body.emplace_back(p.x() - cg.x(), p.y() - cg.y(), 0.0);
  m.bridle_body = Vec3(d.bridle.x() - cg.x(), d.bridle.y() - cg.y(), -d.bridle_depth_m);
  for (const auto& t : d.tails) {
    m.tails.push_back(
        {Vec3(t.anchor.x() - cg.x(), t.anchor.y() - cg.y(), 0.0), t.length_m, t.segments, t.width_m, t.density_kg_m2});
  }
  m.yaw_damping = d.yaw_damping;
  return m;
}

}  // namespace kenka
