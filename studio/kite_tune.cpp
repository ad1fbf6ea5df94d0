#include "studio/kite_tune.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "kenka/scenario.hpp"

namespace kenka::studio {

namespace {

constexpr double kDegPerRad = 57.29577951308232;
// Beyond this bearing off the wind the kite flies at the edge of the window, not downwind of
// the hand: it drifts across the wind (as kite makers say of a bridle too far out).
constexpr double kDriftDeg = 30.0;
// An attitude rate above this over the last 2 s is a kite going round, not one wagging.
constexpr double kLoopRate_rad_s = 1.5;
// Under this as the flight ends the kite is falling, whatever it does on the way.
constexpr double kLowest_m = 2.0;

// The coarse grid: the bridle knot up the sail (the shipped designs' are at 0.62-0.72 of the
// height) and out from it (0.04-0.11), and the tails.
const double kCoarseY[] = {0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7, 0.75, 0.8, 0.85, 0.9};
const double kCoarseDepth[] = {0.02, 0.04, 0.07, 0.1, 0.14, 0.2, 0.28, 0.4};

struct Box {
  double lo_y, hi_y, lo_x, hi_x;
  double height() const { return hi_y - lo_y; }
};

Box box_of(const KiteDesign& d) {
  Box b{1e9, -1e9, 1e9, -1e9};
  for (const Vec2& p : d.outline) {
    b.lo_y = std::min(b.lo_y, p.y()), b.hi_y = std::max(b.hi_y, p.y());
    b.lo_x = std::min(b.lo_x, p.x()), b.hi_x = std::max(b.hi_x, p.x());
  }
  return b;
}

// The lowest point of the outline over x (its bottom edge there), for a tail's anchor.
double bottom_at(const KiteDesign& d, double x) {
  double lowest = 1e9;
  const std::size_t n = d.outline.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 &a = d.outline[i], &b = d.outline[(i + 1) % n];
    if ((a.x() - x) * (b.x() - x) > 0.0) continue;
    const double t = std::abs(b.x() - a.x()) < 1e-12 ? 0.0 : (x - a.x()) / (b.x() - a.x());
    lowest = std::min(lowest, a.y() + t * (b.y() - a.y()));
  }
  return lowest < 1e8 ? lowest : box_of(d).lo_y;
}

KiteDesign with(const KiteDesign& base, const Candidate& c) {
  KiteDesign d = base;
  const Box b = box_of(base);
  const double h = b.height();
  d.bridle = Vec2(base.bridle.x(), b.lo_y + c.bridle_y * h);
  d.bridle_depth_m = c.bridle_depth * h;
  if (c.tails != static_cast<int>(base.tails.size()) || c.tail_length > 0.0) {
    d.tails.clear();
    const double cx = base.bridle.x(), w = b.hi_x - b.lo_x;
    for (int k = 0; k < c.tails; ++k) {
      const double x = c.tails == 1 ? cx : cx + (k - 0.5 * (c.tails - 1)) * 0.5 * w / std::max(1, c.tails - 1);
      TailSpec t;
      t.anchor = Vec2(x, bottom_at(base, x));
      t.length_m = c.tail_length * h;
      t.segments = 10;
      t.width_m = 0.04;
      t.density_kg_m2 = 0.08;  // the shipped designs' ribbons
      d.tails.push_back(t);
    }
  }
  return d;
}

WindResult fly_once(const KiteDesign& d, const AeroTable& aero, double wind, const TuneOptions& opt) {
  FlyScenario sc;
  sc.design = d;
  sc.wind_m_s = wind;
  sc.seconds = opt.seconds;
  sc.line_m = opt.line_m;
  sc.segments = static_cast<int>(std::lround(opt.line_m));
  sc.seed = 1;  // a launch tilt, as `kenka fly` flies by default: a kite that flies only when
                // launched dead straight does not fly
  WindResult r;
  r.wind_m_s = wind;
  Flight f = make_flight(sc, aero);
  FlightSample last{};
  const FlightSummary s = run_flight(sc, f, [&](const FlightSample& smp) { last = smp; });
  r.elevation_deg = s.elevation_deg;
  r.height_m = s.height_m;
  r.tension_n = s.hand_tension_n;
  r.rate_rad_s = s.max_rate_last_2s;
  const Vec3 off = last.kite_x - last.hand;
  const double wind_dir = sc.wind_direction_deg / kDegPerRad;
  const double along = off.x() * std::cos(wind_dir) + off.y() * std::sin(wind_dir);
  const double across = -off.x() * std::sin(wind_dir) + off.y() * std::cos(wind_dir);
  r.azimuth_deg = std::atan2(across, along) * kDegPerRad;
  // Down, or under 2 m as the flight ends (on its way down: `kenka fly`'s 5 s have not run out).
  if (s.down || !s.errors.empty() || s.height_m < kLowest_m) {
    r.verdict = FlightVerdict::Falls;
  } else if (std::abs(r.azimuth_deg) > kDriftDeg) {
    r.verdict = FlightVerdict::Drifts;
  } else if (r.rate_rad_s > kLoopRate_rad_s) {
    r.verdict = FlightVerdict::Loops;
  } else if (!s.settled) {
    r.verdict = FlightVerdict::Wags;
  } else {
    r.verdict = FlightVerdict::Settles;
  }
  return r;
}

// Settling everywhere comes first, then flying high, up to 65 deg: a kite nearer the zenith
// than that is at the edge of its window, where a lull lets it overfly (the shipped designs
// settle at 45-60 deg); a kite up but wagging beats one across the wind, and that one beats one
// going round or down.
double score_of(const WindResult& w) {
  switch (w.verdict) {
    case FlightVerdict::Settles:
      return 100.0 + std::min(w.elevation_deg, 65.0);
    case FlightVerdict::Wags:
      return 40.0 + 0.5 * w.elevation_deg - 10.0 * std::min(w.rate_rad_s, kLoopRate_rad_s);
    case FlightVerdict::Drifts:
      return 15.0 + 0.2 * std::max(0.0, w.elevation_deg);
    case FlightVerdict::Loops:
      return 10.0;
    case FlightVerdict::Falls:
      return std::min(5.0, std::max(0.0, w.height_m));
  }
  return 0.0;
}

struct Runner {
  const KiteDesign& base;
  const AeroTable& aero;
  const TuneOptions& opt;
  std::vector<double> winds;
  const TuneProgress& progress;
  std::atomic<int> flights{0};
  int planned = 0;
  std::mutex report;
  int done = 1;  // progress: the flight being reported, counted under `report`

  // Flies each candidate at the middle wind first; one that falls there is not flown at the
  // others (counted as falling: it is no contender), so a grid of hopeless knots costs a flight
  // each.
  void fly(std::vector<Candidate>& cs) {
    planned += static_cast<int>(cs.size() * winds.size());
    std::atomic<std::size_t> next{0};
    const unsigned n = std::max(1u, std::min<unsigned>(opt.threads, static_cast<unsigned>(cs.size())));
    auto work = [&] {
      for (std::size_t i = next++; i < cs.size(); i = next++) {
        Candidate& c = cs[i];
        const KiteDesign d = with(base, c);
        c.winds.assign(winds.size(), WindResult{});
        const std::size_t mid = winds.size() / 2;
        std::vector<std::size_t> order{mid};
        for (std::size_t k = 0; k < winds.size(); ++k)
          if (k != mid) order.push_back(k);
        bool fell = false;
        for (std::size_t k : order) {
          if (fell) {
            c.winds[k].wind_m_s = winds[k];
            c.winds[k].verdict = FlightVerdict::Falls;
          } else {
            c.winds[k] = fly_once(d, aero, winds[k], opt);
            ++flights;
            fell = c.winds[k].verdict == FlightVerdict::Falls;
          }
          if (progress) {
            std::lock_guard<std::mutex> lock(report);
            progress(done++, planned);
          }
        }
        c.score = 0.0;
        c.settles = 0;
        for (const WindResult& w : c.winds) {
          c.score += score_of(w);
          c.settles += w.verdict == FlightVerdict::Settles;
        }
      }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < n; ++t) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
  }
};

// The best of the candidates: the highest score, the earliest of equals (the order the grid
// lists them in, whatever the threads did).
const Candidate& best_of(const std::vector<Candidate>& cs) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < cs.size(); ++i)
    if (cs[i].score > cs[best].score) best = i;
  return cs[best];
}

}  // namespace

const char* verdict_name(FlightVerdict v) {
  switch (v) {
    case FlightVerdict::Settles:
      return "settles";
    case FlightVerdict::Wags:
      return "wags";
    case FlightVerdict::Loops:
      return "loops";
    case FlightVerdict::Drifts:
      return "drifts across the wind";
    case FlightVerdict::Falls:
      return "falls";
  }
  return "?";
}

TuneResult tune_kite(const KiteDesign& design, const AeroTable& aero, const TuneOptions& options,
                     const TuneProgress& progress) {
  TuneOptions opt = options;
  if (!(opt.wind_lo_m_s >= 1.0 && opt.wind_hi_m_s <= 30.0 && opt.wind_lo_m_s <= opt.wind_hi_m_s))
    throw std::invalid_argument("the wind range must lie within 1..30 m/s, low to high");
  if (opt.winds < 1 || opt.winds > 9) throw std::invalid_argument("1 to 9 winds");
  if (!(opt.seconds >= 5.0 && opt.seconds <= 120.0)) throw std::invalid_argument("flights of 5 to 120 s");
  if (opt.threads == 0) opt.threads = std::max(1u, std::thread::hardware_concurrency());
  if (opt.wind_lo_m_s == opt.wind_hi_m_s) opt.winds = 1;
  Runner run{design, aero, opt, {}, progress, {}, 0, {}, 1};
  for (int k = 0; k < opt.winds; ++k)
    run.winds.push_back(opt.winds == 1 ? 0.5 * (opt.wind_lo_m_s + opt.wind_hi_m_s)
                                       : opt.wind_lo_m_s + (opt.wind_hi_m_s - opt.wind_lo_m_s) * k / (opt.winds - 1));
  const Box b = box_of(design);
  const double h = b.height();
  // The design as it came, for the comparison.
  Candidate original;
  original.bridle_y = (design.bridle.y() - b.lo_y) / h;
  original.bridle_depth = design.bridle_depth_m / h;
  original.tails = static_cast<int>(design.tails.size());
  // 1. The coarse grid: each knot with the design's own tails and, where tails are tuned,
  // with none, one and two as long as the kite is tall.
  struct TailChoice {
    int count;
    double length;
  };
  std::vector<TailChoice> tails{{original.tails, 0.0}};
  if (opt.tune_tails) {
    // Ribbons as long as the kite is tall and twice that (the shipped designs' are 0.7-2 times).
    for (int n = 0; n <= 2; ++n) {
      if (n == 0) {
        if (original.tails != 0) tails.push_back({0, 0.0});
        continue;
      }
      for (double length : {1.0, 2.0}) tails.push_back({n, length});
    }
  }
  std::vector<Candidate> coarse{original};
  for (const TailChoice& t : tails)
    for (double y : kCoarseY)
      for (double depth : kCoarseDepth) {
        Candidate c;
        c.bridle_y = y, c.bridle_depth = depth, c.tails = t.count, c.tail_length = t.length;
        coarse.push_back(c);
      }
  run.fly(coarse);
  const Candidate first = best_of(coarse);
  // 2. The refinement: half a step each way about the best knot, and its tails longer and
  // shorter.
  std::vector<Candidate> fine{first};
  for (double dy : {-0.025, 0.0, 0.025})
    for (double f : {0.8, 1.0, 1.25}) {
      if (dy == 0.0 && f == 1.0) continue;
      Candidate c = first;
      c.bridle_y = std::clamp(first.bridle_y + dy, 0.05, 0.95);
      c.bridle_depth = std::clamp(first.bridle_depth * f, 0.005, 0.5);
      c.winds.clear();
      fine.push_back(c);
    }
  if (first.tails > 0) {
    for (double f : {0.6, 1.5}) {
      Candidate c = first;
      c.tail_length = (first.tail_length > 0.0 ? first.tail_length : design.tails[0].length_m / h) * f;
      c.winds.clear();
      fine.push_back(c);
    }
  }
  std::vector<Candidate> refined(fine.begin() + 1, fine.end());
  run.fly(refined);
  refined.insert(refined.begin(), first);
  TuneResult out;
  out.best = best_of(refined);
  out.original = coarse[0];
  out.design = with(design, out.best);
  out.flights = run.flights;
  out.seconds_simulated = run.flights * opt.seconds;
  out.flies = out.best.settles > 0;
  return out;
}

std::string tuned_text(const std::string& original_text, const KiteDesign& design, const Candidate& c,
                       const std::string& name) {
  char line[256];
  std::string records;
  std::snprintf(line, sizeof line, "bridle %.4f %.4f %.4f\n", design.bridle.x(), design.bridle.y(),
                design.bridle_depth_m);
  records += line;
  for (const TailSpec& t : design.tails) {
    std::snprintf(line, sizeof line, "tail %.4f %.4f %.4f %d %.4f %.4f\n", t.anchor.x(), t.anchor.y(), t.length_m,
                  t.segments, t.width_m, t.density_kg_m2);
    records += line;
  }
  std::snprintf(line, sizeof line,
                "# tuned by `kenka kite tune`: the bridle knot at %.2f of the height, %.3f of it out; %d tail%s\n",
                c.bridle_y, c.bridle_depth, c.tails, c.tails == 1 ? "" : "s");
  std::string out, text_line;
  std::istringstream in(original_text);
  bool placed = false;
  while (std::getline(in, text_line)) {
    std::istringstream words(text_line);
    std::string key;
    words >> key;
    if (key == "name" && !name.empty()) {
      out += "name " + name + "\n";
      continue;
    }
    if (key == "bridle" || key == "tail") {
      if (!placed) out += std::string(line) + records;
      placed = true;
      continue;
    }
    out += text_line + "\n";
  }
  if (!placed) out += std::string(line) + records;
  return out;
}

}  // namespace kenka::studio
