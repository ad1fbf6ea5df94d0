// Height maps: PGM files (Netpbm's format, netpbm.sourceforge.net/doc/pgm.html: "P5" binary
// or "P2" plain, maxval up to 65535, 16-bit samples big-endian) read into metres, sampled
// bilinearly between pixel centres, and bad files refused naming the problem.
#include "kenka/height_map.hpp"

#include <gtest/gtest.h>

#include "kenka/asset_error.hpp"

namespace kenka {
namespace {

std::string error_of(const std::string& bytes) {
  try {
    parse_height_map(bytes, "t.pgm", 10.0, Vec2(20.0, 20.0));
  } catch (const AssetError& e) {
    return e.what();
  }
  return "";
}

TEST(HeightMap, PlainAndBinaryGiveTheSameMetres) {
  // 2 x 2 pixels over 20 x 20 m: centres at x = 5, 15 and y = 15 (row 0), 5 (row 1).
  const HeightMap plain = parse_height_map("P2\n# a comment\n2 2\n100\n0 50\n100 25\n", "p.pgm", 10.0, Vec2(20, 20));
  const std::string bin = std::string("P5 2 2 100\n") + char(0) + char(50) + char(100) + char(25);
  const HeightMap binary = parse_height_map(bin, "b.pgm", 10.0, Vec2(20, 20));
  for (const HeightMap* m : {&plain, &binary}) {
    EXPECT_NEAR(m->at(Vec2(5, 15)), 0.0, 1e-6);  // row 0 is the far edge (y = 20)
    EXPECT_NEAR(m->at(Vec2(15, 15)), 5.0, 1e-6);
    EXPECT_NEAR(m->at(Vec2(5, 5)), 10.0, 1e-6);
    EXPECT_NEAR(m->at(Vec2(15, 5)), 2.5, 1e-6);
    EXPECT_NEAR(m->at(Vec2(10, 10)), (0.0 + 5.0 + 10.0 + 2.5) / 4.0, 1e-6);  // bilinear
    EXPECT_NEAR(m->at(Vec2(-50, 15)), 0.0, 1e-6);                            // held at the edge
  }
}

TEST(HeightMap, SixteenBitSamplesAreBigEndian) {
  const std::string bin = std::string("P5\n2 2\n65535\n") + char(0xff) + char(0xff) + char(0x80) + char(0x00) +
                          char(0) + char(0) + char(0) + char(0);
  const HeightMap m = parse_height_map(bin, "w.pgm", 10.0, Vec2(20, 20));
  EXPECT_NEAR(m.at(Vec2(5, 15)), 10.0, 1e-6);
  EXPECT_NEAR(m.at(Vec2(15, 15)), 10.0 * 32768.0 / 65535.0, 1e-5);
}

TEST(HeightMap, RejectsBadFilesNamingTheProblem) {
  EXPECT_EQ(error_of("P6\n2 2\n255\n"), "t.pgm: not a PGM image (expected 'P5' or 'P2' at the start)");
  EXPECT_EQ(error_of("P5\n2 2\n255\n\x01\x02"), "t.pgm: truncated: 4 bytes of pixels expected after byte 11, 2 found");
  EXPECT_EQ(error_of("P2\n2 2\n9\n1 2 3 10\n"), "t.pgm: pixel 3 is above the maximum grey value");
  EXPECT_EQ(error_of("P2\n2 x\n9\n"), "t.pgm: PGM header: expected the height at byte 5");
  EXPECT_EQ(error_of("P2\n1 1\n9\n0\n"), "t.pgm: a height map needs at least 2 x 2 pixels");
  EXPECT_EQ(error_of("P2\n2 2\n9\n1 2 3\n"), "t.pgm: PGM header: expected the next pixel at byte 15");
}

}  // namespace
}  // namespace kenka
