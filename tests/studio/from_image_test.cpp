// A design from a picture (studio/from_image.hpp, issue #35): the shipped drawings, each found
// its own way, against the geometry they were drawn with (studio/make_drawings.cpp), and every
// picture that cannot be a kite refused with its reason.
#include "studio/from_image.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "studio/picture_header.hpp"

namespace kenka::studio {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string drawing(const std::string& name) {
  return std::string(KENKA_TEST_ASSET_DIR) + "/kites/drawings/" + name;
}

FromImageResult from(const std::string& name, FromImageOptions opt = {}) {
  return kite_from_image(read_picture(drawing(name)), opt, name);
}

std::string refusal(const cv::Mat& picture, FromImageOptions opt = {}) {
  try {
    kite_from_image(picture, opt, "p.png");
  } catch (const FromImageError& e) {
    return e.what();
  }
  return "";
}

// The wanwan is a disc of radius 440 px with an 8 px ink ring (its outer edge at 444 px) on a
// clear ground: its alpha channel is the sail. At 1.2 m tall the disc is pi (0.6 m)^2 =
// 1.131 m^2; the polygon through points of the contour cuts a little off each arc.
TEST(FromImage, TheWanwanIsItsAlphaChannelARoundSail) {
  const FromImageResult r = from("wanwan.png");
  EXPECT_EQ(r.sail_from, "the alpha channel");
  EXPECT_TRUE(r.symmetric);
  EXPECT_NEAR(r.area_m2, kPi * 0.36, 0.02 * kPi * 0.36);
  EXPECT_NEAR(r.width_m, 1.2, 0.01);
  EXPECT_LE(r.design.outline.size(), 64u);
  // Every vertex lies on the circle within the tolerance (1 cm) and a pixel.
  for (const Vec2& p : r.design.outline) EXPECT_NEAR((p - Vec2(0.0, 0.6)).norm(), 0.6, 0.012);
  // The kite maker's rule: a spine on the axis, a bowed cross spar at the widest chord (the
  // middle, within 2 %: the one nearest 0.8 of the height), sized for 0.5-1.2 m^2.
  ASSERT_EQ(r.design.spars.size(), 2u);
  EXPECT_EQ(r.design.spars[0].name, "spine");
  EXPECT_DOUBLE_EQ(r.design.spars[0].from.x(), 0.0);
  EXPECT_TRUE(r.design.spars[1].bows);
  EXPECT_GT(r.design.spars[1].to.x() - r.design.spars[1].from.x(), 1.1);
  EXPECT_DOUBLE_EQ(r.design.spars[0].width_m, 0.008);
  // The texture: the outline's box, clear outside the disc.
  EXPECT_EQ(r.texture.type(), CV_8UC4);
  EXPECT_EQ(r.texture.at<cv::Vec4b>(2, 2)[3], 0);
  EXPECT_EQ(r.texture.at<cv::Vec4b>(r.texture.rows / 2, r.texture.cols / 2)[3], 255);
}

// The star is ink lines on white paper, nothing painted: its inside is filled. Drawn with outer
// radius 440 px and inner 180 px, a 9 px stroke: the outer contour is the stroke's outside.
// Its area, 5 R r sin 36 deg, scaled by the height (the top point to the lower points'
// tips, R (1 + cos 36 deg) plus the stroke).
TEST(FromImage, TheStarIsALineDrawingFilled) {
  const FromImageResult r = from("star.png");
  EXPECT_EQ(r.sail_from, "the colour threshold");
  EXPECT_TRUE(r.symmetric);
  const double R = 440.0, rr = 180.0, tall_px = R * (1.0 + std::cos(kPi / 5)) + 9.0, m = 1.2 / tall_px;
  EXPECT_NEAR(r.area_m2, 5.0 * R * rr * std::sin(kPi / 5) * m * m, 0.06 * r.area_m2);
  // Ten corners, and the simplified outline keeps to them.
  EXPECT_GE(r.design.outline.size(), 10u);
  EXPECT_LE(r.design.outline.size(), 14u);
}

// The yakko is painted: vermilion, indigo, a pale face on cream paper (30 of 255 apart). All of
// it is sail, with no hole; the T of arms and hakama is symmetric.
TEST(FromImage, TheYakkoIsAPaintedSailWithNoHole) {
  FromImageOptions opt;
  opt.tails = 2;
  const FromImageResult r = from("yakko.png", opt);
  EXPECT_TRUE(r.symmetric);
  ASSERT_EQ(r.design.tails.size(), 2u);
  EXPECT_NEAR(r.design.tails[0].anchor.x(), -r.design.tails[1].anchor.x(), 0.02);
  // Arms 960 px across and the 6 px ink, the topknot (y = 38) to the hem (y = 1003) 965 px:
  // as wide as tall.
  EXPECT_NEAR(r.width_m, 1.2 * 966.0 / 965.0, 0.02);
}

TEST(FromImage, TheToleranceAndTheVertexCapHold) {
  FromImageOptions fine;
  fine.tolerance_cm = 0.1;
  const FromImageResult a = from("wanwan.png", fine);
  EXPECT_LE(a.design.outline.size(), 64u);
  EXPECT_GE(a.tolerance_cm, 0.1);
  FromImageOptions few = fine;
  few.max_vertices = 12;
  EXPECT_LE(from("wanwan.png", few).design.outline.size(), 12u);
}

TEST(FromImage, PicturesThatCannotBeAKiteAreRefusedWithTheirReason) {
  const auto starts = [](const std::string& s, const std::string& with) { return s.rfind(with, 0) == 0; };
  cv::Mat blank(400, 400, CV_8UC3, cv::Scalar(255, 255, 255));
  EXPECT_TRUE(starts(refusal(blank), "p.png: the picture is blank, or all one colour")) << refusal(blank);
  cv::Mat grey(400, 400, CV_8UC3, cv::Scalar(90, 120, 30));
  EXPECT_TRUE(starts(refusal(grey), "p.png: the picture is blank, or all one colour"));
  cv::Mat clear(400, 400, CV_8UC4, cv::Scalar(10, 10, 10, 0));
  EXPECT_TRUE(starts(refusal(clear), "p.png: the picture is blank (transparent"));
  // An open scribble: lines that close nothing.
  cv::Mat scribble = blank.clone();
  cv::line(scribble, {50, 50}, {350, 300}, cv::Scalar(0, 0, 0), 4);
  cv::line(scribble, {350, 300}, {60, 340}, cv::Scalar(0, 0, 0), 4);
  EXPECT_TRUE(starts(refusal(scribble), "p.png: no closed region")) << refusal(scribble);
  // A kite that runs off the picture.
  cv::Mat cut = blank.clone();
  cv::rectangle(cut, {100, 100}, {399, 300}, cv::Scalar(0, 0, 200), cv::FILLED);
  EXPECT_EQ(refusal(cut), "p.png: the kite touches the picture's border; leave a margin around it");
  // A painted ring: a hole through the sail; and the same through an alpha channel.
  cv::Mat ring = blank.clone();
  cv::circle(ring, {200, 200}, 150, cv::Scalar(0, 0, 200), cv::FILLED);
  cv::circle(ring, {200, 200}, 60, cv::Scalar(255, 255, 255), cv::FILLED);
  EXPECT_TRUE(starts(refusal(ring), "p.png: the outline has a hole through it")) << refusal(ring);
  cv::Mat clear_ring(400, 400, CV_8UC4, cv::Scalar(0, 0, 0, 0));
  cv::circle(clear_ring, {200, 200}, 150, cv::Scalar(0, 0, 200, 255), cv::FILLED);
  cv::circle(clear_ring, {200, 200}, 60, cv::Scalar(0, 0, 0, 0), cv::FILLED);
  EXPECT_TRUE(starts(refusal(clear_ring), "p.png: the outline has a hole through it"));
  // But a speck of the ground in the paint is no hole: it is filled.
  cv::Mat speck = blank.clone();
  cv::circle(speck, {200, 200}, 150, cv::Scalar(0, 0, 200), cv::FILLED);
  cv::circle(speck, {200, 200}, 3, cv::Scalar(255, 255, 255), cv::FILLED);
  EXPECT_EQ(refusal(speck), "");
  // Nothing big enough.
  cv::Mat dot = blank.clone();
  cv::circle(dot, {200, 200}, 2, cv::Scalar(0, 0, 0), cv::FILLED);
  EXPECT_TRUE(starts(refusal(dot), "p.png: no closed region"));
}

void write_bytes(const std::string& path, const std::vector<unsigned char>& b) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

std::string read_refusal(const std::string& path) {
  try {
    read_picture(path);
  } catch (const FromImageError& e) {
    return e.what();
  }
  return "";
}

// Sizes come from the header before anything is decoded: a PNG whose IHDR says 8000 x 6000 is
// refused in a few bytes (no decoder allocates 192 MB for it).
TEST(FromImage, PicturesOverFortyMegapixelsAreRefusedFromTheirHeader) {
  std::vector<unsigned char> png = {0x89, 'P', 'N', 'G',  '\r', '\n', 0x1a, '\n', 0,    0, 0, 13, 'I', 'H', 'D',
                                    'R',  0,   0,   0x1f, 0x40, 0,    0,    0x17, 0x70, 8, 6, 0,  0,   0};
  const std::string big = ::testing::TempDir() + "/big.png";
  write_bytes(big, png);
  const std::optional<PictureSize> s = picture_size(png);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->width, 8000u);
  EXPECT_EQ(s->height, 6000u);
  EXPECT_EQ(read_refusal(big), big + ": 8000 x 6000 pixels is 48.0 megapixels; at most 40");
  // A JPEG's start of frame, read past the segments before it.
  std::vector<unsigned char> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", cv::Mat(37, 53, CV_8UC3, cv::Scalar(1, 2, 3)), jpeg));
  const std::optional<PictureSize> j = picture_size(jpeg);
  ASSERT_TRUE(j);
  EXPECT_EQ(j->width, 53u);
  EXPECT_EQ(j->height, 37u);
  EXPECT_EQ(j->format, "JPEG");
  // Cut short, or anything else: not a picture.
  for (std::size_t n : {std::size_t{3}, std::size_t{10}, jpeg.size() / 20})
    EXPECT_FALSE(picture_size(std::vector<unsigned char>(jpeg.begin(), jpeg.begin() + n))) << n;
  EXPECT_FALSE(picture_size(std::vector<unsigned char>(png.begin(), png.begin() + 20)));
  const std::string gif = ::testing::TempDir() + "/x.gif";
  write_bytes(gif, {'G', 'I', 'F', '8', '9', 'a', 1, 0, 1, 0});
  EXPECT_EQ(read_refusal(gif).rfind(gif + ": not a PNG or JPEG picture", 0), 0u);
  EXPECT_EQ(read_refusal("/dev/zero"), "/dev/zero: not a regular file");
  EXPECT_NE(read_refusal(::testing::TempDir() + "/none.png").find(": cannot open the picture"), std::string::npos);
  // A header that lies about the size: refused after decoding, not believed.
  std::vector<unsigned char> real;
  ASSERT_TRUE(cv::imencode(".png", cv::Mat(20, 30, CV_8UC3, cv::Scalar(1, 2, 3)), real));
  real[19] = 31;  // the width's low byte (the CRC is not fixed up: libpng refuses it, or not)
  const std::string liar = ::testing::TempDir() + "/liar.png";
  write_bytes(liar, real);
  EXPECT_NE(read_refusal(liar), "");
}

}  // namespace
}  // namespace kenka::studio
