// Symplectic (semi-implicit) Euler: velocities first, then positions with the new velocities.
// Linearly implicit in the stiff terms, so a light kite or tail in a gale stays stable: node
// drag, the kite's aerodynamic damping of rotation, and its translational drag (Jacobian
// 2|F|/|U|). The projection then moves each body through the same implicit mass.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "flier/flier_stages.hpp"
#include "platform/wide_kernels.hpp"
#include "wind/wind_at.hpp"

namespace kenka::detail {

void integrate_kite(const Model&, const FlierModel& flier, KiteBodyState& kite, KiteScratch& ks, double h) {
  const KiteModel& km = flier.kite;
  ks.x_prev = kite.x;
  ks.q_prev = kite.q;
  ks.dx_correction.setZero();
  ks.dtheta_correction.setZero();
  if (flier.kite_held) {
    // A held kite does not move, and nothing the lines do can move it.
    kite.v.setZero();
    kite.w_body.setZero();
    ks.inv_mass = 0.0;
    ks.inv_inertia_world.setZero();
    ks.force_world.setZero();
    ks.torque_body.setZero();
    return;
  }
  // Linearly implicit in the aerodynamic force: (m + h c) (v' - v) = h F(v).
  ks.inv_mass = 1.0 / (km.mass_kg + h * ks.drag_n_s_m);
  kite.v += h * ks.force_world * ks.inv_mass;
  const Mat3& I = km.inertia_body;
  const Vec3 gyro = kite.w_body.cross(I * kite.w_body);
  // Backward Euler on the aerodynamic damping: (I + h D) w' = I w + h (torque - w x I w).
  const Mat3 A = I + h * Mat3(ks.damping_n_m_s.asDiagonal());
  const Mat3 A_inv = A.inverse();
  kite.w_body = A_inv * (I * kite.w_body + h * (ks.torque_body - gyro));
  const Mat3 R = kite.q.toRotationMatrix();
  ks.inv_inertia_world = R * A_inv * R.transpose();
  kite.x += h * kite.v;
  // q' = q (0, w_body) / 2, then renormalise.
  const Vec3 half = 0.5 * h * kite.w_body;
  const Quat dq(0.0, half.x(), half.y(), half.z());
  Quat q = kite.q;
  q.coeffs() += (kite.q * dq).coeffs();
  kite.q = q.normalized();
  ks.force_world.setZero();
  ks.torque_body.setZero();
}

void attach_to_kite(const ChainEnds& ends, const KiteBodyState& kite, KiteScratch& ks, ChainState& c) {
  if (!ends.first_on_kite && !ends.last_on_kite) return;
  // A substep attaches the line and each tail several times between the kite's moves (two
  // dozen calls a substep on a kite with two tails): the rotation of the last attitude is kept.
  // The attitudes are compared as bytes: -0 and +0 are equal numbers but turn a matrix's zeros
  // differently, and the rotation must be the one of these very numbers.
  if (std::memcmp(kite.q.coeffs().data(), ks.attached_q.coeffs().data(), 4 * sizeof(double)) != 0) {
    ks.attached_q = kite.q;
    ks.attached_R = kite.q.toRotationMatrix();
  }
  const Mat3& R = ks.attached_R;
  const Vec3 r = R * ends.kite_point_body;
  const Vec3 p = kite.x + r;
  const Vec3 v = kite.v + (R * kite.w_body).cross(r);
  const std::size_t j = ends.first_on_kite ? 0 : c.x.size() - 1;
  c.x[j] = p;
  c.v[j] = v;
}

KENKA_CHAIN_CLONES void integrate_chain(const Model& model, const WindGridState& wind_state, const ChainMaterial& mat,
                                        const ChainEnds& ends, ChainState& c, ChainScratch& cs, double h,
                                        FlierWork& work, bool sample_wind) {
  const int nodes = static_cast<int>(c.x.size());
  cs.w_normal.resize(nodes);
  cs.w_tangent.resize(nodes);
  cs.m_normal.resize(nodes);
  // The wind at every node in one call (the grid samples them together), then the drag. Read
  // once a tick, at the nodes' places at its start: the grid's wind itself changes at 30 Hz, a
  // quarter of the tick rate, and within a tick a node moves centimetres across cells of metres
  // (the standard match's 3.125 m), so reading it every substep would cost time for nothing
  // (bench/RESULTS.md, session 23). A reel that let line out or in since has renumbered the
  // nodes: read again.
  if (sample_wind || cs.wind.size() != c.x.size()) wind_at_batch(model, wind_state, c.x, cs.wind);
  chain_drag(model, mat, c, cs.wind.data(), cs, work);
  // Raw pointers: through the vectors the compiler reloads each one's data after every store.
  const double* inv_mass = cs.inv_mass.data();
  const double* mass = cs.mass.data();
  const double* drag_n = cs.drag_normal.data();
  const double* drag_t = cs.drag_tangent.data();
  const Vec3* wind_at = cs.wind.data();
  const Vec3* force = cs.force.data();
  Vec3* v = c.v.data();
  double* w_normal = cs.w_normal.data();
  double* w_tangent = cs.w_tangent.data();
  double* m_normal = cs.m_normal.data();
  Vec3* tangent = cs.tangent.data();
  Vec3* x = c.x.data();
  // The implicit masses first, in a pass of their own (its divisions are independent).
  for (int j = 0; j < nodes; ++j) {
    const double m_n = mass[j] + h * drag_n[j];
    m_normal[j] = m_n;
    w_normal[j] = 1.0 / (m_n + 1e-300);  // + 1e-300: see chain_drag.cpp; nodes that do not move are set below
  }
  for (int j = 0; j < nodes; ++j) {
    if (inv_mass[j] == 0.0) {
      tangent[j] = Vec3::Zero();
      m_normal[j] = 0.0;
      w_normal[j] = 0.0;
      w_tangent[j] = 0.0;
      continue;
    }
    const double m = mass[j];
    const Vec3& wind = wind_at[j];
    // m (v' - v) / h = F + a P_n (wind - v') + b P_t (wind - v'), solved for v' on the
    // normal plane and the tangent separately.
    const Vec3 rhs = m * v[j] + h * force[j];
    const Vec3 rhs_n = rhs + h * drag_n[j] * wind;
    const Vec3& t = tangent[j];
    // A line has no drag along itself: there 1 / (m + 0) is the node's inverse mass.
    const bool along = drag_t[j] != 0.0;
    const Vec3 rhs_t = along ? Vec3(rhs + h * drag_t[j] * wind) : rhs;
    const double w_t = along ? 1.0 / (m + h * drag_t[j]) : inv_mass[j];
    v[j] = (rhs_n - rhs_n.dot(t) * t) * w_normal[j] + (rhs_t.dot(t) * w_t) * t;
    w_tangent[j] = w_t;
    x[j] += h * v[j];  // the drag has read every position already
  }
  (void)ends;
}

}  // namespace kenka::detail
