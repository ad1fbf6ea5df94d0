// Node masses, gravity and the springs of equation (3), F = k_s dl + k_d v, acting only when
// a segment is stretched: a line pulls, it never pushes.
#include <algorithm>
#include <cmath>

#include "stages.hpp"

namespace kenka::detail {

void chain_springs(const Model& model, const ChainMaterial& mat, const ChainEnds& ends, const KiteModel&,
                   const KiteBodyState& kite, const ChainState& c, ChainScratch& cs, KiteScratch& ks, double h) {
  const int n = c.segments();
  const std::size_t nodes = c.x.size();
  cs.force.assign(nodes, Vec3::Zero());
  cs.inv_mass.assign(nodes, 0.0);
  cs.mass.assign(nodes, 0.0);
  cs.spring_n.assign(n, 0.0);
  cs.must_project = false;
  cs.impulse_sum.assign(n, 0.0);
  cs.x_prev = c.x;

  // In passes, each with independent iterations, so that the divisions and square roots of one
  // node or segment need not wait on those of the one before (see chain_drag.cpp).
  const Vec3 g(0.0, 0.0, -model.env.gravity_m_s2);
  const double half_mass_per_m = 0.5 * mat.mass_per_m;
  double* mass = cs.mass.data();
  double* inv_m = cs.inv_mass.data();
  const double* rest = c.rest_m.data();
  for (std::size_t j = 0; j < nodes; ++j) {
    const double len = (j > 0 ? rest[j - 1] : 0.0) + (j < static_cast<std::size_t>(n) ? rest[j] : 0.0);
    mass[j] = half_mass_per_m * len;
  }
  if (nodes > 0) {
    if (ends.first_on_hand || ends.first_on_kite) mass[0] = 0.0;
    if (ends.last_on_kite) mass[nodes - 1] = 0.0;
  }
  // + 1e-300 leaves every real mass as it is and 0 undivided by; a node without mass gets 0.
  for (std::size_t j = 0; j < nodes; ++j) inv_m[j] = 1.0 / (mass[j] + 1e-300);
  Vec3* force = cs.force.data();
  for (std::size_t j = 0; j < nodes; ++j) {
    if (mass[j] > 0.0) {
      force[j] = mass[j] * g;
    } else {
      mass[j] = 0.0;
      inv_m[j] = 0.0;
    }
  }

  const Mat3 R = kite.q.toRotationMatrix();
  const Vec3 lever = R * ends.kite_point_body;
  // Raw pointers: through the vectors the compiler reloads each one's data after every store.
  const Vec3* x = c.x.data();
  const Vec3* v = c.v.data();
  const double* inv_mass = cs.inv_mass.data();
  double* spring_n = cs.spring_n.data();
  thread_local std::vector<double> len_of, inv_len_of, m_eff_of;
  len_of.resize(n);
  inv_len_of.resize(n);
  m_eff_of.resize(n);
  double* seg_len = len_of.data();
  double* inv_len = inv_len_of.data();
  double* seg_m_eff = m_eff_of.data();
  for (int i = 0; i < n; ++i) seg_len[i] = (x[i + 1] - x[i]).squaredNorm();
  for (int i = 0; i < n; ++i) {
    seg_len[i] = std::sqrt(seg_len[i]);
    inv_len[i] = 1.0 / (seg_len[i] + 1e-300);
    seg_m_eff[i] = 1.0 / (inv_mass[i] + inv_mass[i + 1] + 1e-300);  // 1e300 where both ends are fixed: see below
  }
  const double inv_h = 1.0 / h, inv_h2 = inv_h * inv_h;
  const double damping = 2.0 * mat.damping_ratio;
  // With k_s = k_cap = 0.2 m_eff / h^2 (any line of a real material at these substeps), the
  // damper's sqrt(k_s m_eff) is sqrt(0.2) m_eff / h.
  constexpr double kSqrtCap = 0.4472135954999579;  // sqrt(0.2)
  for (int i = 0; i < n; ++i) {
    const double len = seg_len[i];
    const double stretch = len - rest[i];
    if (stretch <= 0.0 || len <= 0.0) continue;
    const Vec3 dir = (x[i + 1] - x[i]) * inv_len[i];
    // Spring and damper of eq. (3). k_s is the material's E A / l, capped so the explicit
    // spring stays stable at this substep; the projection does the rest.
    const double m_eff = inv_mass[i] + inv_mass[i + 1] > 0.0 ? seg_m_eff[i] : 0.0;
    const double k_cap = 0.2 * m_eff * inv_h2;
    double k_s = k_cap, kd = damping * kSqrtCap * m_eff * inv_h;
    if (mat.axial_stiffness_n < k_cap * rest[i]) {
      k_s = mat.axial_stiffness_n / rest[i];
      kd = damping * std::sqrt(k_s * m_eff);
    }
    const double rate = (v[i + 1] - v[i]).dot(dir);
    const double f = std::max(0.0, k_s * stretch + kd * rate);
    spring_n[i] = f;
    force[i] += f * dir;
    force[i + 1] -= f * dir;
    // The kite feels the spring at its attachment point.
    if (i == 0 && ends.first_on_kite) {
      ks.force_world += f * dir;
      ks.torque_body += R.transpose() * lever.cross(f * dir);
    }
    if (i == n - 1 && ends.last_on_kite) {
      ks.force_world -= f * dir;
      ks.torque_body += R.transpose() * lever.cross(-f * dir);
    }
  }
}

}  // namespace kenka::detail
