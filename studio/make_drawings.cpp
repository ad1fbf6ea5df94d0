// Makes the example drawings of assets/kites/drawings/ (issue #35) with OpenCV's drawing calls,
// the same every run (a fixed seed for the hand's wobble): a yakko painted on paper, a star
// drawn in ink lines, and a round wanwan kite on a transparent ground. Each exercises one way
// `kenka kite from-image` finds a sail: the colour threshold on a painted sail, the filling of a
// line drawing, the alpha channel.
//
//   kenka_make_drawings OUTDIR      writes OUTDIR/yakko.png, star.png, wanwan.png
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;

// A shape as a hand paints it: each straight edge cut into short pieces and each point moved a
// little, by a seeded generator.
std::vector<cv::Point> wobbly(const std::vector<cv::Point2d>& corners, cv::RNG& rng, double step_px, double wobble_px) {
  std::vector<cv::Point> out;
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const cv::Point2d a = corners[i], b = corners[(i + 1) % corners.size()];
    const int n = std::max(1, static_cast<int>(std::hypot(b.x - a.x, b.y - a.y) / step_px));
    for (int k = 0; k < n; ++k) {
      const cv::Point2d p = a + (b - a) * (static_cast<double>(k) / n);
      out.emplace_back(cv::Point(static_cast<int>(std::lround(p.x + rng.uniform(-wobble_px, wobble_px))),
                                 static_cast<int>(std::lround(p.y + rng.uniform(-wobble_px, wobble_px)))));
    }
  }
  return out;
}

void paint(cv::Mat& img, const std::vector<cv::Point>& shape, const cv::Scalar& fill, const cv::Scalar& ink,
           int ink_px) {
  std::vector<std::vector<cv::Point>> one{shape};
  cv::fillPoly(img, one, fill, cv::LINE_AA);
  if (ink_px > 0) cv::polylines(img, one, true, ink, ink_px, cv::LINE_AA);
}

// A yakko (the footman kite of Edo): his arms spread in a vermilion kimono with a white crest on
// each sleeve, an indigo hakama below, his face and topknot above; painted on warm paper.
cv::Mat yakko() {
  cv::Mat img(1100, 1200, CV_8UC3, cv::Scalar(200, 222, 232));  // paper, BGR
  cv::RNG rng(35);
  const cv::Scalar ink(30, 25, 25), vermilion(40, 60, 210), indigo(110, 50, 30), skin(170, 200, 240),
      white(245, 245, 245), hair(20, 20, 20);
  const double cx = 600;
  // The hakama (body), flaring a little to its hem.
  paint(img, wobbly({{cx - 170, 560}, {cx + 170, 560}, {cx + 200, 1000}, {cx - 200, 1000}}, rng, 12, 2.5), indigo, ink,
        6);
  // The kimono's sleeves and shoulders.
  paint(img, wobbly({{cx - 480, 300}, {cx + 480, 300}, {cx + 480, 600}, {cx - 480, 600}}, rng, 12, 2.5), vermilion, ink,
        6);
  for (int side : {-1, 1}) {
    cv::circle(img, cv::Point(static_cast<int>(cx + side * 300), 450), 70, white, cv::FILLED, cv::LINE_AA);
    cv::circle(img, cv::Point(static_cast<int>(cx + side * 300), 450), 70, ink, 5, cv::LINE_AA);
    cv::circle(img, cv::Point(static_cast<int>(cx + side * 300), 450), 30, ink, 8, cv::LINE_AA);
  }
  // The collar, crossed left over right.
  cv::line(img, cv::Point(static_cast<int>(cx - 90), 300), cv::Point(static_cast<int>(cx + 30), 560), white, 26,
           cv::LINE_AA);
  cv::line(img, cv::Point(static_cast<int>(cx + 90), 300), cv::Point(static_cast<int>(cx - 30), 560), white, 26,
           cv::LINE_AA);
  // The head: face, hair and topknot, brows, eyes and mouth.
  cv::ellipse(img, cv::Point(static_cast<int>(cx), 210), cv::Size(130, 150), 0, 0, 360, skin, cv::FILLED, cv::LINE_AA);
  cv::ellipse(img, cv::Point(static_cast<int>(cx), 210), cv::Size(130, 150), 0, 0, 360, ink, 6, cv::LINE_AA);
  cv::ellipse(img, cv::Point(static_cast<int>(cx), 150), cv::Size(132, 95), 0, 180, 360, hair, cv::FILLED, cv::LINE_AA);
  cv::ellipse(img, cv::Point(static_cast<int>(cx), 60), cv::Size(28, 22), 0, 0, 360, hair, cv::FILLED, cv::LINE_AA);
  for (int side : {-1, 1}) {
    cv::line(img, cv::Point(static_cast<int>(cx + side * 20), 185), cv::Point(static_cast<int>(cx + side * 90), 165),
             ink, 14, cv::LINE_AA);
    cv::ellipse(img, cv::Point(static_cast<int>(cx + side * 55), 215), cv::Size(22, 12), 0, 0, 360, ink, cv::FILLED,
                cv::LINE_AA);
  }
  cv::ellipse(img, cv::Point(static_cast<int>(cx), 295), cv::Size(40, 18), 0, 0, 180, cv::Scalar(30, 30, 180), 8,
              cv::LINE_AA);
  return img;
}

// A five-pointed star drawn in ink on white paper, a ring and rays inside: a line drawing,
// nothing filled.
cv::Mat star() {
  cv::Mat img(1000, 1000, CV_8UC3, cv::Scalar(250, 250, 250));
  const cv::Point2d c(500, 520);
  std::vector<cv::Point> pts;
  for (int i = 0; i < 10; ++i) {
    const double a = -kPi / 2 + i * kPi / 5, r = i % 2 == 0 ? 440.0 : 180.0;
    pts.emplace_back(static_cast<int>(std::lround(c.x + r * std::cos(a))),
                     static_cast<int>(std::lround(c.y + r * std::sin(a))));
  }
  std::vector<std::vector<cv::Point>> one{pts};
  cv::polylines(img, one, true, cv::Scalar(20, 20, 20), 9, cv::LINE_AA);
  cv::circle(img, c, 120, cv::Scalar(40, 40, 200), 10, cv::LINE_AA);
  for (int i = 0; i < 5; ++i) {
    const double a = -kPi / 2 + i * 2 * kPi / 5;
    cv::line(img, c + cv::Point2d(140 * std::cos(a), 140 * std::sin(a)),
             c + cv::Point2d(330 * std::cos(a), 330 * std::sin(a)), cv::Scalar(200, 120, 30), 7, cv::LINE_AA);
  }
  return img;
}

// A wanwan, the great round kite of Naruto: a cream disc in a vermilion ring, with a three-comma
// mitsudomoe crest in ink; transparent around it.
cv::Mat wanwan() {
  cv::Mat img(1000, 1000, CV_8UC4, cv::Scalar(0, 0, 0, 0));
  const cv::Point c(500, 500);
  cv::circle(img, c, 440, cv::Scalar(40, 60, 210, 255), cv::FILLED, cv::LINE_AA);
  cv::circle(img, c, 370, cv::Scalar(205, 230, 240, 255), cv::FILLED, cv::LINE_AA);
  const cv::Scalar ink(30, 25, 25, 255);
  for (int i = 0; i < 3; ++i) {
    // Each comma: a round head, and a tail that tapers as it sweeps outward around the centre.
    const double a = i * 2 * kPi / 3;
    for (int k = 0; k <= 50; ++k) {
      const double t = a - 0.035 * k, r = 130 + 2.4 * k;
      cv::circle(img,
                 cv::Point(c.x + static_cast<int>(std::lround(r * std::cos(t))),
                           c.y + static_cast<int>(std::lround(r * std::sin(t)))),
                 static_cast<int>(std::lround(80.0 * (1.0 - k / 50.0) + 4.0)), ink, cv::FILLED, cv::LINE_AA);
    }
  }
  cv::circle(img, c, 440, ink, 8, cv::LINE_AA);
  return img;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: kenka_make_drawings OUTDIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  const std::vector<int> png{cv::IMWRITE_PNG_COMPRESSION, 9};
  bool ok = cv::imwrite(dir + "/yakko.png", yakko(), png);
  ok = cv::imwrite(dir + "/star.png", star(), png) && ok;
  ok = cv::imwrite(dir + "/wanwan.png", wanwan(), png) && ok;
  if (!ok) {
    std::fprintf(stderr, "kenka_make_drawings: cannot write into %s\n", dir.c_str());
    return 1;
  }
  std::printf("wrote %s/yakko.png, star.png, wanwan.png\n", dir.c_str());
  return 0;
}
