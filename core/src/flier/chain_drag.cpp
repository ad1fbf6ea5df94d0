// The drag of every node of a chain (chain_drag.hpp has the models and their sources).
//
// A line's nodes are worked in passes over the chain, each a few operations a node: the tangent,
// its length, the flow across the line, its speed, C_D(Re), the coefficient. Done node by node,
// each node's chain of two square roots and two divisions waited on the one before, and the
// processor could overlap little of one node with the next (the line's drag and update were a
// third of a flight); in passes, every node of a pass is independent of the others, and the
// square roots and divisions go two at a time (SSE2, baseline x86-64: the same bits anywhere).
#include "flier/chain_drag.hpp"

#include "platform/wide_kernels.hpp"

namespace kenka::detail {

namespace {

using DragWork = FlierWork::Drag;

// The length of chain node j stands for: half of each segment beside it.
double node_length(const double* rest, int j, int last) {
  return 0.5 * ((j > 0 ? rest[j - 1] : 0.0) + (j < last ? rest[j] : 0.0));
}

// cs.tangent: at each node the unit chord of its two neighbours (one at the ends), in passes.
KENKA_CHAIN_CLONES void unit_tangents(const ChainState& c, ChainScratch& cs, DragWork& wk) {
  const int nodes = static_cast<int>(c.x.size());
  const int last = nodes - 1;
  wk.len2.resize(nodes);
  wk.inv_len.resize(nodes);
  const Vec3* x = c.x.data();
  Vec3* tangent = cs.tangent.data();
  double* len2 = wk.len2.data();
  double* inv_len = wk.inv_len.data();
  if (nodes == 0) return;
  auto chord = [&](int j, int from, int to) {
    const Vec3 t = x[to] - x[from];
    tangent[j] = t;
    len2[j] = t.squaredNorm();
  };
  // The ends apart, so that the inner nodes' loop reads its neighbours without a clamp.
  chord(0, 0, std::min(last, 1));
  for (int j = 1; j < last; ++j) chord(j, j - 1, j + 1);
  if (last > 0) chord(last, last - 1, last);
  for (int j = 0; j < nodes; ++j) {
    // + 1e-300 leaves any length of a real chain as it is and keeps 0 from being divided by,
    // without a branch in the packed loop; a node whose neighbours coincide takes z.
    inv_len[j] = 1.0 / (std::sqrt(len2[j]) + 1e-300);
  }
  for (int j = 0; j < nodes; ++j) tangent[j] = len2[j] > 0.0 ? Vec3(tangent[j] * inv_len[j]) : Vec3(0.0, 0.0, 1.0);
}

KENKA_CHAIN_CLONES void line_drag(const ChainDragConstants& k, const ChainState& c, const Vec3* wind, ChainScratch& cs,
                                  DragWork& wk) {
  const int nodes = static_cast<int>(c.x.size());
  const int last = nodes - 1;
  unit_tangents(c, cs, wk);
  wk.speed.resize(nodes);
  const Vec3* v = c.v.data();
  const double* rest = c.rest_m.data();
  const Vec3* tangent = cs.tangent.data();
  double* normal_coef = cs.drag_normal.data();
  double* len2 = wk.len2.data();
  double* speed = wk.speed.data();
  // The flow across the line: U_n = U - (U.t) t, with U the air's velocity past the node.
  for (int j = 0; j < nodes; ++j) {
    const Vec3& t = tangent[j];
    const Vec3 u = wind[j] - v[j];
    const Vec3 un = u - u.dot(t) * t;
    len2[j] = un.squaredNorm();
  }
  for (int j = 0; j < nodes; ++j) speed[j] = std::sqrt(len2[j]);
  // F = 1/2 rho C_D(Re) d l |U_n| U_n: as a coefficient on U_n. Two inner nodes at a time where
  // SSE2 is (C_D's logarithm was a third of a line's drag), the same bits as one at a time.
  auto one_node = [&](int j) {
    normal_coef[j] = k.half_rho_width * cylinder_cd(speed[j] * k.re_per_speed) * node_length(rest, j, last) * speed[j];
  };
  int j = 0;
  if (nodes > 0) one_node(j++);
#if defined(__SSE2__)
  const __m128d half = _mm_set1_pd(0.5), hrw = _mm_set1_pd(k.half_rho_width), rps = _mm_set1_pd(k.re_per_speed);
  for (; j + 1 < last; j += 2) {
    const __m128d sp = _mm_loadu_pd(speed + j);
    const __m128d cd = cylinder_cd2(_mm_mul_pd(sp, rps));
    const __m128d len = _mm_mul_pd(half, _mm_add_pd(_mm_loadu_pd(rest + j - 1), _mm_loadu_pd(rest + j)));
    _mm_storeu_pd(normal_coef + j, _mm_mul_pd(_mm_mul_pd(_mm_mul_pd(hrw, cd), len), sp));
  }
#endif
  for (; j < nodes; ++j) one_node(j);
  // A cylinder has no drag along itself (Hoerner): zeros, written only when something else
  // was there (a chain's scratch serves only a line or only a ribbon, so mostly once).
  if (!cs.drag_tangent_zero || cs.drag_tangent.size() != static_cast<std::size_t>(nodes)) {
    cs.drag_tangent.assign(nodes, 0.0);
    cs.drag_tangent_zero = true;
  }
}

// In passes, as a line's (line_drag): the tangents, the flow past each node, its coefficients.
KENKA_CHAIN_CLONES void ribbon_drag(const ChainDragConstants& k, const ChainState& c, const Vec3* wind,
                                    ChainScratch& cs, DragWork& wk) {
  const int nodes = static_cast<int>(c.x.size());
  const int last = nodes - 1;
  unit_tangents(c, cs, wk);
  cs.drag_tangent_zero = false;
  std::vector<double>&speed_of = wk.speed_of, &across_of = wk.across_of;
  speed_of.resize(nodes);
  across_of.resize(nodes);
  const Vec3* v = c.v.data();
  for (int j = 0; j < nodes; ++j) {
    const Vec3& t = cs.tangent[j];
    const Vec3 u = wind[j] - v[j];
    const Vec3 un = u - u.dot(t) * t;
    across_of[j] = std::sqrt(un.squaredNorm());
    speed_of[j] = std::sqrt(u.squaredNorm());
  }
  // ribbon_coefficients' steps, each a pass over the nodes (the same operations in the same
  // order, so the same bits; a test compares them): its divisions and logarithm two nodes at a
  // time. Worked for every node, and kept only for those it would work out.
  std::vector<double>&len_of = wk.len_of, &term_of = wk.term_of, &sin_of = wk.sin_of, &inv_of = wk.inv_of,
  &lg_of = wk.lg_of;
  len_of.resize(nodes);
  term_of.resize(nodes);
  sin_of.resize(nodes);
  inv_of.resize(nodes);
  lg_of.resize(nodes);
  double* len = len_of.data();
  double* term = term_of.data();
  double* sin_a = sin_of.data();
  double* inv_den = inv_of.data();
  double* lg = lg_of.data();
  const double* speed = speed_of.data();
  const double* across = across_of.data();
  // The aspect ratio's exponential once for each length of ribbon a node stands for (a tail's
  // segments are mostly of one length), not once a node and substep.
  double memo_len = -1.0, memo_term = 0.0;
  for (int j = 0; j < nodes; ++j) {
    len[j] = node_length(c.rest_m.data(), j, last);
    if (len[j] != memo_len && len[j] > 0.0) {
      memo_len = len[j];
      memo_term = ribbon_aspect_term(k, len[j]);
    }
    term[j] = memo_term;
  }
  for (int j = 0; j < nodes; ++j) sin_a[j] = across[j] / speed[j];
  for (int j = 0; j < nodes; ++j) inv_den[j] = 1.0 / (0.56 + 0.44 * sin_a[j]);
  for (int j = 0; j < nodes; ++j) lg[j] = std::max(speed[j] * len[j] * k.inv_nu, 10.0);
  int j = 0;
#if defined(__SSE2__)
  for (; j + 1 < nodes; j += 2) _mm_storeu_pd(lg + j, log10_inline2(_mm_loadu_pd(lg + j)));
#endif
  for (; j < nodes; ++j) lg[j] = log10_inline(lg[j]);
  for (j = 0; j < nodes; ++j) {
    double& normal_coef = cs.drag_normal[j];
    double& tangent_coef = cs.drag_tangent[j];
    normal_coef = 0.0;
    tangent_coef = 0.0;
    if (speed[j] < 1e-9 || len[j] <= 0.0) continue;
    const double cn = 2.0 * (inv_den[j] - term[j]) * sin_a[j];
    const double area = k.width_m * len[j];
    if (across[j] > 1e-9) normal_coef = k.half_rho * cn * area * speed[j] * speed[j] / across[j];
    const double cf = 0.455 / std::pow(lg[j], 2.58);
    tangent_coef = k.half_rho * cf * 2.0 * area * speed[j];
  }
}

}  // namespace

void chain_drag(const Model& model, const ChainMaterial& mat, const ChainState& c, const Vec3* wind, ChainScratch& cs,
                FlierWork& work) {
  const std::size_t nodes = c.x.size();
  cs.tangent.resize(nodes);
  cs.drag_normal.resize(nodes);
  cs.drag_tangent.resize(nodes);
  const ChainDragConstants k(model, mat);
  if (k.cylinder) {
    line_drag(k, c, wind, cs, work.drag);
  } else {
    ribbon_drag(k, c, wind, cs, work.drag);
  }
}

NodeDrag chain_node_drag(const Model& model, const ChainMaterial& mat, const ChainState& c, int j, const Vec3& wind) {
  ChainScratch cs;
  FlierWork work;
  const std::vector<Vec3> winds(c.x.size(), wind);
  chain_drag(model, mat, c, winds.data(), cs, work);
  return {cs.tangent[j], cs.drag_normal[j], cs.drag_tangent[j]};
}

}  // namespace kenka::detail
