// step(): the table of contents of one tick, its stages in the order of kenka::Stage
// (stage_profile.hpp). Each stage lives in the file named after it (stages.hpp); the retry
// controller in retry.cpp.
#include <algorithm>
#include <cstdint>

#include "kenka/stage_profile.hpp"
#include "kenka/step_workspace.hpp"
#include "kenka/world.hpp"
#include "step/retry.hpp"
#include "step/retry_islands.hpp"
#include "step/stages.hpp"
#include "step/step_scratch.hpp"

namespace kenka {

namespace {

// Stage::Fliers for one flier and substep, up to its projection: its hand and reel, spars, forces,
// integration, the line's tension predicted.
void advance_flier(const Model& model, const State& state, const FlierModel& fm, FlierState& fs,
                   detail::FlierScratch& sc, detail::FlierWork& work, const FlierInput& in, const Vec3& hand_start,
                   int k, int n) {
  const double h = model.dt_s / n;
  // hand and reel
  detail::move_hand(fm, fs, hand_start, in.hand_target, k, n, model.dt_s);
  detail::reel_line(fm, fs, in.reel_rate_m_s, h);
  // spars bend under the line's pull
  detail::bend_spars(fm, fs.kite);
  // forces: aerodynamics on the kite, springs, gravity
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
  // integrate: kite, then the free nodes (drag implicit); the chains read the wind at the tick's
  // first substep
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
  // the line's tension of the last substep, implicitly: the projection starts from it
  detail::predict_line_tension(fm, fs, sc, h, work);
}

// A flier's line strain after the contacts: as its last projection left it unless a contact
// moved some of it this substep; only then measured again by max_strain, a pass over the line
// that had been made twice a substep for every flier.
double line_strain_now(const State& state, const std::vector<detail::FlierScratch>& scratch,
                       const detail::ContactStats& stats, std::size_t i) {
  return stats.moved[i] ? max_strain(state.fliers[i].line) : scratch[i].line_strain;
}

// Stage::Contacts: the fliers touch. Contacts that leave a line stretched (lines pressed into
// each other, a fast line stopped by another) get up to kContactRounds more rounds of the
// projection and the contacts, each begun by one step of the touching lines' lengths and their
// contacts together (joint_projection.cpp): taken in turn alone, the two kinds of constraint
// undo each other where lines hang hooked round each other, and most ticks of a tangle were run
// again with finer substeps (bench/RESULTS.md, session 18). The rounds are for the stretched
// fliers' islands alone: the others' contacts are done.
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
  for (int round = 0; round < detail::kContactRounds; ++round) {
    double strain = 0.0;
    for (std::size_t i = 0; i < fliers; ++i) {
      if (rounds[i]) {
        strain_of[i] = line_strain_now(state, scratch, stats, i);
        strain = std::max(strain, strain_of[i]);
      }
    }
    if (strain <= detail::kRetryContactStrain) return;
    if (round == 0) {
      const std::vector<int> island = detail::islands(stats, state.contacts, fliers);
      std::vector<std::uint8_t> stretched_island(fliers, 0);
      for (std::size_t i = 0; i < fliers; ++i) {
        if (active[i] && strain_of[i] > detail::kRetryContactStrain) stretched_island[island[i]] = 1;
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

// Stage::Players: the tick's hand goals from the inputs, validated; with ground players, their
// bodies walk (Box2D) and carry the hands. Sizes the fliers' scratch for the tick.
void take_inputs(const Model& model, State& state, const Inputs& inputs, detail::StepScratch& ws, StepReport& report) {
  const std::size_t fliers = state.fliers.size();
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
  ws.fliers.resize(fliers);
  for (std::size_t i = 0; i < fliers; ++i) {
    ws.fliers[i].chains.resize(2 + state.fliers[i].tails.size());
    ws.fliers[i].projection_iterations = 0;
  }
}

// The fliers as the tick starts, for a try run again (the retry, retry.hpp). The wear records
// can be long and change only once the tick is done: they are set aside for the tick instead of
// copied.
void keep_start(State& state, detail::StepScratch& ws) {
  const std::size_t fliers = state.fliers.size();
  ws.wear.resize(fliers);
  for (std::size_t i = 0; i < fliers; ++i) {
    ws.wear[i] = WearRecord{};
    ws.wear[i].swap(state.fliers[i].wear);
  }
  ws.start = state.fliers;
  ws.contacts_start = state.contacts;
  ws.hand_start.resize(fliers);
  for (std::size_t i = 0; i < fliers; ++i) ws.hand_start[i] = state.fliers[i].hand;
  ws.active.assign(fliers, 1);
  ws.strain_now.assign(fliers, 0.0);
}

// The fliers a try is for put back as the tick started.
void back_to_start(State& state, detail::StepScratch& ws) {
  for (std::size_t i = 0; i < state.fliers.size(); ++i) {
    if (ws.active[i]) state.fliers[i] = ws.start[i];
  }
  detail::restore_hooks(state.contacts, ws.contacts_start, ws.active);
}

// One try of the tick at n substeps, for the fliers in ws.active: Stage::Fliers, Stage::Contacts
// and Stage::GroundAndFinish each substep. Leaves each flier's largest strains in worst_left (the
// projection's) and worst_contact (after the contacts and the ground).
void try_tick(const Model& model, State& state, detail::StepScratch& ws, int n) {
  const std::size_t fliers = state.fliers.size();
  std::vector<detail::FlierScratch>& scratch = ws.fliers;
  const std::vector<std::uint8_t>& active = ws.active;
  const double h = model.dt_s / n;
  const bool all = std::find(active.begin(), active.end(), 0) == active.end();
  ws.worst_left.assign(fliers, 0.0);
  ws.worst_contact.assign(fliers, 0.0);
  ws.contact_stats.reset(fliers);
  for (int k = 0; k < n; ++k) {
    // Each flier on its own: hand and reel, spars, forces, integration, inextensibility.
    for (std::size_t i = 0; i < fliers; ++i) {
      if (!active[i]) continue;
      advance_flier(model, state, model.fliers[i], state.fliers[i], scratch[i], ws.flier_work, ws.in[i],
                    ws.hand_start[i], k, n);
      ws.worst_left[i] = std::max(ws.worst_left[i], detail::fast_projection(model, model.fliers[i], state.fliers[i],
                                                                            scratch[i], h, ws.flier_work));
    }
    detail::stage_done(ws, Stage::Fliers);
    // The fliers touch: lines, tails and kites, with friction and wear; after the projection, so
    // that no line is left through another (the projection restores the lengths next substep).
    if (model.contacts.enabled) touch(model, state, ws, h, all ? nullptr : &active);
    detail::stage_done(ws, Stage::Contacts);
    // The ground, then velocities and tensions. What lies on the ground is projected once more:
    // the ground's friction holds nodes that the line's other end drags (a cut line behind its
    // falling kite).
    for (std::size_t i = 0; i < fliers; ++i) {
      if (!active[i]) continue;
      if (detail::ground_contact(model, model.fliers[i], state.fliers[i], scratch[i])) {
        detail::fast_projection(model, model.fliers[i], state.fliers[i], scratch[i], h, ws.flier_work);
      }
      detail::finish_substep(model.fliers[i], state.fliers[i], scratch[i], h);
      // What the contacts and the ground left stretched counts for the retry too (a cut line
      // dragged over the ground by its kite). A line the contacts did not move (all of them
      // without contacts) is as the last projection left it: the ground either moved nothing or
      // was projected again, and the finish attaches it again to a kite that did not move.
      ws.strain_now[i] =
          model.contacts.enabled ? line_strain_now(state, scratch, ws.contact_stats, i) : scratch[i].line_strain;
      ws.worst_contact[i] = std::max(ws.worst_contact[i], ws.strain_now[i]);
    }
    detail::stage_done(ws, Stage::GroundAndFinish);
  }
}

// Once the tick's tries are done: the wear records back and the tick's wear laid on them, the
// report's counts, and any flier whose state is not finite, or that left the world, put back as
// the tick started (never hand on a corrupt state).
void finish_tick(const Model& model, State& state, detail::StepScratch& ws, StepReport& report) {
  const std::size_t fliers = state.fliers.size();
  for (std::size_t i = 0; i < fliers; ++i) {
    state.fliers[i].wear.swap(ws.wear[i]);
    ws.start[i].wear = {};
  }
  const detail::ContactStats& stats = ws.contact_stats;
  detail::apply_wear(model, state, stats.wear, ws.contact_work);
  report.projection_iterations.resize(fliers);
  for (std::size_t i = 0; i < fliers; ++i) {
    report.projection_iterations[i] = ws.fliers[i].projection_iterations;
    report.line_contacts += stats.line_contacts[i];
    report.kite_contacts += stats.kite_contacts[i];
    report.max_penetration_m = std::max(report.max_penetration_m, stats.max_penetration_m[i]);
  }
  report.events = std::move(ws.contact_stats.new_contacts);
  for (std::size_t i = 0; i < fliers; ++i) {
    FlierState& fs = state.fliers[i];
    if (!detail::flier_finite(fs) || !detail::flier_in_world(fs, model.world_limit_m)) {
      WearRecord kept;
      kept.swap(fs.wear);
      fs = ws.start[i];
      fs.wear.swap(kept);
      report.errors.push_back("flier " + std::to_string(i) + ": state is not finite or left the world at tick " +
                              std::to_string(state.tick) + "; kept the state of the tick before");
      ws.strain_now[i] = max_strain(fs.line);
    }
    report.max_line_strain = std::max(report.max_line_strain, ws.strain_now[i]);
  }
}

}  // namespace

StepReport step(const Model& model, State& state, const Inputs& inputs) {
  StepWorkspace workspace;
  workspace.scratch().one_tick = true;
  return step(model, state, inputs, workspace);
}

// The stages in the order of kenka::Stage (stage_profile.hpp).
StepReport step(const Model& model, State& state, const Inputs& inputs, StepWorkspace& workspace) {
  StepReport report;
  detail::StepScratch& ws = workspace.scratch();
  detail::stage_start(ws);
  detail::advance_wind(model, state, ws, report.wind_from_ahead);
  detail::stage_done(ws, Stage::Wind);
  take_inputs(model, state, inputs, ws, report);
  detail::stage_done(ws, Stage::Players);
  keep_start(state, ws);
  detail::RetryController retry(model, state.fliers.size());
  for (;;) {
    try_tick(model, state, ws, retry.substeps());  // Stage::Fliers, Contacts, GroundAndFinish
    const detail::RetryDecision next = retry.decide(ws);
    if (next == detail::RetryDecision::Accept) break;
    back_to_start(state, ws);
    if (next == detail::RetryDecision::Refine) ++report.refined_ticks;
  }
  retry.merge_stats(ws);
  finish_tick(model, state, ws, report);
  if (model.contacts.enabled) detail::cut_lines(model, state, report.events);
  if (model.rules.enabled) detail::apply_rules(model, state, report.events);
  detail::stage_done(ws, Stage::CutsAndRules);
  ++state.tick;
  return report;
}

}  // namespace kenka
