// Tuning a design by simulation (issue #35, `kenka kite tune`): where the bridle knot (its
// height up the sail and its distance out) and the tails (how many, how long) make the kite fly,
// found by short flights of the core over a coarse grid and then a finer one about the best,
// in parallel; and the flight envelope of the best: the winds where it settles, its elevation
// and line tension there, and why it fails elsewhere.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "kenka/aero_table.hpp"
#include "kenka/kite_design.hpp"

namespace kenka::studio {

struct TuneOptions {
  double wind_lo_m_s = 4.0, wind_hi_m_s = 10.0;
  int winds = 5;          // wind speeds flown, evenly over the range (ends included)
  double seconds = 30.0;  // each flight; judged over its last seconds as `kenka fly` does
  double line_m = 30.0;
  unsigned threads = 0;    // 0: the machine's
  bool tune_tails = true;  // also try 0, 1 and 2 tails and their length
};

// How one flight ended.
enum class FlightVerdict { Settles, Wags, Loops, Drifts, Falls };
const char* verdict_name(FlightVerdict v);  // "settles", "wags", "loops", "drifts across the wind", "falls"

struct WindResult {
  double wind_m_s = 0.0;
  FlightVerdict verdict = FlightVerdict::Falls;
  double elevation_deg = 0.0, height_m = 0.0, tension_n = 0.0;
  double rate_rad_s = 0.0;   // largest attitude rate over the last 2 s
  double azimuth_deg = 0.0;  // the kite's bearing from the hand off the wind's direction
};

struct Candidate {
  double bridle_y = 0.0;      // fraction of the sail's height, from its bottom
  double bridle_depth = 0.0;  // fraction of the height, out from the sail
  int tails = 0;
  double tail_length = 0.0;  // fraction of the height (0 with no tails)
  std::vector<WindResult> winds;
  double score = 0.0;  // higher is better (settled everywhere, high)
  int settles = 0;     // how many of the winds it settles in
};

struct TuneResult {
  KiteDesign design;  // the best design found
  Candidate best;
  Candidate original;  // the design as it came, flown the same way
  int flights = 0;
  double seconds_simulated = 0.0;
  bool flies = false;  // the best settles in at least one wind of the range
};

// Progress: flights done of flights planned.
using TuneProgress = std::function<void(int done, int planned)>;

// Throws std::invalid_argument for a range or option out of bounds.
TuneResult tune_kite(const KiteDesign& design, const AeroTable& aero, const TuneOptions& options,
                     const TuneProgress& progress = {});

// The design's text with the candidate's bridle and tails in place of its own, and `name` in
// place of its name where given; every other record as it was (comments kept; a comment says
// what the tune changed).
std::string tuned_text(const std::string& original_text, const KiteDesign& design, const Candidate& c,
                       const std::string& name = "");

}  // namespace kenka::studio
