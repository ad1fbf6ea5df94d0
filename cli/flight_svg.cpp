#include "cli/flight_svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>

#include "kenka/world.hpp"

namespace kenka::cli {

namespace {

struct Frame {            // maps a data rectangle onto a pixel rectangle, y up
  double x0, x1, y0, y1;  // data
  double px, py, pw, ph;  // pixels
  double sx(double x) const { return px + (x - x0) / (x1 - x0) * pw; }
  double sy(double y) const { return py + ph - (y - y0) / (y1 - y0) * ph; }
};

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else
      o += c;
  }
  return o;
}

void polyline(std::ostringstream& o, const Frame& f, const std::vector<Vec2>& pts, const char* colour, double width) {
  o << "<polyline fill='none' stroke='" << colour << "' stroke-width='" << width << "' points='";
  for (const auto& p : pts) o << num(f.sx(p.x())) << ',' << num(f.sy(p.y())) << ' ';
  o << "'/>\n";
}

void axes(std::ostringstream& o, const Frame& f, const std::string& xlabel, const std::string& ylabel, int ticks = 5) {
  o << "<rect x='" << num(f.px) << "' y='" << num(f.py) << "' width='" << num(f.pw) << "' height='" << num(f.ph)
    << "' fill='none' stroke='#888'/>\n";
  for (int i = 0; i <= ticks; ++i) {
    const double xv = f.x0 + (f.x1 - f.x0) * i / ticks, yv = f.y0 + (f.y1 - f.y0) * i / ticks;
    o << "<text x='" << num(f.sx(xv)) << "' y='" << num(f.py + f.ph + 14) << "' font-size='11' text-anchor='middle'>"
      << num(xv) << "</text>\n";
    o << "<text x='" << num(f.px - 4) << "' y='" << num(f.sy(yv) + 4) << "' font-size='11' text-anchor='end'>"
      << num(yv) << "</text>\n";
  }
  o << "<text x='" << num(f.px + f.pw / 2) << "' y='" << num(f.py + f.ph + 30)
    << "' font-size='12' text-anchor='middle'>" << xlabel << "</text>\n";
  o << "<text x='" << num(f.px) << "' y='" << num(f.py - 6) << "' font-size='12'>" << ylabel << "</text>\n";
}

// What is drawn between begin_clip and end_clip stays inside the frame.
void begin_clip(std::ostringstream& o, const Frame& f) {
  static int next = 0;
  const int id = next++;
  o << "<clipPath id='c" << id << "'><rect x='" << num(f.px) << "' y='" << num(f.py) << "' width='" << num(f.pw)
    << "' height='" << num(f.ph) << "'/></clipPath>\n<g clip-path='url(#c" << id << ")'>\n";
}
void end_clip(std::ostringstream& o) {
  o << "</g>\n";
}

// Rounds a span up to a tidy axis end.
double tidy(double v) {
  if (v <= 0.0) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * p >= v) return m * p;
  }
  return 10.0 * p;
}

}  // namespace

std::string flight_svg(const std::string& title, const std::vector<FlightSample>& samples, const Flight& flight) {
  const FlierModel& fm = flight.model.fliers[0];
  const FlierState& s = flight.state.fliers[0];
  std::ostringstream o;
  const int width = 960, height = 720;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height
    << "' font-family='sans-serif'>\n<rect width='100%' height='100%' fill='white'/>\n";
  o << "<text x='20' y='24' font-size='16'>" << escape(title) << "</text>\n";

  // Extent of everything drawn in the views.
  double reach = 1.0, top = 1.0, side = 1.0;
  auto grow = [&](const Vec3& p) {
    reach = std::max(reach, std::abs(p.x() - s.hand.x()));
    top = std::max(top, p.z());
    side = std::max(side, std::abs(p.y()));
  };
  for (const auto& p : s.line.x) grow(p);
  for (const auto& t : s.tails)
    for (const auto& p : t.x) grow(p);
  for (const auto& smp : samples) grow(smp.kite_x);
  const double span = tidy(std::max(reach, top) * 1.05);

  auto side_view = [](const Vec3& p) { return Vec2(p.x(), p.z()); };
  auto top_view = [](const Vec3& p) { return Vec2(p.x(), p.y()); };
  auto draw_world = [&](const Frame& f, const std::function<Vec2(const Vec3&)>& view) {
    std::vector<Vec2> path;
    const std::size_t stride = std::max<std::size_t>(1, samples.size() / 600);
    for (std::size_t i = 0; i < samples.size(); i += stride) path.push_back(view(samples[i].kite_x));
    polyline(o, f, path, "#9ab", 1.0);  // the kite's path
    std::vector<Vec2> line;
    for (const auto& p : s.line.x) line.push_back(view(p));
    polyline(o, f, line, "#222", 1.2);
    for (const auto& t : s.tails) {
      std::vector<Vec2> tail;
      for (const auto& p : t.x) tail.push_back(view(p));
      polyline(o, f, tail, "#c33", 1.5);
    }
    std::vector<Vec2> sail;
    for (const auto& v : fm.kite.outline_body) sail.push_back(view(s.kite.x + s.kite.q * v));
    sail.push_back(sail.front());
    polyline(o, f, sail, "#d80", 2.5);
    const Vec2 hand = view(s.hand);
    o << "<circle cx='" << num(f.sx(hand.x())) << "' cy='" << num(f.sy(hand.y())) << "' r='4' fill='#26a'/>\n";
  };

  // Axes start at a tick below the hand so that the labels are round numbers.
  const double step = span / 5.0;
  const double x_lo = std::floor((s.hand.x() - 0.02 * span) / step) * step;
  const Frame side_f{x_lo, x_lo + span, 0.0, span, 70, 50, 400, 400};
  axes(o, side_f, "downwind x (m)", "side view: height z (m)");
  o << "<line x1='" << num(side_f.px) << "' y1='" << num(side_f.sy(0)) << "' x2='" << num(side_f.px + side_f.pw)
    << "' y2='" << num(side_f.sy(0)) << "' stroke='#6a4' stroke-width='2'/>\n";
  begin_clip(o, side_f);
  draw_world(side_f, side_view);
  end_clip(o);

  const double w = tidy(std::max(side * 1.2, 0.25 * span));
  const Frame top_f{x_lo, x_lo + span, -w, w, 540, 50, 400, 200};
  axes(o, top_f, "downwind x (m)", "top view: crosswind y (m)", 4);
  begin_clip(o, top_f);
  draw_world(top_f, top_view);
  end_clip(o);

  // Time series.
  if (!samples.empty()) {
    const double t_end = samples.back().t_s;
    double t_max = 1.0;
    for (const auto& smp : samples) t_max = std::max(t_max, smp.hand_tension_n);
    auto series = [&](const Frame& f, double FlightSample::*field, const char* colour) {
      std::vector<Vec2> pts;
      const std::size_t stride = std::max<std::size_t>(1, samples.size() / 800);
      for (std::size_t i = 0; i < samples.size(); i += stride) pts.emplace_back(samples[i].t_s, samples[i].*field);
      polyline(o, f, pts, colour, 1.2);
    };
    const Frame e_f{0.0, t_end, -10.0, 90.0, 540, 320, 400, 120};
    axes(o, e_f, "", "elevation seen from the hand (deg)");
    series(e_f, &FlightSample::elevation_deg, "#26a");
    const Frame t_f{0.0, t_end, 0.0, tidy(t_max * 1.1), 540, 500, 400, 120};
    axes(o, t_f, "time (s)", "tension at the hand (N)");
    series(t_f, &FlightSample::hand_tension_n, "#a26");
  }
  // Close-up of the kite from the side, to scale, with its bowed spars seen from above.
  {
    const double half = 0.5 * tidy(2.2 * std::max(fm.kite.span_m, fm.kite.height_m));
    const Frame k{s.kite.x.x() - half,
                  s.kite.x.x() + half,
                  s.kite.x.z() - 0.6 * half,
                  s.kite.x.z() + 0.6 * half,
                  70,
                  560,
                  200,
                  120};
    axes(o, k, "x (m)", "the kite, side view", 2);
    begin_clip(o, k);
    draw_world(k, side_view);
    end_clip(o);
    const auto bent = bent_spars(fm, s.kite);
    if (!bent.empty()) {
      const Frame b{
          -0.6 * fm.kite.span_m, 0.6 * fm.kite.span_m, -0.1 * fm.kite.span_m, 0.3 * fm.kite.span_m, 300, 560, 170, 120};
      axes(o, b, "", "bowed spar, from above (m)", 2);
      for (const auto& spar : bent) {
        std::vector<Vec2> shape;
        for (int i = BentSpar::kSamples - 1; i >= 0; --i)
          shape.emplace_back(-spar.half_shape[i].x(), spar.half_shape[i].y());
        for (int i = 1; i < BentSpar::kSamples; ++i) shape.emplace_back(spar.half_shape[i].x(), spar.half_shape[i].y());
        polyline(o, b, shape, "#a60", 2.0);
      }
      char caption[96];
      std::snprintf(caption, sizeof caption, "bow %.1f cm, span %.1f %%", 100.0 * bent[0].mid_deflection_m,
                    100.0 * s.kite.span_ratio);
      o << "<text x='300' y='714' font-size='11'>" << caption << "</text>\n";
    }
  }
  o << "<text x='70' y='520' font-size='12' fill='#555'>orange: sail, black: line, red: tails, grey: the kite's "
       "path, blue dot: the hand</text>\n";
  o << "</svg>\n";
  return o.str();
}

}  // namespace kenka::cli
