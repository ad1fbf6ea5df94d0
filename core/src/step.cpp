// step(): the table of contents of one tick. Each stage lives in the file named after it.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <tuple>

#include "kenka/stage_profile.hpp"
#include "kenka/step_workspace.hpp"
#include "kenka/world.hpp"
#include "retry_islands.hpp"
#include "stages.hpp"
#include "step_scratch.hpp"

namespace kenka {

namespace {

constexpr double kRetryStrain = 1e-3;
// What contacts and the ground leave stretched at the end of a substep is taken back by the
// next substep's projection; it calls for a retry only when it is large, and when
// kContactRounds more rounds of the projection and the contacts in that substep have not taken
// it back (a replay of 8 remote bots on the meadow, 30 s: 576 ticks of 3600 run again without
// those rounds, 25 with up to four). A tangle of lines pressed together leaves a little
// everywhere, and finer substeps hardly ease it.
constexpr double kRetryContactStrain = 5e-3;
constexpr int kContactRounds = 4;
constexpr int kMaxSubsteps = 64;
// A retry that leaves the line within kTolerableStrain, and has not cut the worst excess over
// the limits by a quarter, is the last: a tangle of lines pressed together stays about as
// stretched however fine the substeps (measured in a 16-player match: 1.0-2.2e-3 left at 2, 4,
// 8, 16 and 32 substeps alike), and each doubling costs as much as all the tries before it.
// Larger strains (a jerk in a gale, a line sawn hard) go on to the finest substeps: there,
// halving the substep may not help at first and still does later.
constexpr double kTolerableStrain = 3e-3;
// The same for what contacts leave, up to the 1 % the lines are held to (issue #2): a tangle
// that stays at 0.5-1 % however fine the substeps went on to 64 while it stayed over
// kRetryContactStrain (a replay of 8 remote bots, 30 s: 616 ticks refined, 296 of them to 64
// substeps; stopping at 0.8 %, 107 and none past 32). A match of 7 host bots and a remote one
// took 20.4 s to re-simulate its 30 s with the stop at 0.8 % (480 ticks refined, 115 to 64
// substeps), 3.7 s at 1 % (158, 12).
constexpr double kTolerableContactStrain = 1e-2;
constexpr double kRetryMinGain = 0.75;
// A retry that leaves the lines within the 1 % they are held to (issue #2) but more excess than
// an earlier try of the tick is the last too: tangles that finer substeps made worse (in a
// 16-player match of remote bots, 0.1 % left at 8 substeps and 0.43 % at 16; 0.28 % at 2 and
// 0.34 % at 4) went on to 64 substeps while no try was tolerable, the slowest ticks (50 ms).
constexpr double kLineBoundStrain = 1e-2;

// Stages 1-4 of one substep for one flier: its hand and reel, spars, forces, integration.
void advance_flier(const Model& model, const State& state, const FlierModel& fm, FlierState& fs,
                   detail::FlierScratch& sc, detail::FlierWork& work, const FlierInput& in, const Vec3& hand_start,
                   int k, int n) {
  const double h = model.dt_s / n;
  // 1. inputs: hand and reel
  detail::move_hand(fm, fs, hand_start, in.hand_target, k, n, model.dt_s);
  detail::reel_line(fm, fs, in.reel_rate_m_s, h);
  // 2. spars bend under the line's pull
  detail::bend_spars(fm, fs.kite);
  // 3. forces: aerodynamics on the kite, springs, gravity
  const detail::ChainEnds line = detail::line_ends(fm, fs);
  detail::kite_aerodynamics(model, state.wind, fm, fs.kite, sc.kite, work);
  detail::chain_springs(model, fm.line, line, fm.kite, fs.kite, fs.line, sc.chains[0], sc.kite, h, work);
  for (std::size_t t = 0; t < fs.tails.size(); ++t) {
    detail::chain_springs(model, fm.tails[t], detail::tail_ends(fm, t), fm.kite, fs.kite, fs.tails[t], sc.chains[1 + t],
                          sc.kite, h, work);
  }
  const std::size_t rest = detail::remnant_slot(fs);
  if (fs.line_cut && fs.remnant.segments() > 0) {
    detail::chain_springs(model, fm.line, detail::remnant_ends(), fm.kite, fs.kite, fs.remnant, sc.chains[rest],
                          sc.kite, h, work);
  }
  // 4. integrate: kite, then the free nodes (drag implicit); the chains read the wind at the
  // tick's first substep
  const bool sample_wind = k == 0;
  detail::integrate_kite(model, fm, fs.kite, sc.kite, h);
  detail::integrate_chain(model, state.wind, fm.line, line, fs.line, sc.chains[0], h, work, sample_wind);
  for (std::size_t t = 0; t < fs.tails.size(); ++t) {
    detail::integrate_chain(model, state.wind, fm.tails[t], detail::tail_ends(fm, t), fs.tails[t], sc.chains[1 + t], h,
                            work, sample_wind);
  }
  if (fs.line_cut && fs.remnant.segments() > 0) {
    detail::integrate_chain(model, state.wind, fm.line, detail::remnant_ends(), fs.remnant, sc.chains[rest], h, work,
                            sample_wind);
  }
  // 4b. the line's tension of the last substep, implicitly: the projection starts from it
  detail::predict_line_tension(fm, fs, sc, h, work);
}

// A flier's line strain after the contacts: as its last projection left it unless a contact
// moved some of it this substep; only then measured again by max_strain, a pass over the line
// that had been made twice a substep for every flier.
double line_strain_now(const State& state, const std::vector<detail::FlierScratch>& scratch,
                       const detail::ContactStats& stats, std::size_t i) {
  return stats.moved[i] ? max_strain(state.fliers[i].line) : scratch[i].line_strain;
}

// Stage 6: the fliers touch. Contacts that leave a line stretched (lines pressed into each
// other, a fast line stopped by another) get more rounds of the projection and the contacts,
// each begun by one step of the touching lines' lengths and their contacts together
// (joint_projection.cpp): much cheaper than running the tick again with finer substeps. Taken
// in turn alone, the two kinds of constraint undid each other where lines hang hooked round
// each other: in the standard match's tangle of five lines (seconds 70-110) each round took
// back a few per cent of the stretch, and most ticks were run again (883 of the 1200 of seconds
// 80-90; with the joint step 18 retries instead of 1137). Before it, one round had mostly been
// enough elsewhere: in a replay of 8 remote bots (30 s) 48 substeps needed a second, 21 a
// third, 13 a fourth and 8 more than four. The rounds are for the stretched fliers' islands
// alone: the others' contacts are done (in a 16-player match of remote bots, rounds for all
// sixteen had been most of the step).
// `mask`: the fliers of a retry (null: all).
void touch(const Model& model, State& state, detail::StepScratch& ws, double h, const std::vector<std::uint8_t>* mask) {
  std::vector<detail::FlierScratch>& scratch = ws.fliers;
  detail::ContactStats& stats = ws.contact_stats;
  const std::vector<std::uint8_t>& active = ws.active;
  detail::line_contacts(model, state, scratch, h, stats, ws.contact_work, detail::ContactPass::First, mask);
  const std::size_t fliers = state.fliers.size();
  std::vector<std::uint8_t>& rounds = ws.rounds;  // the fliers the rounds are for
  rounds = active;
  std::vector<double>& strain_of = ws.strain_of;
  strain_of.assign(fliers, 0.0);
  for (int round = 0; round < kContactRounds; ++round) {
    double strain = 0.0;
    for (std::size_t i = 0; i < fliers; ++i) {
      if (rounds[i]) {
        strain_of[i] = line_strain_now(state, scratch, stats, i);
        strain = std::max(strain, strain_of[i]);
      }
    }
    if (strain <= kRetryContactStrain) return;
    if (round == 0) {
      const std::vector<int> island = detail::islands(stats, state.contacts, fliers);
      std::vector<std::uint8_t> stretched_island(fliers, 0);
      for (std::size_t i = 0; i < fliers; ++i) {
        if (active[i] && strain_of[i] > kRetryContactStrain) stretched_island[island[i]] = 1;
      }
      for (std::size_t i = 0; i < fliers; ++i) rounds[i] = active[i] && stretched_island[island[i]];
    }
    detail::project_touching_chains(model, state, scratch, stats.touches, rounds, ws.contact_work);
    for (std::size_t i = 0; i < fliers; ++i) {
      if (rounds[i]) detail::fast_projection(model, model.fliers[i], state.fliers[i], scratch[i], h, ws.flier_work);
    }
    const bool all = std::find(rounds.begin(), rounds.end(), 0) == rounds.end();
    detail::line_contacts(model, state, scratch, h, stats, ws.contact_work, detail::ContactPass::Again,
                          all ? nullptr : &rounds);
  }
}

}  // namespace

StepReport step(const Model& model, State& state, const Inputs& inputs) {
  StepWorkspace workspace;
  workspace.scratch().one_tick = true;
  return step(model, state, inputs, workspace);
}

StepReport step(const Model& model, State& state, const Inputs& inputs, StepWorkspace& workspace) {
  StepReport report;
  detail::StepScratch& ws = workspace.scratch();
  std::vector<detail::FlierScratch>& scratch = ws.fliers;
  const std::size_t fliers = state.fliers.size();
  scratch.resize(fliers);
  const int n_base = std::clamp(model.substeps, 1, kMaxSubsteps);
  detail::stage_start(ws);
  // 0. the shared wind moves on (its own, slower rate); the fliers read it during the tick
  detail::advance_wind(model, state, ws, report.wind_from_ahead);
  detail::stage_done(ws, Stage::Wind);

  // 1. inputs: validated; with ground players, their bodies walk (Box2D) and carry the hands.
  // The tick's per-flier lists are reused buffers, like the copy below: a tick should not
  // allocate (a dozen allocations had been 1 % of a flight).
  std::vector<FlierInput>& in = ws.in;
  in.assign(fliers, FlierInput{});
  for (std::size_t i = 0; i < fliers; ++i) in[i] = {state.fliers[i].hand, 0.0};
  if (model.ground_players.enabled) {
    detail::move_players(model, state, inputs, in, report.rejected_inputs);
  } else {
    for (std::size_t i = 0; i < fliers && i < inputs.fliers.size(); ++i) {
      if (detail::input_valid(model, model.fliers[i], inputs.fliers[i])) {
        in[i] = inputs.fliers[i];
      } else {
        ++report.rejected_inputs;
      }
    }
  }
  for (std::size_t i = 0; i < fliers; ++i) {
    scratch[i].chains.resize(2 + state.fliers[i].tails.size());
    scratch[i].projection_iterations = 0;
  }
  detail::stage_done(ws, Stage::Players);

  // A jerk in a strong wind (a line snapping taut, a launch in a gale) can stretch a line more
  // in one substep than the projection can take back; then the tick is run again from its
  // start with twice the substeps, and again while each doubling helps (kRetryMinGain): for
  // the fliers that left a line stretched and those that contacts couple them with this tick
  // (`islands`), the others' substeps standing as they were. A retry that comes near a flier
  // outside it takes that flier's island in and runs again. The retry depends only on the
  // state, so it is as deterministic as the rest. Kept in reused buffers:
  // the copy is made every tick and should not allocate.
  // The wear record can be long and changes only once the tick is done: it stays out of the copy.
  std::vector<FlierState>& start = ws.start;
  ContactState& contacts_start = ws.contacts_start;
  std::vector<WearRecord>& wear = ws.wear;
  wear.resize(fliers);
  for (std::size_t i = 0; i < fliers; ++i) {
    wear[i] = WearRecord{};
    wear[i].swap(state.fliers[i].wear);
  }
  start = state.fliers;
  contacts_start = state.contacts;
  std::vector<Vec3>& hand_start = ws.hand_start;
  hand_start.resize(fliers);
  for (std::size_t i = 0; i < fliers; ++i) hand_start[i] = state.fliers[i].hand;
  std::vector<std::uint8_t>& active = ws.active;
  active.assign(fliers, 1);
  std::vector<int> island;     // set after the first try, when it is run again
  detail::ContactStats first;  // the first try's, kept only when it is run again
  detail::ContactStats& contact_stats = ws.contact_stats;
  double last_excess = 0.0, best_excess = 0.0;
  // Each flier's line strain at the end of its last substep: what the report gives, unless the
  // state is put back below.
  std::vector<double>&strain_now = ws.strain_now, &worst_left = ws.worst_left, &worst_contact = ws.worst_contact,
  &excess_of = ws.excess_of;
  strain_now.assign(fliers, 0.0);
  for (int n = n_base;;) {
    const double h = model.dt_s / n;
    const bool all = std::find(active.begin(), active.end(), 0) == active.end();
    worst_left.assign(fliers, 0.0);
    worst_contact.assign(fliers, 0.0);
    contact_stats.reset(fliers);
    for (int k = 0; k < n; ++k) {
      // 1-5. each flier on its own: inputs, spars, forces, integration, inextensibility
      for (std::size_t i = 0; i < fliers; ++i) {
        if (!active[i]) continue;
        advance_flier(model, state, model.fliers[i], state.fliers[i], scratch[i], ws.flier_work, in[i], hand_start[i],
                      k, n);
        worst_left[i] = std::max(worst_left[i], detail::fast_projection(model, model.fliers[i], state.fliers[i],
                                                                        scratch[i], h, ws.flier_work));
      }
      detail::stage_done(ws, Stage::Fliers);
      // 6. fliers touch: lines, tails and kites, with friction and wear; after the projection,
      // so that no line is left through another (the projection restores the lengths next
      // substep)
      if (model.contacts.enabled) touch(model, state, ws, h, all ? nullptr : &active);
      detail::stage_done(ws, Stage::Contacts);
      // 7. ground, then velocities and tensions
      // What lies on the ground is projected once more: the ground's friction holds nodes
      // that the line's other end drags (a cut line behind its falling kite).
      for (std::size_t i = 0; i < fliers; ++i) {
        if (!active[i]) continue;
        if (detail::ground_contact(model, model.fliers[i], state.fliers[i], scratch[i])) {
          detail::fast_projection(model, model.fliers[i], state.fliers[i], scratch[i], h, ws.flier_work);
        }
        detail::finish_substep(model.fliers[i], state.fliers[i], scratch[i], h);
        // What the contacts and the ground left stretched counts for the retry too (a cut line
        // dragged over the ground by its kite). A line the contacts did not move (all of them
        // without contacts) is as the last projection left it: the ground either moved nothing
        // or was projected again, and the finish attaches it again to a kite that did not move.
        strain_now[i] =
            model.contacts.enabled ? line_strain_now(state, scratch, contact_stats, i) : scratch[i].line_strain;
        worst_contact[i] = std::max(worst_contact[i], strain_now[i]);
      }
      detail::stage_done(ws, Stage::GroundAndFinish);
    }
    const bool retried = !island.empty();
    if (retried && detail::grow_retry(contact_stats, first, island, active)) {
      // It met a flier it had left out: all of them again, at the same substep.
      for (std::size_t i = 0; i < fliers; ++i) {
        if (active[i]) state.fliers[i] = start[i];
      }
      detail::restore_hooks(state.contacts, contacts_start, active);
      continue;
    }
    double excess = 0.0;
    bool tolerable = true, within_bound = true;
    excess_of.assign(fliers, 0.0);
    for (std::size_t i = 0; i < fliers; ++i) {
      if (!active[i]) continue;
      excess_of[i] = std::max(worst_left[i] / kRetryStrain, worst_contact[i] / kRetryContactStrain);
      excess = std::max(excess, excess_of[i]);
      tolerable = tolerable && worst_left[i] <= kTolerableStrain && worst_contact[i] <= kTolerableContactStrain;
      within_bound = within_bound && worst_left[i] <= kLineBoundStrain && worst_contact[i] <= kLineBoundStrain;
    }
    if (excess <= 1.0 || n >= kMaxSubsteps || (n > n_base && tolerable && excess > kRetryMinGain * last_excess) ||
        (n > n_base && within_bound && excess > best_excess)) {
      break;
    }
    if (!retried) {
      island = detail::islands(contact_stats, contacts_start, fliers);
      std::fill(active.begin(), active.end(), 0);
      for (std::size_t i = 0; i < fliers; ++i) {
        if (excess_of[i] > 1.0) detail::activate_island(island, island[i], active);
      }
      first = std::move(contact_stats);
    }
    last_excess = excess;
    best_excess = n == n_base ? excess : std::min(best_excess, excess);
    for (std::size_t i = 0; i < fliers; ++i) {
      if (active[i]) state.fliers[i] = start[i];
    }
    detail::restore_hooks(state.contacts, contacts_start, active);
    ++report.refined_ticks;
    n *= 2;
  }
  if (!island.empty()) contact_stats = detail::merge(std::move(first), std::move(contact_stats), active);
  for (std::size_t i = 0; i < fliers; ++i) {
    state.fliers[i].wear.swap(wear[i]);
    start[i].wear = {};
  }
  detail::apply_wear(model, state, contact_stats.wear, ws.contact_work);
  report.projection_iterations.resize(fliers);
  for (std::size_t i = 0; i < fliers; ++i) {
    report.projection_iterations[i] = scratch[i].projection_iterations;
    report.line_contacts += contact_stats.line_contacts[i];
    report.kite_contacts += contact_stats.kite_contacts[i];
    report.max_penetration_m = std::max(report.max_penetration_m, contact_stats.max_penetration_m[i]);
  }
  report.events = std::move(contact_stats.new_contacts);

  for (std::size_t i = 0; i < fliers; ++i) {
    FlierState& fs = state.fliers[i];
    if (!detail::flier_finite(fs)) {
      // Never hand on a corrupt state: the flier stays as it was at the start of the tick.
      WearRecord kept;
      kept.swap(fs.wear);
      fs = start[i];
      fs.wear.swap(kept);
      report.errors.push_back("flier " + std::to_string(i) + ": state is not finite at tick " +
                              std::to_string(state.tick) + "; kept the state of the tick before");
      strain_now[i] = max_strain(fs.line);
    }
    report.max_line_strain = std::max(report.max_line_strain, strain_now[i]);
  }
  // 8. worn lines break
  if (model.contacts.enabled) detail::cut_lines(model, state, report.events);
  // 9. rules: kites down, the clock, the score
  if (model.rules.enabled) detail::apply_rules(model, state, report.events);
  detail::stage_done(ws, Stage::CutsAndRules);
  ++state.tick;
  return report;
}

}  // namespace kenka
