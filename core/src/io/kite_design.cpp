#include "kenka/kite_design.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "io/regular_file.hpp"
#include "io/text_file.hpp"
#include "kenka/asset_error.hpp"

namespace kenka {

namespace {

using detail::fail;
using detail::parse_int;
using detail::parse_number;
using detail::shown;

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

// Bounds on what a design may say (issue #34): each far beyond any kite that flies, and near
// enough that nothing the model derives from them overflows (1e300 m outlines made NaN
// positions, and those an INT_MIN index into the wind grid).
constexpr double kMaxCoordinate_m =
    50.0;  // the largest kite flown, 1019 m^2, was 40 m wide (Guinness World Records, 2005)
constexpr double kMaxArealDensity_kg_m2 = 10.0;    // 3 mm plywood is about 2; washi 0.02-0.06
constexpr double kMaxYoungs_pa = 1.2e12;           // diamond's, the stiffest solid: 1050-1210 GPa
constexpr double kMaxSparDensity_kg_m3 = 22600.0;  // osmium's, the densest element
constexpr double kMaxSparSection_m = 1.0;
constexpr double kMinTailWidth_m = 1e-3;
constexpr double kMaxTailLength_m = 200.0;
constexpr double kMaxYawDamping = 100.0;  // the shipped kites use 0 to 1
// Counts: an outline's vertices (its self-crossing check is quadratic: 4096 take ~10 ms),
// spars and tails (each tail is a chain the step integrates).
constexpr std::size_t kMaxOutlinePoints = 4096;
constexpr std::size_t kMaxSpars = 64;
constexpr std::size_t kMaxTails = 16;

// A texture's name: a .png below the design's folder (a shared design must not make the
// renderer read /etc/shadow or /dev/zero).
bool texture_name_ok(const std::string& name) {
  return detail::name_below_folder(name) && name.size() >= 5 && name.compare(name.size() - 4, 4, ".png") == 0;
}

}  // namespace

KiteDesign parse_kite_design(const std::string& text, const std::string& source) {
  KiteDesign d;
  bool have_outline = false, have_density = false, have_bridle = false;
  int outline_line = 0, bridle_line = 0;
  std::vector<int> spar_lines, tail_lines;  // where each was said, for the checks after the records
  for (const auto& line : detail::tokenize(text)) {
    const detail::Record r(line, source);
    const auto& t = line.tokens;
    const auto& k = r.key();
    const int n = r.number();
    const std::size_t args = r.values();
    auto expect = [&](std::size_t lo, std::size_t hi) { r.expect(lo, hi); };
    auto positive = [&](std::size_t i, const char* what) { return r.positive(i, what); };
    auto coordinate = [&](std::size_t i, const char* what) {
      return r.in_range(i, what, -kMaxCoordinate_m, kMaxCoordinate_m);
    };
    // A positive number at most `hi`.
    auto up_to = [&](std::size_t i, const char* what, double hi) {
      const double v = positive(i, what);
      if (v > hi) r.in_range(i, what, 0.0, hi);
      return v;
    };
    if (k == "name") {
      expect(1, 1);
      d.name = r.name(1);
    } else if (k == "outline") {
      if (args < 6 || args % 2 != 0) fail(source, n, "'outline' takes x y pairs, at least 3 points");
      if (have_outline) fail(source, n, "a second 'outline' (a design has one)");
      if (args / 2 > kMaxOutlinePoints)
        fail(source, n,
             "an outline of " + std::to_string(args / 2) + " points; at most " + std::to_string(kMaxOutlinePoints));
      for (std::size_t i = 1; i + 1 < t.size(); i += 2)
        d.outline.emplace_back(coordinate(i, "x"), coordinate(i + 1, "y"));
      have_outline = true;
      outline_line = n;
    } else if (k == "sail_density") {
      expect(1, 1);
      d.sail_density_kg_m2 = up_to(1, "sail_density (kg/m^2)", kMaxArealDensity_kg_m2);
      have_density = true;
    } else if (k == "spar") {
      expect(9, 10);
      if (d.spars.size() == kMaxSpars) fail(source, n, "more than " + std::to_string(kMaxSpars) + " spars");
      SparSpec s;
      s.name = t[1];
      s.from = Vec2(coordinate(2, "x0"), coordinate(3, "y0"));
      s.to = Vec2(coordinate(4, "x1"), coordinate(5, "y1"));
      s.width_m = up_to(6, "spar width (m)", kMaxSparSection_m);
      s.thickness_m = up_to(7, "spar thickness (m)", kMaxSparSection_m);
      s.youngs_pa = up_to(8, "Young's modulus (Pa)", kMaxYoungs_pa);
      s.density_kg_m3 = up_to(9, "spar density (kg/m^3)", kMaxSparDensity_kg_m3);
      if (args == 10) {
        if (t[10] != "bows") fail(source, n, "unknown spar flag '" + shown(t[10]) + "' (expected 'bows')");
        s.bows = true;
        if (s.from.y() != s.to.y()) fail(source, n, "a spar that bows must run straight across (y0 == y1)");
      }
      if ((s.to - s.from).norm() <= 0.0) fail(source, n, "spar '" + shown(s.name) + "' has zero length");
      d.spars.push_back(s);
      spar_lines.push_back(n);
    } else if (k == "bridle") {
      expect(3, 3);
      d.bridle = Vec2(coordinate(1, "x"), coordinate(2, "y"));
      d.bridle_depth_m = r.in_range(3, "bridle depth (m)", 0.0, kMaxCoordinate_m);
      have_bridle = true;
      bridle_line = n;
    } else if (k == "tail") {
      expect(6, 6);
      if (d.tails.size() == kMaxTails) fail(source, n, "more than " + std::to_string(kMaxTails) + " tails");
      TailSpec s;
      s.anchor = Vec2(coordinate(1, "x"), coordinate(2, "y"));
      s.length_m = up_to(3, "tail length (m)", kMaxTailLength_m);
      s.segments = parse_int(t[4], source, n, "tail segments");
      if (s.segments < 1 || s.segments > 200) fail(source, n, "tail segments must be 1..200");
      s.width_m = r.in_range(5, "tail width (m)", kMinTailWidth_m, kMaxCoordinate_m);
      s.density_kg_m2 = up_to(6, "tail density (kg/m^2)", kMaxArealDensity_kg_m2);
      d.tails.push_back(s);
      tail_lines.push_back(n);
    } else if (k == "strips") {
      expect(2, 2);
      d.pitch_strips = parse_int(t[1], source, n, "pitch strips");
      d.roll_strips = parse_int(t[2], source, n, "roll strips");
      if (d.pitch_strips < 1 || d.pitch_strips > 64 || d.roll_strips < 1 || d.roll_strips > 64) {
        fail(source, n, "strip counts must be 1..64");
      }
    } else if (k == "texture") {
      expect(1, 1);
      if (!texture_name_ok(t[1]))
        fail(source, n,
             "a texture is a .png named from the design's folder, without '..' or a leading '/' (got '" + shown(t[1]) +
                 "')");
      d.texture = t[1];
    } else if (k == "yaw_damping") {
      expect(1, 1);
      d.yaw_damping = r.in_range(1, "yaw damping", 0.0, kMaxYawDamping);
    } else {
      fail(source, n,
           "unknown key '" + shown(k) +
               "' (expected name, outline, sail_density, spar, bridle, tail, strips, yaw_damping, texture)");
    }
  }
  // Missing records have no line: the file as a whole is named.
  if (!have_outline) fail(source, 0, "missing 'outline' (the sail: outline x1 y1 x2 y2 ...)");
  if (!have_density) fail(source, 0, "missing 'sail_density' (sail_density KG_M2)");
  if (!have_bridle) fail(source, 0, "missing 'bridle' (bridle x y DEPTH)");
  if (d.name.empty()) fail(source, 0, "missing 'name' (name NAME)");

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
  for (std::size_t i = 0; i < d.spars.size(); ++i) {
    const SparSpec& s = d.spars[i];
    if (!inside_box(s.from, lo, hi, tol) || !inside_box(s.to, lo, hi, tol)) {
      fail(source, spar_lines[i], "spar '" + shown(s.name) + "' reaches outside the outline's bounds");
    }
  }
  if (!inside_box(d.bridle, lo, hi, tol)) fail(source, bridle_line, "bridle point lies outside the outline's bounds");
  for (std::size_t i = 0; i < d.tails.size(); ++i) {
    if (!inside_box(d.tails[i].anchor, lo, hi, tol))
      fail(source, tail_lines[i], "a tail anchor lies outside the outline's bounds");
  }
  return d;
}

KiteDesign load_kite_design(const std::string& path) {
  KiteDesign d = parse_kite_design(detail::read_text_file(path, detail::kMaxKiteFileBytes, "a kite file"), path);
  if (!d.texture.empty()) d.texture_path = (std::filesystem::path(path).parent_path() / d.texture).string();
  return d;
}

SharedKite load_shared_kite(const std::string& path) {
  SharedKite k;
  k.text = detail::read_text_file(path, detail::kMaxKiteFileBytes, "a kite file");
  k.design = parse_kite_design(k.text, path);
  k.name = std::filesystem::path(path).stem().string();
  if (!k.design.texture.empty()) {
    k.design.texture_path = (std::filesystem::path(path).parent_path() / k.design.texture).string();
    detail::FileBytes png = detail::read_regular_file(k.design.texture_path, 64u << 20, "a sail's picture");
    if (!png.error.empty()) throw AssetError(path + ": its texture: " + png.error);
    k.picture = std::move(png.bytes);
  }
  return k;
}

}  // namespace kenka
