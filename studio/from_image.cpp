#include "studio/from_image.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "kenka/asset_error.hpp"
#include "studio/picture_header.hpp"
#include "studio/spar_rule.hpp"

namespace kenka::studio {

namespace {

constexpr std::uintmax_t kMaxPictureBytes = 256ull << 20;
// A pixel belongs to the drawing when some channel differs from the border's colour by more
// than this (of 255): above JPEG's noise on a plain ground, below any paint meant to be seen.
constexpr int kMinContrast = 24;
// A sail with a see-through part bigger than this share of its area has a hole through it;
// smaller gaps (a speck of background in the paint) are filled.
constexpr double kHoleShare = 0.002;
// IoU of the sail and its mirror image above which the kite counts as symmetric: a hand-drawn
// yakko comes out near 0.95, a star or a square at 0.99.
constexpr double kSymmetric = 0.92;
// The cross spar: the widest chord, among the chords within 2 % of it the one nearest 0.8 of
// the height (where the shipped rectangle, rokkaku and diamond have theirs: 0.83, 0.80, 0.70).
constexpr double kCrossHeight = 0.8;
constexpr double kBridleHeight = 0.65;  // the shipped designs: 0.62-0.72 of the height
constexpr double kBridleDepth = 0.1;    // of the height: rectangle 0.08, rokkaku 0.11
constexpr double kSparInset_m = 0.01;
constexpr double kWashi_kg_m2 = 0.04;  // washi is 0.0016-0.11 kg/m^2 (physics notes)

// A size scaled by f, at least a pixel each way (OpenCV's own rounding of a 1-pixel-wide kite at
// a tenth is no pixels, and resize throws).
cv::Size scaled(const cv::Size& s, double f) {
  return cv::Size(std::max(1, static_cast<int>(std::lround(s.width * f))),
                  std::max(1, static_cast<int>(std::lround(s.height * f))));
}

cv::Mat largest_component(const cv::Mat& mask, int& area) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int best = 0;
  area = 0;
  for (int i = 1; i < n; ++i) {
    if (stats.at<int>(i, cv::CC_STAT_AREA) > area) {
      area = stats.at<int>(i, cv::CC_STAT_AREA);
      best = i;
    }
  }
  if (best == 0) return cv::Mat::zeros(mask.size(), CV_8U);
  return labels == best;
}

// What the region encloses: the pixels outside it that no path outside it joins to the border.
cv::Mat enclosed_by(const cv::Mat& region) {
  cv::Mat outside;
  cv::copyMakeBorder(~region, outside, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(255));
  // Four-connected outside an eight-connected region: a diagonal step between two of its pixels
  // is no way out.
  cv::floodFill(outside, cv::Point(0, 0), cv::Scalar(0), nullptr, cv::Scalar(), cv::Scalar(), 4);
  return outside(cv::Rect(1, 1, region.cols, region.rows)).clone();
}

cv::Vec3b border_colour(const cv::Mat& bgr) {
  const int b = std::max(1, std::min(bgr.cols, bgr.rows) / 100);
  std::vector<unsigned char> ch[3];
  for (int y = 0; y < bgr.rows; ++y) {
    for (int x = 0; x < bgr.cols; ++x) {
      if (x >= b && x < bgr.cols - b && y >= b && y < bgr.rows - b) {
        x = bgr.cols - b - 1;  // skip the inside of the row
        continue;
      }
      const cv::Vec3b& p = bgr.at<cv::Vec3b>(y, x);
      for (int c = 0; c < 3; ++c) ch[c].push_back(p[c]);
    }
  }
  cv::Vec3b m;
  for (int c = 0; c < 3; ++c) {
    std::nth_element(ch[c].begin(), ch[c].begin() + ch[c].size() / 2, ch[c].end());
    m[c] = ch[c][ch[c].size() / 2];
  }
  return m;
}

// Mirror symmetry about a vertical axis: the axis (in the mask's columns, a half-pixel grid) and
// the IoU there, searched near the centroid on a copy at most 256 pixels tall.
std::pair<double, double> mirror_axis(const cv::Mat& sail, const cv::Rect& box, double centroid_x) {
  const double shrink = std::min(1.0, 256.0 / box.height);
  cv::Mat small;
  cv::resize(sail(box), small, scaled(box.size(), shrink), 0, 0, cv::INTER_AREA);
  small = small > 127;
  const int w = small.cols;
  const double sx = static_cast<double>(w) / box.width;  // as resize scaled it across
  const double c = (centroid_x - box.x) * sx;
  double best_iou = -1.0, best_k = 2 * c;
  const int reach = std::max(2, static_cast<int>(0.06 * w));
  for (int k = static_cast<int>(std::lround(2 * c)) - reach; k <= static_cast<int>(std::lround(2 * c)) + reach; ++k) {
    long both = 0, either = 0;
    for (int y = 0; y < small.rows; ++y) {
      const unsigned char* row = small.ptr<unsigned char>(y);
      for (int x = 0; x < w; ++x) {
        const int m = k - x;  // the mirror of x about k / 2
        const bool a = row[x] != 0, b = m >= 0 && m < w && row[m] != 0;
        both += a && b;
        either += a || b;
      }
    }
    const double iou = either > 0 ? static_cast<double>(both) / either : 0.0;
    if (iou > best_iou) best_iou = iou, best_k = k;
  }
  return {box.x + (0.5 * best_k + 0.5) / sx - 0.5, best_iou};
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4f", std::abs(v) < 5e-5 ? 0.0 : v);
  return b;
}

double polygon_area(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 &u = p[i], &v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * std::abs(a);
}

// The lowest and highest sail pixel of a column (rows), if the column crosses the sail.
std::optional<std::pair<int, int>> column_extent(const cv::Mat& sail, int x) {
  if (x < 0 || x >= sail.cols) return std::nullopt;
  int top = -1, bottom = -1;
  for (int y = 0; y < sail.rows; ++y) {
    if (sail.at<unsigned char>(y, x)) {
      if (top < 0) top = y;
      bottom = y;
    }
  }
  if (top < 0) return std::nullopt;
  return std::make_pair(bottom, top);
}

// Standard error pointed at /dev/null while it lives (when asked), and put back after.
class StderrSilenced {
 public:
  explicit StderrSilenced(bool on) {
    if (!on) return;
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ < 0 || null < 0 || ::dup2(null, 2) < 0) {
      if (null >= 0) ::close(null);
      if (saved_ >= 0) ::close(saved_);
      saved_ = -1;
      return;
    }
    ::close(null);
  }
  ~StderrSilenced() {
    if (saved_ < 0) return;
    std::fflush(stderr);
    ::dup2(saved_, 2);
    ::close(saved_);
  }
  StderrSilenced(const StderrSilenced&) = delete;
  StderrSilenced& operator=(const StderrSilenced&) = delete;

 private:
  int saved_ = -1;
};

}  // namespace

cv::Mat decode_picture(const std::vector<unsigned char>& data, const std::string& source, bool quiet) {
  const std::optional<PictureSize> size = picture_size(data);
  if (!size)
    throw FromImageError(source +
                         ": not a PNG or JPEG picture (its first bytes say neither, or its header is cut short)");
  const double mp = static_cast<double>(size->width) * size->height / 1e6;
  if (mp > kMaxMegapixels) {
    char b[160];
    std::snprintf(b, sizeof b, ": %u x %u pixels is %.1f megapixels; at most %.0f", size->width, size->height, mp,
                  kMaxMegapixels);
    throw FromImageError(source + b);
  }
  if (size->width == 0 || size->height == 0) throw FromImageError(source + ": a picture of no pixels");
  cv::Mat picture;
  {
    StderrSilenced silence(quiet);
    try {
      picture = cv::imdecode(data, cv::IMREAD_UNCHANGED);
    } catch (const cv::Exception&) {
      picture.release();
    }
  }
  if (picture.empty()) throw FromImageError(source + ": the picture does not decode (a broken " + size->format + ")");
  if (picture.cols != static_cast<int>(size->width) || picture.rows != static_cast<int>(size->height))
    throw FromImageError(source + ": the picture decodes to another size than its header says");
  return picture;
}

cv::Mat read_picture(const std::string& path, bool quiet) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) throw FromImageError(path + ": cannot open the picture (no such file)");
  if (!std::filesystem::is_regular_file(st)) throw FromImageError(path + ": not a regular file");
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec) throw FromImageError(path + ": cannot read its size");
  if (bytes > kMaxPictureBytes) throw FromImageError(path + ": over 256 MiB; not a picture kenka reads");
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> data(bytes);
  if (!in || !in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(bytes)))
    throw FromImageError(path + ": cannot read the picture");
  return decode_picture(data, path, quiet);
}

FromImageResult kite_from_image(const cv::Mat& picture, const FromImageOptions& opt, const std::string& source) {
  if (picture.empty()) throw FromImageError(source + ": an empty picture");
  if (!(opt.height_m > 0.05 && opt.height_m <= 10.0)) throw FromImageError("--height must be 0.05 to 10 m");
  if (picture.total() > kMaxMegapixels * 1e6) throw FromImageError(source + ": over 40 megapixels");
  FromImageResult out;
  // 8 bits a channel, BGR, and the alpha channel where there is one.
  cv::Mat img = picture;
  if (img.depth() == CV_16U) img.convertTo(img, CV_8U, 1.0 / 257.0);
  if (img.depth() != CV_8U) throw FromImageError(source + ": a picture of 8 or 16 bits a channel only");
  cv::Mat bgr, alpha;
  if (img.channels() == 1) {
    cv::cvtColor(img, bgr, cv::COLOR_GRAY2BGR);
  } else if (img.channels() == 3) {
    bgr = img;
  } else if (img.channels() == 4) {
    cv::cvtColor(img, bgr, cv::COLOR_BGRA2BGR);
    cv::extractChannel(img, alpha, 3);
  } else {
    throw FromImageError(source + ": a picture of " + std::to_string(img.channels()) + " channels");
  }
  double lo_alpha = 255.0;
  if (!alpha.empty()) cv::minMaxLoc(alpha, &lo_alpha);
  // 1. The drawing: the alpha channel where it says something, else what differs from the
  // border's colour (a fixed threshold on the difference, then a closing and an opening: deterministic and
  // a few tens of milliseconds on a photo; GrabCut needs a hint of where the kite is and takes
  // seconds at 12 megapixels, for a ground that is plain in a drawing anyway).
  cv::Mat drawn;
  const bool from_alpha = !alpha.empty() && lo_alpha < 128.0;
  if (from_alpha) {
    drawn = alpha >= 128;
    out.sail_from = "the alpha channel";
    if (cv::countNonZero(drawn) == 0) throw FromImageError(source + ": the picture is blank (transparent all over)");
  } else {
    const cv::Vec3b ground = border_colour(bgr);
    cv::Mat diff;
    cv::absdiff(bgr, cv::Scalar(ground[0], ground[1], ground[2]), diff);
    std::vector<cv::Mat> ch;
    cv::split(diff, ch);
    cv::Mat d = cv::max(cv::max(ch[0], ch[1]), ch[2]);
    double most = 0.0;
    cv::minMaxLoc(d, nullptr, &most);
    if (most <= kMinContrast) throw FromImageError(source + ": the picture is blank, or all one colour");
    // The fixed contrast, not Otsu's threshold between the ground and the paint: a painted sail
    // has pale parts (a yakko's face on cream paper differs by 30 of 255), and Otsu's split, set by
    // the bold colours, took them for the ground and so for holes.
    drawn = d > kMinContrast;
    const int k = std::max(3, std::min(bgr.cols, bgr.rows) / 150) | 1;
    const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k));
    cv::morphologyEx(drawn, drawn, cv::MORPH_CLOSE, kernel);
    cv::morphologyEx(drawn, drawn, cv::MORPH_OPEN, kernel);
    out.sail_from = "the colour threshold";
  }
  // 2. The sail: the largest region, and what it encloses. A line drawing (strokes that are less
  // than half of what they enclose) is filled; a painted sail or an alpha channel with a
  // see-through part of any size has a hole through it.
  int area = 0;
  cv::Mat region = largest_component(drawn, area);
  if (area < std::max<double>(64.0, 1e-3 * static_cast<double>(img.total())))
    throw FromImageError(source + ": no closed region (nothing drawn big enough to be a kite)");
  const cv::Mat inside = enclosed_by(region);
  const int inside_area = cv::countNonZero(inside);
  cv::Mat sail = region | inside;
  const bool line_drawing = !from_alpha && area < inside_area;
  if (!line_drawing && inside_area > 0) {
    int hole = 0;
    largest_component(inside, hole);
    if (hole > std::max(25.0, kHoleShare * (area + inside_area)))
      throw FromImageError(source + ": the outline has a hole through it (" + std::to_string(hole) +
                           " pixels); a sail is one piece (a part painted in the ground's own colour reads as a "
                           "hole: give the picture an alpha channel)");
  }
  cv::Rect box = cv::boundingRect(sail);
  if (box.x == 0 || box.y == 0 || box.x + box.width == img.cols || box.y + box.height == img.rows)
    throw FromImageError(source + ": the kite touches the picture's border; leave a margin around it");
  // Only lines, nothing enclosed (an open scribble): less than a quarter of it survives an
  // opening at 4 % of the drawing's smaller side (a sail is a surface; a stroke is not).
  // On a copy at most 256 pixels a side: the opening's kernel grows with the picture, and at
  // 12 megapixels it took two seconds at full size.
  {
    const double shrink = std::min(1.0, 256.0 / std::max(box.width, box.height));
    cv::Mat small, body;
    cv::resize(sail(box), small, scaled(box.size(), shrink), 0, 0, cv::INTER_AREA);
    small = small > 127;
    cv::copyMakeBorder(small, small, 2, 2, 2, 2, cv::BORDER_CONSTANT, cv::Scalar(0));
    const int k = std::max(3, static_cast<int>(std::min(box.width, box.height) * shrink) / 25) | 1;
    cv::morphologyEx(small, body, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
    if (cv::countNonZero(body) < 0.25 * cv::countNonZero(small))
      throw FromImageError(source + ": no closed region (only lines: close the outline, or paint the sail)");
  }
  // 3. The axis: of mirror symmetry where there is one, else through the centroid.
  const cv::Moments mo = cv::moments(sail, true);
  const double centroid_x = mo.m10 / mo.m00;
  const auto [axis_px, iou] = mirror_axis(sail, box, centroid_x);
  out.symmetry = iou;
  out.symmetric = iou >= kSymmetric;
  const double axis_x = out.symmetric ? axis_px : centroid_x;
  // 4. The outline: the outer contour, simplified to the tolerance at the kite's size, at most
  // max_vertices points.
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(sail, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  const auto outer = std::max_element(contours.begin(), contours.end(), [](const auto& a, const auto& b) {
    return cv::contourArea(a) < cv::contourArea(b);
  });
  const cv::Rect cbox = cv::boundingRect(*outer);
  if (cbox.height < 8) throw FromImageError(source + ": the kite is under 8 pixels tall");
  const double m_per_px = opt.height_m / (cbox.height - 1);
  double eps_px = opt.tolerance_cm / 100.0 / m_per_px;
  std::vector<cv::Point> poly;
  for (int tries = 0; tries < 200; ++tries) {
    cv::approxPolyDP(*outer, poly, std::max(0.5, eps_px), true);
    if (poly.size() <= opt.max_vertices) break;
    eps_px *= 1.15;
  }
  if (poly.size() < 3) throw FromImageError(source + ": the outline simplifies to fewer than 3 points");
  out.tolerance_cm = std::max(0.5, eps_px) * m_per_px * 100.0;
  const int bottom_px = cbox.y + cbox.height - 1;
  const auto design = [&](double x_px, double y_px) {
    return Vec2((x_px - axis_x) * m_per_px, (bottom_px - y_px) * m_per_px);
  };
  std::vector<Vec2> outline;
  for (const cv::Point& p : poly) outline.push_back(design(p.x, p.y));
  const cv::Rect pbox = cv::boundingRect(poly);
  out.area_m2 = polygon_area(outline);
  double lo_x = 1e9, hi_x = -1e9;
  for (const Vec2& p : outline) lo_x = std::min(lo_x, p.x()), hi_x = std::max(hi_x, p.x());
  out.width_m = hi_x - lo_x;
  const double h = opt.height_m;

  // 5. Spars, bridle and tails by the kite maker's rule.
  const SparSizes size = spar_sizes(out.area_m2);
  std::string spars;
  const auto spar_line = [&](const char* name, Vec2 a, Vec2 b, SparSection s, bool bows) {
    spars += std::string("spar ") + name + " " + num(a.x()) + " " + num(a.y()) + " " + num(b.x()) + " " + num(b.y()) +
             " " + num(s.width_m) + " " + num(s.thickness_m) + " 13e9 670" + (bows ? " bows" : "") + "\n";
  };
  const int axis_col = static_cast<int>(std::lround(axis_x));
  const bool spine = opt.spars == SparRule::Cross || (opt.spars == SparRule::Auto && out.symmetric);
  if (spine) {
    if (const auto ext = column_extent(sail, axis_col)) {
      const Vec2 a = design(axis_x, ext->first), b = design(axis_x, ext->second);
      if (b.y() - a.y() > 4 * kSparInset_m)
        spar_line("spine", Vec2(0.0, a.y() + kSparInset_m), Vec2(0.0, b.y() - kSparInset_m), size.spine, false);
    }
  }
  if (opt.spars != SparRule::None) {
    // Each row's chord: from its leftmost to its rightmost sail pixel.
    std::vector<std::pair<int, int>> chord(sail.rows, {-1, -1});
    int widest = 0;
    for (int y = cbox.y; y <= bottom_px; ++y) {
      const unsigned char* row = sail.ptr<unsigned char>(y);
      int l = -1, r = -1;
      for (int x = cbox.x; x < cbox.x + cbox.width; ++x)
        if (row[x]) {
          if (l < 0) l = x;
          r = x;
        }
      chord[y] = {l, r};
      if (l >= 0) widest = std::max(widest, r - l);
    }
    const double want_y = bottom_px - kCrossHeight * (cbox.height - 1);
    int at = -1;
    for (int y = cbox.y; y <= bottom_px; ++y) {
      const auto [l, r] = chord[y];
      if (l < 0 || r - l < 0.98 * widest) continue;
      if (at < 0 || std::abs(y - want_y) < std::abs(at - want_y)) at = y;
    }
    if (at >= 0) {
      const Vec2 a = design(chord[at].first, at), b = design(chord[at].second, at);
      if (b.x() - a.x() > 4 * kSparInset_m)
        spar_line("cross", Vec2(a.x() + kSparInset_m, a.y()), Vec2(b.x() - kSparInset_m, a.y()), size.cross, true);
    }
  }
  const Vec2 bridle(0.0, kBridleHeight * h);  // on the axis
  std::string tails;
  for (int k = 0; k < opt.tails; ++k) {
    const double x_px = opt.tails == 1 ? axis_x : cbox.x + (k + 1.0) / (opt.tails + 1.0) * (cbox.width - 1);
    const auto ext = column_extent(sail, static_cast<int>(std::lround(x_px)));
    const Vec2 at = ext ? design(x_px, ext->first) : design(x_px, bottom_px);
    tails += "tail " + num(at.x()) + " " + num(at.y()) + " " + num(h) + " 10 0.04 0.08\n";
  }

  // 6. The file, checked by the design loader itself.
  // The picture's file name only: a design is shared, the folders it was made in are not.
  std::string text = "# made by `kenka kite from-image` from " + std::filesystem::path(source).filename().string() +
                     ": the sail from " + out.sail_from + ", " + std::to_string(outline.size()) + " points within " +
                     num(out.tolerance_cm) + " cm, " + (out.symmetric ? "symmetric" : "not symmetric") +
                     " (mirror IoU " + num(iou) + ")\n";
  text += "name " + (opt.name.empty() ? std::string("drawn") : opt.name) + "\n";
  text += "outline";
  for (const Vec2& p : outline) text += "  " + num(p.x()) + " " + num(p.y());
  text += "\nsail_density " + num(kWashi_kg_m2) + "\n";
  text += spars;
  text += "bridle " + num(bridle.x()) + " " + num(bridle.y()) + " " + num(kBridleDepth * h) + "\n";
  text += tails;
  text += "strips 3 2\nyaw_damping 0.5\n";
  if (!opt.texture_name.empty()) text += "texture " + opt.texture_name + "\n";
  try {
    out.design = parse_kite_design(text, source);
  } catch (const AssetError& e) {
    throw FromImageError(source + ": the outline makes no design (" + e.what() +
                         "); a smaller --tolerance-cm may help");
  }
  out.kite_text = text;

  // 7. The texture: the picture over the outline's box, the sail opaque and the rest clear, at
  // most 1024 pixels a side (what a host accepts).
  cv::Mat crop;
  cv::cvtColor(bgr(pbox), crop, cv::COLOR_BGR2BGRA);
  cv::Mat a = sail(pbox).clone();
  if (from_alpha) a = cv::min(a, alpha(pbox));
  cv::insertChannel(a, crop, 3);
  const double fit = std::min(1.0, 1024.0 / std::max(crop.cols, crop.rows));
  if (fit < 1.0) cv::resize(crop, crop, scaled(crop.size(), fit), 0, 0, cv::INTER_AREA);
  out.texture = crop;
  return out;
}

}  // namespace kenka::studio
