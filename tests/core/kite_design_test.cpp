// Kite design files: the shipped designs load; malformed files are rejected with a message
// that names the file, the line and the problem.
#include "kenka/kite_design.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "kenka/asset_error.hpp"
#include "tests/fixture.hpp"

namespace kenka {
namespace {

const char* kGood =
    "name t\n"
    "outline -0.4 0  0.4 0  0.4 1.2  -0.4 1.2\n"
    "sail_density 0.1\n"
    "bridle 0 0.75 0.1\n";

std::string error_of(const std::string& text) {
  try {
    parse_kite_design(text, "k.kite");
  } catch (const AssetError& e) {
    return e.what();
  }
  return "";
}

// Hostile designs (issue #34): finite but extreme values made NaN positions and then an
// INT_MIN index into the wind grid; a million-vertex outline hung the self-crossing check.
TEST(KiteDesign, RefusesWhatNoKiteCouldBe) {
  EXPECT_EQ(error_of("name t\noutline -1e300 0  0.4 0  0.4 1.2\nsail_density 0.1\nbridle 0 0.75 0.1\n"),
            "k.kite:2: x must be -50 to 50, got -1e300");
  EXPECT_EQ(error_of(std::string(kGood) + "sail_density 1e308\n"),
            "k.kite:5: sail_density (kg/m^2) must be 0 to 10, got 1e308");
  EXPECT_EQ(error_of(std::string(kGood) + "yaw_damping 1e308\n"), "k.kite:5: yaw damping must be 0 to 100, got 1e308");
  EXPECT_EQ(error_of(std::string(kGood) + "bridle 0 0.75 1e308\n"),
            "k.kite:5: bridle depth (m) must be 0 to 50, got 1e308");
  EXPECT_EQ(error_of(std::string(kGood) + "tail 0 0 1 10 1e-300 0.08\n"),
            "k.kite:5: tail width (m) must be 0.001 to 50, got 1e-300");
  EXPECT_EQ(error_of(std::string(kGood) + "spar s 0 0 0 1.2 0.008 0.005 1e15 670\n"),
            "k.kite:5: Young's modulus (Pa) must be 0 to 1.2e+12, got 1e15");
  std::string tails = kGood;
  for (int i = 0; i < 17; ++i) tails += "tail 0 0 1 10 0.04 0.08\n";
  EXPECT_EQ(error_of(tails), "k.kite:21: more than 16 tails");
  std::string huge = "name t\noutline";
  for (int i = 0; i < 5000; ++i)
    huge += " " + std::to_string(std::cos(i * 2e-3 * kPi)) + " " + std::to_string(std::sin(i * 2e-3 * kPi));
  EXPECT_EQ(error_of(huge + "\nsail_density 0.1\nbridle 0 0 0.1\n"),
            "k.kite:2: an outline of 5000 points; at most 4096");
  EXPECT_EQ(error_of(std::string(kGood) + "outline 0 0 1 0 0 1\n"), "k.kite:5: a second 'outline' (a design has one)");
  // A name is printed to terminals: no escapes in it.
  EXPECT_EQ(error_of(std::string(kGood) + "name \x1b]0;owned\x07\n"),
            "k.kite:5: a name holds a control character: '\\x1b]0;owned\\x07'");
}

TEST(KiteDesign, ShippedDesignsLoad) {
  for (const char* name : {"rectangle", "diamond", "yakko", "rokkaku"}) {
    const KiteDesign d = test::design(name);
    EXPECT_EQ(d.name, name);
    EXPECT_GE(d.outline.size(), 3u);
    EXPECT_FALSE(d.spars.empty());
  }
  EXPECT_EQ(test::design("rectangle").tails.size(), 2u);
  EXPECT_EQ(test::design("rokkaku").tails.size(), 0u);
}

TEST(KiteDesign, ParsesAMinimalDesign) {
  const KiteDesign d = parse_kite_design(kGood, "k.kite");
  EXPECT_EQ(d.outline.size(), 4u);
  EXPECT_DOUBLE_EQ(d.bridle_depth_m, 0.1);
  EXPECT_EQ(d.pitch_strips, 1);
}

TEST(KiteDesign, ClockwiseOutlinesAreTurnedAround) {
  const KiteDesign d = parse_kite_design(
      "name t\noutline -0.4 1.2  0.4 1.2  0.4 0  -0.4 0\nsail_density 0.1\nbridle 0 0.75 0.1\n", "k.kite");
  double area2 = 0;
  for (std::size_t i = 0; i < d.outline.size(); ++i) {
    const Vec2& a = d.outline[i];
    const Vec2& b = d.outline[(i + 1) % d.outline.size()];
    area2 += a.x() * b.y() - b.x() * a.y();
  }
  EXPECT_GT(area2, 0.0);
}

TEST(KiteDesign, RejectsBadFilesNamingTheProblem) {
  EXPECT_EQ(error_of(std::string(kGood) + "colour red\n"),
            "k.kite:5: unknown key 'colour' (expected name, outline, sail_density, spar, bridle, tail, strips, "
            "yaw_damping, texture)");
  EXPECT_EQ(error_of(std::string(kGood) + "spar s 0 0 0 1.2 0.008 thick 13e9 670\n"),
            "k.kite:5: spar thickness (m) 'thick' is not a finite number");
  EXPECT_EQ(error_of(std::string(kGood) + "spar s 0 0 0 1.2 0.008 -0.005 13e9 670\n"),
            "k.kite:5: spar thickness (m) must be positive, got -0.005");
  EXPECT_EQ(error_of(std::string(kGood) + "tail 0 0 1 0 0.04 0.08\n"), "k.kite:5: tail segments must be 1..200");
  EXPECT_EQ(error_of(std::string(kGood) + "spar s -0.4 0.2 0.4 0.3 0.008 0.004 13e9 670 bows\n"),
            "k.kite:5: a spar that bows must run straight across (y0 == y1)");
  EXPECT_EQ(error_of("name t\nsail_density 0.1\nbridle 0 0.75 0.1\n"),
            "k.kite: missing 'outline' (the sail: outline x1 y1 x2 y2 ...)");
  // Issue #35: what is missing names the file, and what a record says wrong names its line.
  EXPECT_EQ(error_of("outline 0 0 1 0 0 1\nsail_density 0.1\nbridle 0.2 0.2 0.1\n"),
            "k.kite: missing 'name' (name NAME)");
  EXPECT_EQ(error_of(std::string(kGood) + "spar spine 0 0 0 3 0.008 0.004 13e9 670\n"),
            "k.kite:5: spar 'spine' reaches outside the outline's bounds");
  EXPECT_EQ(error_of(std::string(kGood) + "tail 0 0 1 4 0.04 0.08\ntail 9 0 1 4 0.04 0.08\n"),
            "k.kite:6: a tail anchor lies outside the outline's bounds");
  EXPECT_EQ(error_of("name t\noutline 0 0  2 0  0 1  1 1\nsail_density 0.1\nbridle 0.5 0.5 0\n"),
            "k.kite:2: outline crosses itself (edges 2 and 4)");
  EXPECT_EQ(error_of("name t\noutline 0 0  1 0  2 0\nsail_density 0.1\nbridle 0 0 0\n"),
            "k.kite:2: outline has (almost) no area");
  EXPECT_EQ(error_of(std::string(kGood) + "bridle 3 0.75 0.1\n"),
            "k.kite:5: bridle point lies outside the outline's bounds");
  EXPECT_EQ(error_of(std::string(kGood) + "sail_density nan\n"),
            "k.kite:5: sail_density (kg/m^2) 'nan' is not a finite number");
  EXPECT_EQ(error_of("outline 1 2 3\n"), "k.kite:1: 'outline' takes x y pairs, at least 3 points");
  EXPECT_THROW(load_kite_design("/nonexistent/x.kite"), AssetError);
}

// The sail's picture (issue #35): a .png named from the design's folder; a shared design that
// names anything else is refused, naming the line, before anything is read.
TEST(KiteDesign, ATextureIsAPngBesideTheDesign) {
  EXPECT_EQ(parse_kite_design(std::string(kGood) + "texture my.png\n", "k.kite").texture, "my.png");
  EXPECT_EQ(parse_kite_design(std::string(kGood) + "texture art/my.png\n", "k.kite").texture, "art/my.png");
  for (const char* bad :
       {"../my.png", "/etc/shadow.png", "/dev/zero", "art/../../x.png", "my.jpg", ".png", "./my.png", "a\\b.png"}) {
    EXPECT_EQ(error_of(std::string(kGood) + "texture " + bad + "\n").rfind("k.kite:5: a texture is a .png named", 0),
              0u)
        << bad;
  }
  EXPECT_EQ(error_of(std::string(kGood) + "texture a.png b.png\n").rfind("k.kite:5: ", 0), 0u);
}

}  // namespace
}  // namespace kenka
