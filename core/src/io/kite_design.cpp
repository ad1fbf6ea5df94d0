#include "kenka/kite_design.hpp"

#include <algorithm>
#include <cmath>

#include "io/text_file.hpp"

namespace kenka {

namespace {

using detail::fail;
using detail::parse_int;
using detail::parse_number;

double signed_area(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& u = p[i];
    const Vec2& v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * a;
}

bool segments_cross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  auto orient = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    return (q.x() - p.x()) * (r.y() - p.y()) - (q.y() - p.y()) * (r.x() - p.x());
  };
  const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  return ((o1 > 0) != (o2 > 0)) && ((o3 > 0) != (o4 > 0)) && o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0;
}

bool inside_box(const Vec2& p, const Vec2& lo, const Vec2& hi, double tol) {
  return p.x() >= lo.x() - tol && p.x() <= hi.x() + tol && p.y() >= lo.y() - tol && p.y() <= hi.y() + tol;
}

}  // namespace

KiteDesign parse_kite_design(const std::string& text, const std::string& source) {
  KiteDesign d;
  bool have_outline = false, have_density = false, have_bridle = false;
  int outline_line = 0;
  for (const auto& line : detail::tokenize(text)) {
    const detail::Record r(line, source);
    const auto& t = line.tokens;
    const auto& k = r.key();
    const int n = r.number();
    const std::size_t args = r.values();
    auto expect = [&](std::size_t lo, std::size_t hi) { r.expect(lo, hi); };
    auto num = [&](std::size_t i, const char* what) { return r.num(i, what); };
    auto positive = [&](std::size_t i, const char* what) { return r.positive(i, what); };
    if (k == "name") {
      expect(1, 1);
      d.name = t[1];
    } else if (k == "outline") {
      if (args < 6 || args % 2 != 0) fail(source, n, "'outline' takes x y pairs, at least 3 points");
      for (std::size_t i = 1; i + 1 < t.size(); i += 2) d.outline.emplace_back(num(i, "x"), num(i + 1, "y"));
      have_outline = true;
      outline_line = n;
    } else if (k == "sail_density") {
      expect(1, 1);
      d.sail_density_kg_m2 = positive(1, "sail_density (kg/m^2)");
      have_density = true;
    } else if (k == "spar") {
      expect(9, 10);
      SparSpec s;
      s.name = t[1];
      s.from = Vec2(num(2, "x0"), num(3, "y0"));
      s.to = Vec2(num(4, "x1"), num(5, "y1"));
      s.width_m = positive(6, "spar width (m)");
      s.thickness_m = positive(7, "spar thickness (m)");
      s.youngs_pa = positive(8, "Young's modulus (Pa)");
      s.density_kg_m3 = positive(9, "spar density (kg/m^3)");
      if (args == 10) {
        if (t[10] != "bows") fail(source, n, "unknown spar flag '" + t[10] + "' (expected 'bows')");
        s.bows = true;
        if (s.from.y() != s.to.y()) fail(source, n, "a spar that bows must run straight across (y0 == y1)");
      }
      if ((s.to - s.from).norm() <= 0.0) fail(source, n, "spar '" + s.name + "' has zero length");
      d.spars.push_back(s);
    } else if (k == "bridle") {
      expect(3, 3);
      d.bridle = Vec2(num(1, "x"), num(2, "y"));
      d.bridle_depth_m = num(3, "bridle depth (m)");
      if (d.bridle_depth_m < 0.0) fail(source, n, "bridle depth must be >= 0");
      have_bridle = true;
    } else if (k == "tail") {
      expect(6, 6);
      TailSpec s;
      s.anchor = Vec2(num(1, "x"), num(2, "y"));
      s.length_m = positive(3, "tail length (m)");
      s.segments = parse_int(t[4], source, n, "tail segments");
      if (s.segments < 1 || s.segments > 200) fail(source, n, "tail segments must be 1..200");
      s.width_m = positive(5, "tail width (m)");
      s.density_kg_m2 = positive(6, "tail density (kg/m^2)");
      d.tails.push_back(s);
    } else if (k == "strips") {
      expect(2, 2);
      d.pitch_strips = parse_int(t[1], source, n, "pitch strips");
      d.roll_strips = parse_int(t[2], source, n, "roll strips");
      if (d.pitch_strips < 1 || d.pitch_strips > 64 || d.roll_strips < 1 || d.roll_strips > 64) {
        fail(source, n, "strip counts must be 1..64");
      }
    } else if (k == "yaw_damping") {
      expect(1, 1);
      d.yaw_damping = num(1, "yaw damping");
      if (d.yaw_damping < 0.0) fail(source, n, "yaw damping must be >= 0");
    } else {
      fail(source, n,
           "unknown key '" + k + "' (expected name, outline, sail_density, spar, bridle, tail, strips, yaw_damping)");
    }
  }
  if (!have_outline) fail(source, 0, "missing 'outline'");
  if (!have_density) fail(source, 0, "missing 'sail_density'");
  if (!have_bridle) fail(source, 0, "missing 'bridle'");
  if (d.name.empty()) fail(source, 0, "missing 'name'");

  const double area = signed_area(d.outline);
  if (std::abs(area) < 1e-4) fail(source, outline_line, "outline has (almost) no area");
  if (area < 0.0) std::reverse(d.outline.begin(), d.outline.end());  // keep counter-clockwise
  const std::size_t m = d.outline.size();
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = i + 1; j < m; ++j) {
      if (j == i + 1 || (i == 0 && j == m - 1)) continue;
      if (segments_cross(d.outline[i], d.outline[(i + 1) % m], d.outline[j], d.outline[(j + 1) % m])) {
        fail(source, outline_line,
             "outline crosses itself (edges " + std::to_string(i + 1) + " and " + std::to_string(j + 1) + ")");
      }
    }
  }
  Vec2 lo = d.outline[0], hi = d.outline[0];
  for (const auto& p : d.outline) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double tol = 1e-6;
  for (const auto& s : d.spars) {
    if (!inside_box(s.from, lo, hi, tol) || !inside_box(s.to, lo, hi, tol)) {
      fail(source, 0, "spar '" + s.name + "' reaches outside the outline's bounds");
    }
  }
  if (!inside_box(d.bridle, lo, hi, tol)) fail(source, 0, "bridle point lies outside the outline's bounds");
  for (const auto& s : d.tails) {
    if (!inside_box(s.anchor, lo, hi, tol)) fail(source, 0, "a tail anchor lies outside the outline's bounds");
  }
  return d;
}

KiteDesign load_kite_design(const std::string& path) {
  return parse_kite_design(detail::read_text_file(path), path);
}

}  // namespace kenka
