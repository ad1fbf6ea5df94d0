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
  cs.spring_n.assign(n, 0.0);
  cs.must_project = false;
  cs.impulse_sum.assign(n, 0.0);
  cs.x_prev = c.x;

  const Vec3 g(0.0, 0.0, -model.env.gravity_m_s2);
  for (std::size_t j = 0; j < nodes; ++j) {
    const double len = (j > 0 ? c.rest_m[j - 1] : 0.0) + (j < static_cast<std::size_t>(n) ? c.rest_m[j] : 0.0);
    const double m = 0.5 * mat.mass_per_m * len;
    const bool fixed = (j == 0 && (ends.first_on_hand || ends.first_on_kite)) || (j + 1 == nodes && ends.last_on_kite);
    if (!fixed && m > 0.0) {
      cs.inv_mass[j] = 1.0 / m;
      cs.force[j] = m * g;
    }
  }

  const Mat3 R = kite.q.toRotationMatrix();
  const Vec3 lever = R * ends.kite_point_body;
  // Raw pointers: through the vectors the compiler reloads each one's data after every store.
  const Vec3* x = c.x.data();
  const Vec3* v = c.v.data();
  const double* rest = c.rest_m.data();
  const double* inv_mass = cs.inv_mass.data();
  Vec3* force = cs.force.data();
  double* spring_n = cs.spring_n.data();
  for (int i = 0; i < n; ++i) {
    const Vec3 e = x[i + 1] - x[i];
    const double len = e.norm();
    const double stretch = len - rest[i];
    if (stretch <= 0.0 || len <= 0.0) continue;
    const Vec3 dir = e / len;
    // Spring and damper of eq. (3). k_s is the material's E A / l, capped so the explicit
    // spring stays stable at this substep; the projection does the rest.
    const double w_sum = inv_mass[i] + inv_mass[i + 1];
    const double m_eff = w_sum > 0.0 ? 1.0 / w_sum : 0.0;
    const double k_cap = 0.2 * m_eff / (h * h);
    const double k_s = std::min(mat.axial_stiffness_n / rest[i], k_cap);
    const double kd = 2.0 * mat.damping_ratio * std::sqrt(k_s * m_eff);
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
