// What a hosted match allows of a kite (kenka/design_rules.hpp, issue #35): every shipped
// design, and what from-image and tune make, is within the limits; a design over each limit is
// refused with its figure. The mass is checked against the sail's and spars' own sum.
#include "kenka/design_rules.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/fixture.hpp"

namespace kenka {
namespace {

TEST(DesignRules, EveryShippedDesignIsWithinTheLimits) {
  for (const char* name : {"rectangle", "diamond", "yakko", "rokkaku", "drawn-yakko", "drawn-star", "drawn-wanwan",
                           "drawn-yakko-tuned", "drawn-wanwan-tuned"})
    EXPECT_EQ(design_problem(test::design(name)), "") << name;
}

TEST(DesignRules, ADesignOverALimitIsRefusedWithItsFigure) {
  // Too large: the rectangle scaled to 3.6 m tall.
  KiteDesign big = test::design("rectangle");
  for (Vec2& p : big.outline) p *= 3.0;
  EXPECT_EQ(design_problem(big), "3.60 m tall; a match allows at most 3 m");
  // Too heavy: the rectangle's 0.96 m^2 sail at 1.2 kg/m^2 is 1.15 kg before its spars.
  KiteDesign heavy = test::design("rectangle");
  heavy.sail_density_kg_m2 = 1.2;
  EXPECT_EQ(design_problem(heavy).find("kg with its spars and tails; a match allows at most 1 kg"), 5u)
      << design_problem(heavy);
  // Tails count: 16 ribbons of 50 m, 5 cm wide, at 0.08 kg/m^2 are 3.2 kg.
  KiteDesign tails = test::design("rectangle");
  tails.tails.assign(16, TailSpec{Vec2(0.0, 0.0), 50.0, 20, 0.05, 0.08});
  EXPECT_NE(design_problem(tails).find("kg with its spars and tails"), std::string::npos);
  // Too detailed: a 100-point outline (a circle).
  KiteDesign round = test::design("rectangle");
  round.outline.clear();
  for (int i = 0; i < 100; ++i)
    round.outline.emplace_back(0.5 * std::cos(0.0628 * i), 0.6 + 0.5 * std::sin(0.0628 * i));
  EXPECT_EQ(design_problem(round), "an outline of 100 points; a match allows at most 64");
  // The limits are the caller's to set.
  DesignLimits loose;
  loose.max_size_m = 4.0;
  loose.max_mass_kg = 2.0;  // the big rectangle's sail alone is 9 x 0.96 m^2 x 0.11 kg/m^2 = 0.95 kg
  EXPECT_EQ(design_problem(big, loose), "");
}

// The picture a match carries is held to PNG's own header (W3C PNG 2nd edition, 5.2 and
// 11.2.2: the signature, then IHDR's width and height as big-endian u32s) and to the limits.
TEST(DesignRules, ASailPictureOverALimitIsRefused) {
  for (const char* name : {"drawn-yakko", "drawn-star", "drawn-wanwan"}) {
    std::ifstream f(test::asset(std::string("kites/") + name + ".png"), std::ios::binary);
    const std::string png((std::istreambuf_iterator<char>(f)), {});
    EXPECT_EQ(texture_problem(png), "") << name;
  }
  // A header of W x H, then as many bytes as asked.
  const auto png_of = [](std::uint32_t w, std::uint32_t h, std::size_t bytes) {
    std::string p("\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR", 16);
    for (std::uint32_t v : {w, h})
      for (int s = 24; s >= 0; s -= 8) p += static_cast<char>((v >> s) & 0xff);
    p.resize(std::max(bytes, p.size() + 9), '\0');
    return p;
  };
  EXPECT_EQ(texture_problem(png_of(1024, 1024, 1000)), "");
  EXPECT_EQ(texture_problem(png_of(2048, 512, 1000)), "a picture of 2048 x 512 px; a match allows at most 1024 x 1024");
  EXPECT_EQ(texture_problem(png_of(512, 512, 1'400'000)), "a picture of 1.40 MB; a match allows at most 1 MB");
  EXPECT_EQ(texture_problem(png_of(0, 512, 1000)), "not a PNG picture (its header is broken)");
  EXPECT_EQ(texture_problem(std::string(1000, 'x')), "not a PNG picture");
  EXPECT_EQ(texture_problem(png_of(512, 512, 1000).substr(0, 20)), "not a PNG picture");
  TextureLimits small;
  small.max_side_px = 256;
  EXPECT_NE(texture_problem(png_of(512, 512, 1000), small), "");
}

}  // namespace
}  // namespace kenka
