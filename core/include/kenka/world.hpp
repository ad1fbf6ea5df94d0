// The simulated world: an immutable Model, a mutable State and per-tick Inputs, advanced by
// step(model, state, inputs). A snapshot, rollback or replay is one copy of State.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kenka/aero_table.hpp"
#include "kenka/chain.hpp"
#include "kenka/fight.hpp"
#include "kenka/kite_model.hpp"
#include "kenka/math.hpp"
#include "kenka/step_workspace.hpp"
#include "kenka/wind_grid.hpp"

namespace kenka {

struct Environment {
  double air_density_kg_m3 = 1.225;              // ISA sea level
  double air_kinematic_viscosity_m2_s = 1.5e-5;  // air at 20 C
  double gravity_m_s2 = 9.80665;                 // standard gravity
  double ground_friction = 0.6;                  // Coulomb coefficient, grass-like
};

// The wind: uniform, or where an arena is given the stable-fluids grid over it (wind_grid.hpp),
// which then moves the kite panels and every line and tail node.
struct WindModel {
  Vec3 velocity_m_s = Vec3::Zero();  // uniform wind, used when there is no grid
  bool has_grid = false;
  WindGridModel grid;
  WindInflow inflow;
  std::vector<WindChange> schedule;  // changes of the grid's inflow during the match
  int ticks_per_step = 12;           // the grid advances every this many ticks (10 Hz at 120 Hz ticks)
  WindSolverSettings solver;
  // Compute each wind step on a thread of its own during the ticks before it is due (the wind is
  // one-way coupled, so it is known then), on solver.threads - 1 threads (at least one), the
  // ticks keeping the last core. The same state to the bit as without: a step computed ahead is
  // used only if it started from exactly the wind now due to step (step/advance_wind.cpp).
  bool run_ahead = false;
  // The thread that computes ahead runs only when the cores have nothing else to do (Linux's
  // SCHED_IDLE): a server of many matches (kenka serve) keeps each tick's own work short and
  // even, and lets the wind fill the idle time. The result is the same either way.
  bool ahead_in_idle_time = false;
};

// The ground under the fliers: the plane z = 0, or an arena's terrain (hills) sampled at grid
// corners and interpolated bilinearly. Lines, tails and kites rest on it.
struct GroundModel {
  int nx = 0, ny = 0;  // cells; corners are (nx + 1) x (ny + 1)
  double cell_m = 1.0;
  std::vector<float> height_m;  // empty: flat
  double height_at(double x_m, double y_m) const;
};

struct FlierModel {
  KiteModel kite;
  ChainMaterial line;
  std::vector<ChainMaterial> tails;  // one per kite.tails entry
  double segment_m = 1.0;            // nominal line segment length: reeling splits and merges at it
  double min_line_m = 1.0;           // reeling in stops here
  double max_line_m = 1000.0;        // reeling out stops here
  double max_reel_m_s = 5.0;         // reel rate bound (input validation)
  double max_hand_speed_m_s = 12.0;  // a sprinting player; the hand never moves faster
  bool kite_held = false;            // the kite is held still (by a helper at launch, or a test rig)
  // For the fight: how much the line's coating abrades others (0 plain, 1 glass-coated manja)
  // and how hard its surface is (Archard's H: Vickers hardness of polyamides and polyesters,
  // 10-20 HV, about 0.1-0.2 GPa).
  double line_abrasiveness = 0.0;
  double line_hardness_pa = 1.5e8;
};

struct ProjectionSettings {
  double strain_tolerance = 1e-6;  // stop when every segment is this close to its length: looser
                                   // leaves a residual that the next substep turns into jitter
  // A tail's segments are short (a few cm) and light, and what is left at 1e-4 is micrometres: a
  // residual that the next substep turns into node speeds of about 1 mm/s (8 um / (1/120 s) on
  // the shipped tails' 8 cm segments), against their flapping at metres a second; at 1e-6 the
  // tails take twice the Newton steps (bench/RESULTS.md).
  double tail_strain_tolerance = 1e-4;
  int max_iterations = 12;
};

struct Model {
  Environment env;
  WindModel wind;
  GroundModel ground;
  AeroTable aero;
  std::vector<FlierModel> fliers;
  double dt_s = 1.0 / 120.0;  // one tick
  int substeps = 2;
  ProjectionSettings projection;
  double world_limit_m = 1.0e4;  // hand targets beyond this are rejected
  // The fight (fight.hpp); all off for a lone flier.
  ContactModel contacts;
  GroundModel2D ground_players;
  RulesModel rules;
};

struct KiteBodyState {
  Vec3 x = Vec3::Zero();  // centre of mass, world
  Vec3 v = Vec3::Zero();
  Quat q = Quat::Identity();         // body to world
  Vec3 w_body = Vec3::Zero();        // angular velocity, body frame
  double spar_load_n = 0.0;          // line tension that bends the spars (last substep)
  double span_ratio = 1.0;           // l'/l of the bowed spars: S = S_init l'/l (3.5)
  double angle_of_attack_deg = 0.0;  // of the whole kite, from the flow at its centre
};

struct FlierState {
  KiteBodyState kite;
  ChainState line;
  std::vector<ChainState> tails;
  Vec3 hand = Vec3::Zero();
  Vec3 hand_v = Vec3::Zero();
  double reel_material_m = 0.0;  // material coordinate at the hand: line paid out from the reel
  // After a cut the line (kite side) has a free first node, and the hand holds what is left
  // below the cut (`remnant`, node 0 at the hand, its last node free).
  bool line_cut = false;
  ChainState remnant;
  WearRecord wear;         // its spots sorted by bin
  int overload_ticks = 0;  // ticks in a row with some stretch loaded beyond what it can carry
};

struct State {
  std::uint64_t tick = 0;
  WindGridState wind;  // empty without a grid
  std::vector<FlierState> fliers;
  ContactState contacts;
  std::vector<PlayerState> players;  // with ground players: one per flier
  MatchProgress progress;
};

struct FlierInput {
  Vec3 hand_target = Vec3::Zero();  // where the hand should be at the end of this tick
  double reel_rate_m_s = 0.0;       // > 0 lets line out
};

// Per tick: world-frame hands (a lone flier, tests), or with ground players what each player's
// device and legs do (then `fliers` is ignored).
struct Inputs {
  std::vector<FlierInput> fliers;
  std::vector<PlayerInput> players;
};

// What one step noticed. An invalid input is ignored (the flier keeps its last hand
// position and reel rate 0); a non-finite state is an engine error, and that flier is left
// as it was at the start of the tick.
struct StepReport {
  int rejected_inputs = 0;
  int refined_ticks = 0;  // ticks run again with more substeps (see step.cpp)
  std::vector<std::string> errors;
  double max_line_strain = 0.0;
  std::vector<MatchEvent> events;          // this tick's
  int line_contacts = 0;                   // segment pairs in contact, summed over the tick's substeps
  int kite_contacts = 0;                   // kite-segment and kite-kite contacts, summed likewise
  double max_penetration_m = 0.0;          // deepest overlap of two lines left after the contacts
  bool wind_from_ahead = false;            // this tick's wind step was the one computed ahead (WindModel::run_ahead)
  std::vector<int> projection_iterations;  // per flier: its fast projections' iterations, every try of the tick
  bool ok() const { return errors.empty(); }
};

// One tick: every stage in the order of kenka::Stage (stage_profile.hpp), in the scratch and
// threads of `workspace` (step_workspace.hpp), which the owner of the match keeps from tick to
// tick.
StepReport step(const Model& model, State& state, const Inputs& inputs, StepWorkspace& workspace);
// The same in a workspace of its own, made for this one tick (its buffers and caches built afresh,
// no wind computed ahead): for a single tick; a loop holds a workspace.
StepReport step(const Model& model, State& state, const Inputs& inputs);

// FNV-1a over the state's fields as core/src/io/state_fields.hpp lists them, in a fixed order
// (a few left out: the segments' tensions, the kite's angle of attack, the wind's clock):
// bit-identical states, same hash.
std::uint64_t state_hash(const State& state);

// Derived quantities for reports and tests.
Vec3 bridle_world(const FlierModel& flier, const KiteBodyState& kite);
double hand_tension_n(const FlierState& flier);
double elevation_deg(const FlierState& flier);  // of the kite seen from the hand
// The bowed spars as they are bent now (for rendering): one per `bows` spar of the design,
// in the order of the design file, each loaded with its share of the line tension.
std::vector<BentSpar> bent_spars(const FlierModel& flier, const KiteBodyState& kite);

}  // namespace kenka
