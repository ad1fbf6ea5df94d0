#include "cli/wind_picture.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "cli/atomic_file.hpp"

namespace kenka::cli {

namespace {

constexpr int kMargin = 46, kBar = 70;

// A field of speeds (row 0 at the top) with solid cells, drawn with a colour scale.
struct Slice {
  int w = 0, h = 0;
  std::vector<double> speed;
  std::vector<char> solid;
  std::vector<Vec2> flow;  // in-picture direction of the flow (x right, y up), per cell
};

cv::Mat draw(const Slice& s, double vmax, const std::string& title, const std::string& x_label,
             const std::string& y_label, double cell_m) {
  const int px = std::max(2, std::min(16, 800 / std::max(s.w, 1)));
  const int W = s.w * px, H = s.h * px;
  cv::Mat grey(H, W, CV_8UC1);
  for (int r = 0; r < s.h; ++r) {
    for (int c = 0; c < s.w; ++c) {
      const double v = std::clamp(s.speed[r * s.w + c] / vmax, 0.0, 1.0);
      grey(cv::Rect(c * px, r * px, px, px)).setTo(static_cast<int>(std::lround(255.0 * v)));
    }
  }
  cv::Mat colour;
  cv::applyColorMap(grey, colour, cv::COLORMAP_VIRIDIS);
  for (int r = 0; r < s.h; ++r) {
    for (int c = 0; c < s.w; ++c) {
      if (s.solid[r * s.w + c]) colour(cv::Rect(c * px, r * px, px, px)).setTo(cv::Scalar(110, 110, 110));
    }
  }
  // Arrows every few cells show which way the wind goes.
  const int every = std::max(1, 24 / px);
  for (int r = every / 2; r < s.h; r += every) {
    for (int c = every / 2; c < s.w; c += every) {
      if (s.solid[r * s.w + c]) continue;
      const Vec2 d = s.flow[r * s.w + c];
      if (d.norm() < 1e-6) continue;
      const Vec2 u = d.normalized() * (0.45 * every * px);
      const cv::Point a(c * px + px / 2, r * px + px / 2);
      cv::arrowedLine(colour, a, a + cv::Point(static_cast<int>(u.x()), static_cast<int>(-u.y())),
                      cv::Scalar(255, 255, 255), 1, cv::LINE_AA, 0, 0.3);
    }
  }
  cv::Mat out(H + 2 * kMargin, W + kMargin + kBar + 20, CV_8UC3, cv::Scalar(255, 255, 255));
  colour.copyTo(out(cv::Rect(kMargin, kMargin, W, H)));
  const auto font = cv::FONT_HERSHEY_SIMPLEX;
  const cv::Scalar ink(20, 20, 20);
  cv::putText(out, title, cv::Point(kMargin, 18), font, 0.5, ink, 1, cv::LINE_AA);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s (%g m cells)", x_label.c_str(), cell_m);
  cv::putText(out, buf, cv::Point(kMargin, H + kMargin + 24), font, 0.45, ink, 1, cv::LINE_AA);
  cv::putText(out, y_label, cv::Point(2, kMargin - 6), font, 0.4, ink, 1, cv::LINE_AA);
  // Scale bar: speed from 0 (bottom) to vmax (top).
  const int bx = kMargin + W + 16, bw = 16;
  for (int y = 0; y < H; ++y) {
    cv::Mat one(1, 1, CV_8UC1, cv::Scalar(static_cast<int>(std::lround(255.0 * (H - 1 - y) / std::max(H - 1, 1)))));
    cv::Mat c1;
    cv::applyColorMap(one, c1, cv::COLORMAP_VIRIDIS);
    out(cv::Rect(bx, kMargin + y, bw, 1)).setTo(c1.at<cv::Vec3b>(0, 0));
  }
  for (int i = 0; i <= 4; ++i) {
    const int y = kMargin + H - 1 - i * (H - 1) / 4;
    std::snprintf(buf, sizeof buf, "%.1f", vmax * i / 4.0);
    cv::putText(out, buf, cv::Point(bx + bw + 4, y + 4), font, 0.4, ink, 1, cv::LINE_AA);
  }
  cv::putText(out, "m/s", cv::Point(bx, kMargin - 14), font, 0.4, ink, 1, cv::LINE_AA);
  return out;
}

void write_png(const std::string& path, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", image, bytes)) throw std::runtime_error(path + ": PNG encoding failed");
  write_file_atomically(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace

void write_wind_pictures(const std::string& prefix, const Arena& arena, const WindGridModel& g, const WindGridState& st,
                         const WindInflow& inflow) {
  const double dx = g.dx_m;
  const double vmax = std::max(1.0, 1.25 * log_law_speed(inflow, g.nz * dx));
  // Plan: 10 m above the ground, north (+y) up.
  Slice plan;
  plan.w = g.nx;
  plan.h = g.ny;
  for (int r = 0; r < g.ny; ++r) {
    const int j = g.ny - 1 - r;
    for (int i = 0; i < g.nx; ++i) {
      const Vec2 p((i + 0.5) * dx, (j + 0.5) * dx);
      const double z = arena.ground_height_m(p) + 10.0;
      const int k = std::min(g.nz - 1, static_cast<int>(z / dx));
      const Vec3 v = sample_wind(g, st, Vec3(p.x(), p.y(), z));
      plan.speed.push_back(v.norm());
      plan.solid.push_back(static_cast<char>(g.is_solid(i, j, k)));
      plan.flow.emplace_back(v.x(), v.y());
    }
  }
  write_png(prefix + "-plan.png", draw(plan, vmax, arena.name + ": wind speed 10 m above the ground",
                                       "x: downwind of the grid origin", "y (m)", dx));

  // Section: a vertical cut through the centre along the wind.
  const double a = inflow.direction_deg / kDegPerRad;
  const Vec2 dir(std::cos(a), std::sin(a));
  const Vec2 centre = 0.5 * Vec2(arena.size_m.x(), arena.size_m.y());
  const double half = 0.5 * std::abs(dir.x() * arena.size_m.x()) + 0.5 * std::abs(dir.y() * arena.size_m.y());
  Slice cut;
  cut.w = std::max(4, static_cast<int>(2 * half / dx));
  cut.h = g.nz;
  for (int r = 0; r < g.nz; ++r) {
    const int k = g.nz - 1 - r;
    for (int c = 0; c < cut.w; ++c) {
      const Vec2 p = centre + dir * (-half + (c + 0.5) * dx);
      const Vec3 q(p.x(), p.y(), (k + 0.5) * dx);
      const int i = static_cast<int>(std::floor(p.x() / dx)), j = static_cast<int>(std::floor(p.y() / dx));
      const Vec3 v = sample_wind(g, st, q);
      cut.speed.push_back(v.norm());
      cut.solid.push_back(static_cast<char>(g.is_solid(i, j, k)));
      cut.flow.emplace_back(v.x() * dir.x() + v.y() * dir.y(), v.z());
    }
  }
  write_png(prefix + "-section.png", draw(cut, vmax, arena.name + ": wind speed on a vertical cut along the wind",
                                          "along the wind", "height (m)", dx));
}

}  // namespace kenka::cli
