#include "client/render/scene.hpp"

#include <algorithm>
#include <cmath>

#include "kenka/scenario.hpp"

namespace kenka::render {

namespace {

void put(std::vector<Vertex>& out, const Vec3& p, const Vec3& n, const Vec3& c, double alpha, Vec2 uv, int m) {
  Vertex v{};
  for (int a = 0; a < 3; ++a) {
    v.p[a] = static_cast<float>(p[a]);
    v.n[a] = static_cast<float>(n[a]);
    v.c[a] = static_cast<float>(c[a]);
  }
  v.c[3] = static_cast<float>(alpha);
  v.uv[0] = static_cast<float>(uv.x());
  v.uv[1] = static_cast<float>(uv.y());
  v.material = static_cast<float>(m);
  out.push_back(v);
}

void quad(std::vector<Vertex>& out, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& colour,
          int m) {
  const Vec3 n = (b - a).cross(d - a).normalized();
  put(out, a, n, colour, 1, {0, 0}, m);
  put(out, b, n, colour, 1, {1, 0}, m);
  put(out, c, n, colour, 1, {1, 1}, m);
  put(out, a, n, colour, 1, {0, 0}, m);
  put(out, c, n, colour, 1, {1, 1}, m);
  put(out, d, n, colour, 1, {0, 1}, m);
}

void box(std::vector<Vertex>& out, const Vec3& lo, const Vec3& hi, const Vec3& colour) {
  const Vec3 p[8] = {{lo.x(), lo.y(), lo.z()}, {hi.x(), lo.y(), lo.z()}, {hi.x(), hi.y(), lo.z()},
                     {lo.x(), hi.y(), lo.z()}, {lo.x(), lo.y(), hi.z()}, {hi.x(), lo.y(), hi.z()},
                     {hi.x(), hi.y(), hi.z()}, {lo.x(), hi.y(), hi.z()}};
  quad(out, p[4], p[5], p[6], p[7], colour, kLit);  // top
  quad(out, p[0], p[1], p[5], p[4], colour, kLit);
  quad(out, p[1], p[2], p[6], p[5], colour, kLit);
  quad(out, p[2], p[3], p[7], p[6], colour, kLit);
  quad(out, p[3], p[0], p[4], p[7], colour, kLit);
}

// A ribbon along a polyline, turned to the camera, `half_m` wide at least the pixel floor.
void ribbon(std::vector<Vertex>& out, const std::vector<Vec3>& pts, double half_m, const Vec3& colour,
            const Camera& cam, double pixel_at_1m) {
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Vec3 a = pts[i], b = pts[i + 1];
    const Vec3 mid = 0.5 * (a + b);
    const double dist = (mid - cam.eye).norm();
    const double w = std::max(half_m, 0.75 * pixel_at_1m * dist);
    Vec3 side = (b - a).cross(cam.eye - mid);
    if (side.norm() < 1e-12) continue;
    side = side.normalized() * w;
    quad(out, a - side, b - side, b + side, a + side, colour, kUnlit);
  }
}

// Ear clipping of a simple polygon (either winding) into triangles of vertex indices.
std::vector<int> triangulate(const std::vector<Vec2>& poly) {
  std::vector<int> idx(poly.size()), tris;
  for (std::size_t i = 0; i < poly.size(); ++i) idx[i] = static_cast<int>(i);
  double area = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 &p = poly[i], &q = poly[(i + 1) % poly.size()];
    area += p.x() * q.y() - q.x() * p.y();
  }
  if (area < 0) std::reverse(idx.begin(), idx.end());
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  int guard = 0;
  while (idx.size() > 3 && guard++ < 10000) {
    bool clipped = false;
    for (std::size_t i = 0; i < idx.size(); ++i) {
      const int a = idx[(i + idx.size() - 1) % idx.size()], b = idx[i], c = idx[(i + 1) % idx.size()];
      if (cross(poly[a], poly[b], poly[c]) <= 0) continue;  // reflex
      bool inside = false;
      for (int j : idx) {
        if (j == a || j == b || j == c) continue;
        if (cross(poly[a], poly[b], poly[j]) > 0 && cross(poly[b], poly[c], poly[j]) > 0 &&
            cross(poly[c], poly[a], poly[j]) > 0) {
          inside = true;
          break;
        }
      }
      if (inside) continue;
      tris.insert(tris.end(), {a, b, c});
      idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
      break;
    }
    if (!clipped) break;  // degenerate: leave the rest
  }
  if (idx.size() == 3) tris.insert(tris.end(), {idx[0], idx[1], idx[2]});
  return tris;
}

Vec3 ground_colour(double roughness_m) {
  // Short grass (z0 ~ 0.01-0.03 m) light green; rougher land (crops, scrub, z0 ~ 0.1-0.5 m)
  // darker and browner (z0 classes: Wieringa 1992's roughness table).
  const double r = std::clamp(std::log10(std::max(roughness_m, 1e-3) / 0.01) / 1.7, 0.0, 1.0);
  return Vec3(0.36, 0.58, 0.24) * (1 - r) + Vec3(0.38, 0.40, 0.20) * r;
}

}  // namespace

Vec3 player_colour(int player) {
  static const Vec3 palette[8] = {{0.84, 0.22, 0.13}, {0.13, 0.24, 0.52}, {0.85, 0.64, 0.16}, {0.15, 0.45, 0.30},
                                  {0.50, 0.22, 0.45}, {0.93, 0.45, 0.18}, {0.35, 0.62, 0.80}, {0.15, 0.15, 0.17}};
  return palette[((player % 8) + 8) % 8];
}

std::vector<KiteDesign> designs_of(const MatchConfig& config) {
  std::vector<KiteDesign> out;
  for (const PlayerConfig& p : config.players) {
    if (p.kite_text.empty()) {
      out.push_back(load_kite_design(resolve_kite_path(p.kite)));
      continue;
    }
    // The design the match carries (issue #35), and its picture: the config's bytes (the
    // renderer takes them from the config), or, for a match recorded before pictures were
    // carried (no `texture` record), the asset folder's file by the name the design gives.
    KiteDesign d = parse_kite_design(p.kite_text, p.kite);
    if (!d.texture.empty() && p.texture_fnv == 0) d.texture_path = asset_dir() + "/kites/" + d.texture;
    out.push_back(d);
  }
  return out;
}

void build_arena(const SceneSource& src, std::vector<Vertex>& out) {
  const Arena* arena = src.config ? &src.config->arena : nullptr;
  // The ground: the arena's footprint and 100 m round it, the terrain sampled on a grid, over a
  // flat field 3 km across (a little lower, so that the terrain always shows above it).
  Vec2 lo(-150, -150), hi(150, 150);
  if (arena && arena->size_m.x() > 0) {
    lo = Vec2(-100, -100);
    hi = Vec2(arena->size_m.x() + 100, arena->size_m.y() + 100);
  }
  const int n = 96;
  const Vec3 colour = ground_colour(arena ? arena->roughness_m : 0.03);
  auto height = [&](double x, double y) { return arena ? arena->ground_height_m(Vec2(x, y)) : 0.0; };
  const Vec2 mid = 0.5 * (lo + hi);
  const double far_m = 1500.0;
  quad(out, Vec3(mid.x() - far_m, mid.y() - far_m, -0.05), Vec3(mid.x() + far_m, mid.y() - far_m, -0.05),
       Vec3(mid.x() + far_m, mid.y() + far_m, -0.05), Vec3(mid.x() - far_m, mid.y() + far_m, -0.05), colour, kGround);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double x0 = lo.x() + (hi.x() - lo.x()) * i / n, x1 = lo.x() + (hi.x() - lo.x()) * (i + 1) / n;
      const double y0 = lo.y() + (hi.y() - lo.y()) * j / n, y1 = lo.y() + (hi.y() - lo.y()) * (j + 1) / n;
      const Vec3 a(x0, y0, height(x0, y0)), b(x1, y0, height(x1, y0)), c(x1, y1, height(x1, y1)),
          d(x0, y1, height(x0, y1));
      quad(out, a, b, c, d, colour, kGround);
    }
  }
  if (!arena) return;
  for (const ArenaBox& b : arena->buildings) {
    const double g = arena->ground_height_m(0.5 * (b.lo + b.hi));
    box(out, Vec3(b.lo.x(), b.lo.y(), g - 1.0), Vec3(b.hi.x(), b.hi.y(), g + b.height_m), Vec3(0.72, 0.68, 0.62));
  }
  for (const ArenaTrees& t : arena->trees) {
    const double g = arena->ground_height_m(0.5 * (t.lo + t.hi));
    box(out, Vec3(t.lo.x(), t.lo.y(), g + 0.3 * t.height_m), Vec3(t.hi.x(), t.hi.y(), g + t.height_m),
        Vec3(0.16, 0.34, 0.16));
  }
}

void build_fliers(const SceneSource& src, const Camera& cam, double pixel_at_1m, std::vector<Vertex>& out,
                  const std::vector<int>& sail_layers) {
  const Model& m = *src.model;
  const State& s = *src.state;
  if (src.wind_streaks) {
    for (const auto& [a, b] : *src.wind_streaks) ribbon(out, {a, b}, 0.02, Vec3(0.97, 0.97, 1.0), cam, pixel_at_1m);
  }
  for (std::size_t i = 0; i < s.fliers.size() && i < m.fliers.size(); ++i) {
    const FlierState& f = s.fliers[i];
    const FlierModel& fm = m.fliers[i];
    const Vec3 colour = player_colour(static_cast<int>(i));
    const Mat3 R = f.kite.q.toRotationMatrix();
    // The sail, triangulated from its outline, textured in design coordinates over the outline's
    // box: its own picture where it has one, else washi.
    const auto& ob = fm.kite.outline_body;
    std::vector<Vec2> poly;
    Vec2 lo = Vec2::Constant(1e9), hi = Vec2::Constant(-1e9);
    for (const Vec3& p : ob) {
      poly.emplace_back(p.x(), p.y());
      lo = lo.cwiseMin(poly.back());
      hi = hi.cwiseMax(poly.back());
    }
    const Vec3 normal = R.col(2);
    const int sail_material = i < sail_layers.size() && sail_layers[i] >= 0 ? kSail + sail_layers[i] : kWashi;
    for (int k : triangulate(poly)) {
      const Vec2 uv = (poly[k] - lo).cwiseQuotient((hi - lo).cwiseMax(Vec2::Constant(1e-6)));
      put(out, f.kite.x + R * ob[k], normal, colour, 1, uv, sail_material);
    }
    // The spars: straight ones from the design, the bowed ones as they bend now.
    const Vec3 spar_colour(0.45, 0.33, 0.18);
    if (i < src.designs.size()) {
      const KiteDesign& d = src.designs[i];
      const Vec2 cg = fm.kite.cg_design;
      for (const SparSpec& sp : d.spars) {
        if (sp.bows) continue;
        const Vec3 a(sp.from.x() - cg.x(), sp.from.y() - cg.y(), 0.01), b(sp.to.x() - cg.x(), sp.to.y() - cg.y(), 0.01);
        ribbon(out, {f.kite.x + R * a, f.kite.x + R * b}, 0.5 * std::max(sp.width_m, 0.006), spar_colour, cam,
               pixel_at_1m);
      }
    }
    const std::vector<BentSpar> bent = bent_spars(fm, f.kite);
    for (std::size_t k = 0; k < bent.size() && k < fm.kite.bow_spars.size(); ++k) {
      const double y = fm.kite.bow_spars[k].y_m;
      std::vector<Vec3> pts;
      for (int side : {-1, 1}) {
        std::vector<Vec3> half;
        for (const Vec2& h : bent[k].half_shape) half.push_back(f.kite.x + R * Vec3(side * h.x(), y, 0.01 + h.y()));
        if (side < 0) std::reverse(half.begin(), half.end());
        pts.insert(pts.end(), half.begin() + (side > 0 ? 1 : 0), half.end());
      }
      ribbon(out, pts, 0.004, spar_colour, cam, pixel_at_1m);
    }
    // The line (and what the hand still holds after a cut), the tails. The line in its player's
    // colour, so that crossing lines can be told apart; manja (glass-coated) darker.
    const Vec3 line_colour = fm.line_abrasiveness > 0.5 ? Vec3(0.6 * colour) : colour;
    ribbon(out, f.line.x, 0.5 * fm.line.width_m, line_colour, cam, pixel_at_1m);
    if (f.line_cut) ribbon(out, f.remnant.x, 0.5 * fm.line.width_m, line_colour, cam, pixel_at_1m);
    for (std::size_t t = 0; t < f.tails.size(); ++t) {
      const double w = t < fm.tails.size() ? fm.tails[t].width_m : 0.03;
      ribbon(out, f.tails[t].x, 0.5 * w, 0.6 * colour + Vec3::Constant(0.35), cam, pixel_at_1m);
    }
    // The player: a person-sized box where the hand is.
    Vec3 feet = f.hand - Vec3(0, 0, 1.4);
    if (i < s.players.size() && m.ground_players.enabled) {
      const Vec2 x = s.players[i].x;
      feet = Vec3(x.x(), x.y(), m.ground.height_at(x.x(), x.y()));
    }
    box(out, feet + Vec3(-0.25, -0.2, 0), feet + Vec3(0.25, 0.2, 1.7), colour);
  }
}

}  // namespace kenka::render
