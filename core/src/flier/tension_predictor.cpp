// The line's tension of the last substep, applied implicitly before the projection.
//
// Without it the unconstrained step moves every node as if the line carried no tension, and
// the projection puts the whole tension back at once along the constraint gradients of the
// predicted positions. Across the line that is an explicit step of the string's wave
// equation, y' = y + (h^2 T / m l) D2 y: with h^2 T / (m l) about 2.6 for the benchmark's
// 100 m line at two substeps of 1/120 s (T 29 N, 0.25 g nodes 0.5 m apart) it is far past the
// explicit limit of 1/2, and a zigzag grew near the kite until the projection's nonlinearity
// held it (nodes at 0.46 m/s in steady flight, 4.7 Newton steps a substep; at one substep
// 1.4-1.8 m/s, 24-26 steps, and the tension 40 % low).
//
// Here the tension T_i of each segment acts as a spring of zero rest length and stiffness
// T_i / len_i, which is the tension force exactly at the current shape, integrated by
// backward Euler: (W^-1 + h^2 L) dx = -h^2 L x, with L the chain's Laplacian of those
// stiffnesses, W each node's inverse mass across the line from the projection's metric (w_n,
// the same in every direction here, which keeps the three coordinates one tridiagonal system),
// the hand fixed and the kite a node of its effective inverse mass along the line. Backward
// Euler is stable at any step and damps the zigzag. What this pulls is the segment's
// multiplier to start from (impulse_sum); the projection then corrects it either way, down
// to zero but never below (fast_projection.cpp), so a line that goes slack loses the tension
// it had. It is the geometric stiffness of Tournier et al. ("Stable Constrained Dynamics",
// SIGGRAPH 2015) applied once, in the predictor, at the last substep's tension, which keeps
// the projection's system tridiagonal.
// Measured on the benchmark's flight (200 segments, 1/240 s substeps): 2.0 Newton steps a
// substep instead of 4.7, nodes near the kite at 0.010 m/s; at 1/120 s 2.3 steps.
#include <algorithm>
#include <cmath>

#include "flier/flier_stages.hpp"
#include "flier/tridiagonal.hpp"
#include "platform/wide_kernels.hpp"

namespace kenka::detail {

KENKA_CHAIN_CLONES void predict_line_tension(const FlierModel& flier, FlierState& s, FlierScratch& scratch, double h,
                                             FlierWork& work) {
  if (s.line_cut) return;  // only a line from the hand to the kite; a cut one has a free end
  ChainState& line = s.line;
  ChainScratch& cs = scratch.chains[0];
  KiteScratch& ks = scratch.kite;
  const int n = line.segments();
  if (n < 2 || static_cast<int>(line.tension_n.size()) != n || ks.inv_mass <= 0.0) return;
  const ChainEnds ends = line_ends(flier, s);

  FlierWork::Predictor& wk = work.predictor;
  std::vector<double>&k = wk.k, &diag = wk.diag, &off = wk.off, &len = wk.len;
  std::vector<Vec3>&rhs = wk.rhs, &dx = wk.dx;
  k.resize(n);
  diag.resize(n);
  off.resize(n);
  len.resize(n);
  rhs.resize(n);
  dx.resize(n);
  const Vec3* x = line.x.data();
  bool any = false;
  // In passes (see chain_drag.cpp): the lengths, the stiffnesses packed, then which may pull.
  for (int i = 0; i < n; ++i) len[i] = (x[i + 1] - x[i]).squaredNorm();
  const double h2 = h * h;
  for (int i = 0; i < n; ++i) {
    len[i] = std::sqrt(len[i]);
    // The spring of eq. (3) is already among this substep's forces: only the rest is the
    // constraint's. + 1e-300: a length of 0 is not divided by (it is left out below).
    k[i] = h2 * (line.tension_n[i] - cs.spring_n[i]) / (len[i] + 1e-300);
  }
  // Which springs may pull: a segment with a tension to pull with and a length.
  for (int i = 0; i < n; ++i) {
    const double t_n = line.tension_n[i] - cs.spring_n[i];
    if (!(std::isfinite(t_n) && t_n > 0.0 && len[i] > 0.0)) k[i] = 0.0;
    any = any || k[i] > 0.0;
  }
  if (!any) return;

  // Unknowns: nodes 1..n (row r is node r + 1); node 0 is the hand. The kite's node n moves
  // as the kite does under a pull along the last segment.
  const Vec3 lever = s.kite.q * ends.kite_point_body;
  const Vec3 g_last = (x[n] - x[n - 1]).normalized();
  const Vec3 rg = lever.cross(g_last);
  const double w_kite = ks.inv_mass + rg.dot(ks.inv_inertia_world * rg);
  for (int r = 0; r < n; ++r) {
    const int j = r + 1;
    const double k_left = k[j - 1];
    const double k_right = j < n ? k[j] : 0.0;
    const double w = j < n ? cs.w_normal[j] : w_kite;
    if (!(w > 0.0)) return;  // a node that cannot move: nothing to predict with
    diag[r] = (j < n ? cs.m_normal[j] : 1.0 / w_kite) + k_left + k_right;
    off[r] = -k_right;
    Vec3 f = k_left * (x[j - 1] - x[j]);
    if (j < n) f += k_right * (x[j + 1] - x[j]);
    rhs[r] = f;
  }
  solve_tridiagonal_twisted<Vec3>(n, diag.data(), off.data(), rhs.data(), dx.data());
  Vec3* xm = line.x.data();
  for (int j = 1; j < n; ++j) xm[j] += dx[j - 1];
  apply_kite_correction(flier.kite, s.kite, ks, lever, dx[n - 1] * (1.0 / w_kite));
  attach_to_kite(ends, s.kite, ks,
                 line);  // the tails follow the kite in the projection, which attaches each chain first
  // What each spring pulled, in the projection's units (mu = T h^2): k_i times the segment's
  // length now. The last segment is measured here, before the tails' projection moves the
  // kite; the others do not move until the line's projection, whose first evaluation measures
  // them (fast_projection.cpp).
  cs.impulse_sum[n - 1] = k[n - 1] * std::sqrt((xm[n] - xm[n - 1]).squaredNorm());
  cs.predicted_k.assign(k.begin(), k.begin() + (n - 1));
  cs.pulled_pending = n - 1;
  // The prediction may already leave every segment within the tolerance (at small substeps it
  // does): the projection still takes a step, so that the tension is what holds the line at
  // its length and not the last one carried on. Skipped, the tension wandered by 10 % a tick
  // at 8 substeps: a stretch left within the tolerance (up to tol l) is an error of up to
  // tol l / (w h^2) in the tension, which grows as the substep shrinks.
  cs.must_project = true;
}

}  // namespace kenka::detail
