// Aerodynamic loads on the kite, section 3.2, 3.3 and 3.6 of the paper:
// - pitch: the flow projected on the body y-z plane meets each pitch strip; lift and drag
//   from the tables (AR = span^2 / area) act at the centre of pressure r c from the strip's
//   leading edge and give the forces along y and z and the moment about x;
// - roll: the flow projected on the x-z plane meets each roll strip (chord = its width,
//   AR = height^2 / area); it gives the sideways force along x and the moment about y;
// - yaw: no aerodynamic moment; damping stands in for the bent spars' restoring moment.
// Lift has the direction of equation (1), (U x n) x U, and the textbook magnitude
// 1/2 rho S C_L |U|^2, which is how the tables' C_L is defined.
#include <algorithm>
#include <cmath>

#include "flier/flier_stages.hpp"
#include "wind/wind_at.hpp"

namespace kenka::detail {

namespace {

struct PlaneForce {
  double along;   // force along the strip's chord axis (y for pitch, x for roll), body frame
  double normal;  // force along body z
  double alpha_deg;
  bool upwind_is_high;  // the leading edge is the strip's +y (pitch) or +x (roll) edge
};

// u: flow along the chord axis, w: flow along the normal (relative air velocity, body frame).
PlaneForce plane_force(const AeroTable& aero, double ar, double rho, double area, double u, double w) {
  PlaneForce f{0.0, 0.0, 0.0, u < 0.0};
  const double speed2 = u * u + w * w;
  if (speed2 < 1e-12) return f;
  const double speed = std::sqrt(speed2);
  f.alpha_deg = std::atan2(std::abs(w), std::abs(u)) * kDegPerRad;
  const double q_s = 0.5 * rho * area;
  const double cd = aero.drag(f.alpha_deg, ar);
  const double cl = aero.lift(f.alpha_deg, ar);
  // Drag along the flow: D = 1/2 C_D rho S |U| U.
  f.along = q_s * cd * speed * u;
  f.normal = q_s * cd * speed * w;
  // Lift along the normal's component perpendicular to the flow, (U x n) x U / |..|.
  // With n = (0, 1) in (chord, normal) coordinates: n_perp = n - (n.U) U / |U|^2.
  const double nu = -w * u / speed2;
  const double nw = 1.0 - w * w / speed2;
  const double nn = std::sqrt(nu * nu + nw * nw);
  if (nn > 1e-12) {
    const double sgn = w >= 0.0 ? 1.0 : -1.0;  // lift points to the side the flow leaves to
    f.along += q_s * cl * speed2 * sgn * nu / nn;
    f.normal += q_s * cl * speed2 * sgn * nw / nn;
  }
  return f;
}

double normal_coefficient(const AeroTable& aero, double ar, double alpha_deg) {
  const double rad = alpha_deg / kDegPerRad;
  return aero.lift(alpha_deg, ar) * std::cos(rad) + aero.drag(alpha_deg, ar) * std::sin(rad);
}

// dF/dw = C_N'(alpha) |u| + 2 C_N |w| for F = C_N (u^2 + w^2), C_N = C_L cos a + C_D sin a;
// C_N' per radian by central difference over 1 deg. Past the normal force's maximum the
// slope turns negative; a stalled plate still resists rotation, so it is held at >= 0.
double normal_force_rate(const AeroTable& aero, double ar, double alpha_deg, double u, double w) {
  const double lo = std::max(0.0, alpha_deg - 0.5), hi = std::min(90.0, alpha_deg + 0.5);
  const double slope =
      std::max(0.0, (normal_coefficient(aero, ar, hi) - normal_coefficient(aero, ar, lo)) / ((hi - lo) / kDegPerRad));
  return slope * std::abs(u) + 2.0 * normal_coefficient(aero, ar, alpha_deg) * std::abs(w);
}

}  // namespace

void kite_aerodynamics(const Model& model, const WindGridState& wind, const FlierModel& flier, KiteBodyState& kite,
                       KiteScratch& out, FlierWork& work) {
  const KiteModel& km = flier.kite;
  const AeroTable& aero = model.aero;
  const double rho = model.env.air_density_kg_m3;
  const Mat3 R = kite.q.toRotationMatrix();
  const Vec3 w_world = R * kite.w_body;
  const double scale = kite.span_ratio;

  // The wind at every strip's middle and the kite's centre, read as one batch (sample_wind_batch
  // reads four points at a time, to the same values as one by one): the strips in order, the
  // centre last.
  std::vector<Vec3>&arm = work.aero.arm, &at = work.aero.at, &wind_there = work.aero.wind_there;
  arm.clear();
  at.clear();
  for (const auto& s : km.pitch_strips) arm.push_back(R * Vec3(s.x_m * scale, 0.5 * (s.y_top_m + s.y_bottom_m), 0.0));
  for (const auto& s : km.roll_strips) {
    arm.push_back(R * Vec3(0.5 * (s.x_left_m * scale + s.x_right_m * scale), s.y_m, 0.0));
  }
  arm.push_back(R * Vec3::Zero());
  for (const Vec3& r : arm) at.push_back(kite.x + r);
  wind_at_batch(model, wind, at, wind_there);
  std::size_t next = 0;
  auto relative_flow_body = [&]() {
    const Vec3& r = arm[next];
    const Vec3 u = wind_there[next] - (kite.v + w_world.cross(r));
    ++next;
    return Vec3(R.transpose() * u);
  };

  Vec3 force = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
  Vec3 damping = Vec3::Zero();  // M = -damping .* w_body, integrated implicitly

  // Each strip meets the flow at its middle; the table places the force at the centre of
  // pressure. A rotating kite also meets a flow that changes along the chord: the normal
  // velocity at chord position s changes by -omega s. The normal force per unit chord is
  // 1/2 rho b F(u, w) with F = C_N(alpha) (u^2 + w^2), alpha = atan(|w| / |u|); linearised,
  // dF/dw = C_N'(alpha) |u| + 2 C_N |w|, and its moment integrated over the chord is the
  // quasi-steady damping -1/2 rho S (c^2 / 12) (C_N' |u| + 2 C_N |w|) omega (strip theory of a
  // rotating flat plate; it adds no net force).
  for (const auto& s : km.pitch_strips) {
    const double c = s.y_top_m - s.y_bottom_m;
    const double area = s.width_m * scale * c;
    const Vec3 u = relative_flow_body();
    const PlaneForce f = plane_force(aero, km.aspect_ratio_pitch, rho, area, u.y(), u.z());
    const double r = aero.cp_fraction(f.alpha_deg) * c;
    // Air flowing toward -y meets the top edge first.
    const double y_cp = f.upwind_is_high ? s.y_top_m - r : s.y_bottom_m + r;
    force.y() += f.along;
    force.z() += f.normal;
    torque.x() += y_cp * f.normal;  // (r x F)_x with r = (x, y_cp, 0)
    damping.x() +=
        0.5 * rho * area * c * c / 12.0 * normal_force_rate(aero, km.aspect_ratio_pitch, f.alpha_deg, u.y(), u.z());
  }
  for (const auto& s : km.roll_strips) {
    const double xl = s.x_left_m * scale, xr = s.x_right_m * scale;
    const double b = xr - xl;
    const double area = b * s.height_m;
    const Vec3 u = relative_flow_body();
    const PlaneForce f = plane_force(aero, km.aspect_ratio_roll, rho, area, u.x(), u.z());
    const double r = aero.cp_fraction(f.alpha_deg) * b;
    const double x_cp = f.upwind_is_high ? xr - r : xl + r;
    force.x() += f.along;
    torque.y() += -x_cp * f.normal;  // (r x F)_y with r = (x_cp, y, 0), F = (Fx, 0, Fz)
    damping.y() +=
        0.5 * rho * area * b * b / 12.0 * normal_force_rate(aero, km.aspect_ratio_roll, f.alpha_deg, u.x(), u.z());
  }
  const Vec3 u_centre = relative_flow_body();
  const double speed = u_centre.norm();
  damping.z() = km.yaw_damping * 0.5 * rho * speed * km.area_m2 * scale * km.span_m * km.span_m;
  // The damping grows with the wind; integrate_kite takes it implicitly so that it stays
  // stable at any wind speed.
  out.damping_n_m_s = damping;
  kite.angle_of_attack_deg = std::atan2(std::abs(u_centre.z()), std::abs(u_centre.y())) * kDegPerRad;

  out.force_world = R * force + Vec3(0.0, 0.0, -km.mass_kg * model.env.gravity_m_s2);
  // How fast the aerodynamic force changes with the kite's own velocity: for a force that
  // grows as |U|^2, |dF/dv| = 2 |F| / |U|. integrate_kite uses it as the Jacobian of a linearly
  // implicit step, so a light kite in a strong wind stays stable.
  out.drag_n_s_m = 2.0 * force.norm() / std::max(speed, 1.0);
  out.torque_body = torque;
}

}  // namespace kenka::detail
