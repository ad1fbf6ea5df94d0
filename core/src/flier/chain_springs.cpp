// Node masses, gravity and the springs of equation (3), F = k_s dl + k_d v, acting only when
// a segment is stretched: a line pulls, it never pushes.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "flier/flier_stages.hpp"
#include "platform/wide_kernels.hpp"

namespace kenka::detail {

namespace {

// Half of each segment beside a node (one at the ends), none for a node held by the hand or
// the kite; and each segment's effective mass 1 / (w_i + w_(i+1)), 0 between two held nodes.
void node_masses(const ChainMaterial& mat, const ChainState& c, int ends_key, ChainScratch& cs) {
  const int n = c.segments();
  const std::size_t nodes = c.x.size();
  cs.mass.resize(nodes);
  cs.inv_mass.resize(nodes);
  cs.m_eff.resize(n);
  const double half_mass_per_m = 0.5 * mat.mass_per_m;
  double* mass = cs.mass.data();
  double* inv_m = cs.inv_mass.data();
  const double* rest = c.rest_m.data();
  if (nodes > 0) {
    mass[0] = half_mass_per_m * (n > 0 ? rest[0] : 0.0);
    for (std::size_t j = 1; j + 1 < nodes; ++j) mass[j] = half_mass_per_m * (rest[j - 1] + rest[j]);
    if (nodes > 1) mass[nodes - 1] = half_mass_per_m * rest[n - 1];
    if (ends_key & 1) mass[0] = 0.0;
    if (ends_key & 2) mass[nodes - 1] = 0.0;
  }
  // + 1e-300 leaves every real mass as it is and 0 undivided by; a node without mass gets 0.
  for (std::size_t j = 0; j < nodes; ++j) inv_m[j] = 1.0 / (mass[j] + 1e-300);
  for (std::size_t j = 0; j < nodes; ++j) {
    if (!(mass[j] > 0.0)) {
      mass[j] = 0.0;
      inv_m[j] = 0.0;
    }
  }
  for (int i = 0; i < n; ++i) {
    const double w_sum = inv_m[i] + inv_m[i + 1];
    cs.m_eff[i] = w_sum > 0.0 ? 1.0 / w_sum : 0.0;
  }
}

}  // namespace

KENKA_CHAIN_CLONES void chain_springs(const Model& model, const ChainMaterial& mat, const ChainEnds& ends,
                                      const KiteModel&, const KiteBodyState& kite, const ChainState& c,
                                      ChainScratch& cs, KiteScratch& ks, double h, FlierWork& work) {
  const int n = c.segments();
  const std::size_t nodes = c.x.size();
  cs.force.resize(nodes);
  cs.spring_n.assign(n, 0.0);
  cs.must_project = false;
  cs.pulled_pending = 0;
  cs.impulse_sum.assign(n, 0.0);
  cs.x_prev = c.x;

  // The node masses and each segment's effective mass change only with the rest lengths (the
  // reel), the material and which ends are held: worked out again only then. The lengths are
  // compared as bytes (equal bytes are equal lengths; a comparison of the numbers one by one
  // was 6 % of the springs' time).
  const int ends_key = ((ends.first_on_hand || ends.first_on_kite) ? 1 : 0) | (ends.last_on_kite ? 2 : 0);
  const bool same_lengths = cs.masses_for.rest_m.size() == c.rest_m.size() &&
                            (c.rest_m.empty() || std::memcmp(cs.masses_for.rest_m.data(), c.rest_m.data(),
                                                             c.rest_m.size() * sizeof(double)) == 0);
  if (!same_lengths || cs.masses_for.mass_per_m != mat.mass_per_m || cs.masses_for.ends != ends_key) {
    node_masses(mat, c, ends_key, cs);
    cs.masses_for = {c.rest_m, mat.mass_per_m, ends_key};
  }
  const Vec3 g(0.0, 0.0, -model.env.gravity_m_s2);
  const double* mass = cs.mass.data();
  Vec3* force = cs.force.data();
  for (std::size_t j = 0; j < nodes; ++j) force[j] = mass[j] > 0.0 ? Vec3(mass[j] * g) : Vec3::Zero();

  const Mat3 R = kite.q.toRotationMatrix();
  const Vec3 lever = R * ends.kite_point_body;
  // Raw pointers: through the vectors the compiler reloads each one's data after every store.
  const Vec3* x = c.x.data();
  const Vec3* v = c.v.data();
  const double* rest = c.rest_m.data();
  double* spring_n = cs.spring_n.data();
  std::vector<double>&len_of = work.springs.len_of, &inv_len_of = work.springs.inv_len_of;
  len_of.resize(n);
  inv_len_of.resize(n);
  double* seg_len = len_of.data();
  double* inv_len = inv_len_of.data();
  const double* seg_m_eff = cs.m_eff.data();
  // In passes, each with independent iterations, so that the square roots and divisions of one
  // segment need not wait on those of the one before (see chain_drag.cpp).
  for (int i = 0; i < n; ++i) seg_len[i] = (x[i + 1] - x[i]).squaredNorm();
  for (int i = 0; i < n; ++i) {
    seg_len[i] = std::sqrt(seg_len[i]);
    inv_len[i] = 1.0 / (seg_len[i] + 1e-300);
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
    const double m_eff = seg_m_eff[i];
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
