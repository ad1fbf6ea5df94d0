// step(): the table of contents of one tick. Each stage lives in the file named after it.
#include <algorithm>
#include <cmath>

#include "kenka/world.hpp"
#include "stages.hpp"

namespace kenka {

namespace {

constexpr double kRetryStrain = 1e-3;
constexpr int kMaxSubsteps = 64;

bool flier_finite(const FlierState& f) {
  auto chain_ok = [](const ChainState& c) {
    for (const auto& p : c.x)
      if (!p.allFinite()) return false;
    for (const auto& p : c.v)
      if (!p.allFinite()) return false;
    return true;
  };
  const auto& k = f.kite;
  if (!k.x.allFinite() || !k.v.allFinite() || !k.q.coeffs().allFinite() || !k.w_body.allFinite()) return false;
  if (!chain_ok(f.line)) return false;
  for (const auto& t : f.tails)
    if (!chain_ok(t)) return false;
  return true;
}

}  // namespace

StepReport step(const Model& model, State& state, const Inputs& inputs) {
  StepReport report;
  thread_local std::vector<detail::FlierScratch> scratch;
  scratch.resize(state.fliers.size());
  const int n_base = std::clamp(model.substeps, 1, kMaxSubsteps);
  // 0. the shared wind moves on (its own, slower rate); the fliers read it during the tick
  detail::advance_wind(model, state);

  for (std::size_t i = 0; i < state.fliers.size(); ++i) {
    const FlierModel& fm = model.fliers[i];
    FlierState& fs = state.fliers[i];
    auto& sc = scratch[i];
    sc.chains.resize(1 + fs.tails.size());

    FlierInput in{fs.hand, 0.0};
    if (i < inputs.fliers.size()) {
      if (detail::input_valid(model, fm, inputs.fliers[i])) {
        in = inputs.fliers[i];
      } else {
        ++report.rejected_inputs;
      }
    }
    const Vec3 hand_start = fs.hand;

    // A jerk in a strong wind (a line snapping taut, a launch in a gale) can stretch the line
    // more in one substep than the projection can take back; then the tick is run again from
    // its start with twice the substeps. The retry depends only on the state, so it is as
    // deterministic as the rest.
    // Kept in a reused buffer: the copy is made every tick and should not allocate.
    thread_local FlierState start;
    start = fs;
    for (int n = n_base;; n *= 2) {
      const double h = model.dt_s / n;
      double worst_left = 0.0;
      for (int k = 0; k < n; ++k) {
        // 1. inputs: hand and reel
        detail::move_hand(fm, fs, hand_start, in.hand_target, k, n, model.dt_s);
        detail::reel_line(fm, fs, in.reel_rate_m_s, h);
        // 2. spars bend under the line's pull
        detail::bend_spars(fm, fs.kite);
        // 3. forces: aerodynamics on the kite, springs, gravity
        detail::kite_aerodynamics(model, state.wind, fm, fs.kite, sc.kite);
        detail::chain_springs(model, fm.line, detail::line_ends(fm), fm.kite, fs.kite, fs.line, sc.chains[0], sc.kite,
                              h);
        for (std::size_t t = 0; t < fs.tails.size(); ++t) {
          detail::chain_springs(model, fm.tails[t], detail::tail_ends(fm, t), fm.kite, fs.kite, fs.tails[t],
                                sc.chains[1 + t], sc.kite, h);
        }
        // 4. integrate: kite, then the free nodes (drag implicit)
        detail::integrate_kite(model, fm, fs.kite, sc.kite, h);
        detail::integrate_chain(model, state.wind, fm.line, detail::line_ends(fm), fs.line, sc.chains[0], h);
        for (std::size_t t = 0; t < fs.tails.size(); ++t) {
          detail::integrate_chain(model, state.wind, fm.tails[t], detail::tail_ends(fm, t), fs.tails[t], sc.chains[1 + t],
                                  h);
        }
        // 5. constraints: inextensible line and tails, coupled to the kite
        worst_left = std::max(worst_left, detail::fast_projection(model, fm, fs, sc, h));
        // 6. ground
        detail::ground_contact(model, fm, fs, sc);
        // 7. velocities and tensions
        detail::finish_substep(fm, fs, sc, h);
      }
      if (worst_left <= kRetryStrain || n >= kMaxSubsteps) break;
      fs = start;
      ++report.refined_ticks;
    }

    if (!flier_finite(fs)) {
      // Never hand on a corrupt state: the flier stays as it was at the start of the tick.
      fs = start;
      report.errors.push_back("flier " + std::to_string(i) + ": state is not finite at tick " +
                              std::to_string(state.tick) + "; kept the state of the tick before");
    }
    report.max_line_strain = std::max(report.max_line_strain, max_strain(fs.line));
  }
  ++state.tick;
  return report;
}

}  // namespace kenka
