// The ground is the plane z = 0 or the arena's terrain (taken as locally level: the contact
// normal is vertical, fine for the gentle slopes of hills). Line and tail nodes are pushed back onto it; the kite's
// outline corners and bridle knot are point contacts on a rigid body. Both use position-level
// contact with Coulomb friction (Mueller, Macklin, Chentanez, Jeschke, Kim, "Detailed Rigid
// Body Simulation with Extended Position Based Dynamics", 2020, section 3.5): the normal
// correction is the depth, and the tangential motion of the contact point during the substep
// is undone up to mu times that correction.
#include <algorithm>
#include <cmath>

#include "flier/flier_stages.hpp"

namespace kenka::detail {

namespace {

// Whether any node of the chain may be below flat ground (z = 0), in one branch-free pass: on
// most substeps none is. A node whose height is not a number counts, as in the loop below.
bool may_touch_flat(const ChainState& c) {
  const Vec3* x = c.x.data();
  const std::size_t nodes = c.x.size();
  int below[4] = {0, 0, 0, 0};
  std::size_t j = 0;
  for (; j + 4 <= nodes; j += 4) {
    for (int k = 0; k < 4; ++k) below[k] |= !(x[j + k].z() >= 0.0);
  }
  for (; j < nodes; ++j) below[0] |= !(x[j].z() >= 0.0);
  return (below[0] | below[1] | below[2] | below[3]) != 0;
}

bool chain_ground(const GroundModel& ground, double mu, ChainState& c, const ChainScratch& cs) {
  if (ground.height_m.empty() && !may_touch_flat(c)) return false;
  bool touched = false;
  for (std::size_t j = 0; j < c.x.size(); ++j) {
    if (cs.inv_mass[j] == 0.0) continue;
    const double h = ground.height_at(c.x[j].x(), c.x[j].y());
    if (c.x[j].z() >= h) continue;
    const double depth = h - c.x[j].z();
    touched = true;
    c.x[j].z() = h;
    Vec3 slide = c.x[j] - cs.x_prev[j];
    slide.z() = 0.0;
    const double s = slide.norm();
    if (s > 0.0) c.x[j] -= slide * std::min(1.0, mu * depth / s);
  }
  return touched;
}

}  // namespace

bool ground_contact(const Model& model, const FlierModel& flier, FlierState& s, FlierScratch& scratch) {
  const double mu = model.env.ground_friction;
  bool touched = chain_ground(model.ground, mu, s.line, scratch.chains[0]);
  for (std::size_t t = 0; t < s.tails.size(); ++t) {
    touched = chain_ground(model.ground, mu, s.tails[t], scratch.chains[1 + t]) || touched;
  }
  if (s.line_cut && s.remnant.segments() > 0) {
    touched = chain_ground(model.ground, mu, s.remnant, scratch.chains[remnant_slot(s)]) || touched;
  }

  if (flier.kite_held) return touched;
  const KiteModel& km = flier.kite;
  KiteBodyState& k = s.kite;
  KiteScratch& ks = scratch.kite;
  const Mat3 R_prev = ks.q_prev.toRotationMatrix();
  const Vec3 n(0.0, 0.0, 1.0);
  bool kite_touched = false;
  Mat3 R = k.q.toRotationMatrix();  // worked out again whenever a contact turns the kite
  auto contact = [&](const Vec3& r_body) {
    const Vec3 r = R * r_body;
    const Vec3 p = k.x + r;
    const double h = model.ground.height_at(p.x(), p.y());
    if (p.z() >= h) return;
    const Mat3& Iinv = ks.inv_inertia_world;
    const double depth = h - p.z();
    kite_touched = true;
    const Vec3 rn = r.cross(n);
    const double w_n = ks.inv_mass + rn.dot(Iinv * rn);
    const double lambda_n = depth / w_n;
    apply_kite_correction(km, k, ks, r, lambda_n * n);
    R = k.q.toRotationMatrix();
    // Static friction: undo the contact point's slide, limited by the cone.
    const Vec3 r2 = R * r_body;
    const Vec3 p_now = k.x + r2;
    const Vec3 p_then = ks.x_prev + R_prev * r_body;
    Vec3 slide = p_now - p_then;
    slide.z() = 0.0;
    const double sl = slide.norm();
    if (sl <= 1e-12) return;
    const Vec3 dir = slide / sl;
    const Vec3 rt = r2.cross(dir);
    const double w_t = ks.inv_mass + rt.dot(Iinv * rt);
    const double lambda_t = std::min(sl / w_t, mu * lambda_n);
    apply_kite_correction(km, k, ks, r2, -lambda_t * dir);
    R = k.q.toRotationMatrix();
  };
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& v : km.outline_body) contact(v);
    contact(km.bridle_body);
  }
  // The kite moved: keep the nodes fixed to it where it is.
  if (kite_touched) {
    attach_to_kite(line_ends(flier, s), k, scratch.kite, s.line);
    for (std::size_t t = 0; t < s.tails.size(); ++t) attach_to_kite(tail_ends(flier, t), k, scratch.kite, s.tails[t]);
  }
  return touched || kite_touched;
}

}  // namespace kenka::detail

namespace kenka {

double GroundModel::height_at(double x, double y) const {
  if (height_m.empty()) return 0.0;
  const double gx = std::clamp(x / cell_m, 0.0, static_cast<double>(nx));
  const double gy = std::clamp(y / cell_m, 0.0, static_cast<double>(ny));
  const int i = std::min(static_cast<int>(gx), nx - 1), j = std::min(static_cast<int>(gy), ny - 1);
  const double tx = gx - i, ty = gy - j;
  auto at = [&](int a, int b) { return static_cast<double>(height_m[a + (nx + 1) * b]); };
  const double lo = at(i, j) + tx * (at(i + 1, j) - at(i, j));
  const double hi = at(i, j + 1) + tx * (at(i + 1, j + 1) - at(i, j + 1));
  return lo + ty * (hi - lo);
}

}  // namespace kenka
