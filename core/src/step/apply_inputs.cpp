#include <cmath>

#include "step/stages.hpp"

namespace kenka::detail {

bool input_valid(const Model& model, const FlierModel& flier, const FlierInput& in) {
  if (!in.hand_target.allFinite() || !std::isfinite(in.reel_rate_m_s)) return false;
  if (in.hand_target.cwiseAbs().maxCoeff() > model.world_limit_m) return false;
  if (in.hand_target.z() < 0.0) return false;
  return std::abs(in.reel_rate_m_s) <= flier.max_reel_m_s;
}

void move_hand(const FlierModel& flier, FlierState& s, const Vec3& hand_start, const Vec3& hand_goal, int substep,
               int substeps, double dt_tick) {
  // A hand cannot jump: the goal is approached at most at the hand's top speed.
  Vec3 delta = hand_goal - hand_start;
  const double reach = flier.max_hand_speed_m_s * dt_tick;
  if (delta.norm() > reach) delta *= reach / delta.norm();
  s.hand_v = delta / dt_tick;
  s.hand = hand_start + delta * (static_cast<double>(substep + 1) / static_cast<double>(substeps));
  ChainState& held = s.line_cut ? s.remnant : s.line;
  if (held.x.empty()) return;
  held.x[0] = s.hand;
  held.v[0] = s.hand_v;
}

}  // namespace kenka::detail
