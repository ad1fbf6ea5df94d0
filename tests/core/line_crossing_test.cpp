// The fighter's search for where two lines cross as seen from above: against a closed form for
// straight lines, and, on random lines, against comparing every pair of segments (the search
// leaves out pairs whose boxes lie apart, and must find the same crossing to the bit).
#include "contact/line_crossing.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "kenka/rng.hpp"

namespace kenka::detail {
namespace {

std::vector<Vec3> straight(const Vec3& from, const Vec3& to, int segments) {
  std::vector<Vec3> x;
  for (int i = 0; i <= segments; ++i) x.push_back(from + (to - from) * (static_cast<double>(i) / segments));
  return x;
}

// Two straight lines seen from above: a along y = 0 climbing 1 m per metre, b across it at
// x = 5.3 at 2 m. They cross at (5.3, 0), where a is 5.3 m up: 3.3 m above b.
TEST(LineCrossing, StraightLinesCrossWhereTheLinesMeet) {
  const std::vector<Vec3> a = straight(Vec3(0, 0, 0), Vec3(10, 0, 10), 10);
  const std::vector<Vec3> b = straight(Vec3(5.3, -5, 2), Vec3(5.3, 5, 2), 7);
  const LineCrossing c = closest_crossing(a, b);
  ASSERT_TRUE(c.found);
  EXPECT_NEAR(c.dz_m, 3.3, 1e-12);
  EXPECT_NEAR(c.gap_m, 3.3, 1e-12);
  const LineCrossing back = closest_crossing(b, a);
  ASSERT_TRUE(back.found);
  EXPECT_NEAR(back.dz_m, -3.3, 1e-12);
  // Moved past a's end, b no longer crosses it.
  EXPECT_FALSE(closest_crossing(a, straight(Vec3(10.5, -5, 2), Vec3(10.5, 5, 2), 7)).found);
  // Parallel lines never cross.
  EXPECT_FALSE(closest_crossing(a, straight(Vec3(0, 1, 0), Vec3(10, 1, 3), 10)).found);
}

// Of two crossings (b zigzags over a twice) the one where the lines are closest in height.
TEST(LineCrossing, TheClosestInHeightIsKept) {
  const std::vector<Vec3> a = straight(Vec3(0, 0, 0), Vec3(10, 0, 10), 20);
  const std::vector<Vec3> b = {Vec3(2, -1, 0), Vec3(2, 1, 0), Vec3(8, 1, 9), Vec3(8, -1, 9)};
  const LineCrossing c = closest_crossing(a, b);
  ASSERT_TRUE(c.found);
  EXPECT_NEAR(c.dz_m, -1.0, 1e-12);  // at x = 8 a is at 8 m, b at 9 m; at x = 2 they are 2 m apart
}

bool same(const LineCrossing& x, const LineCrossing& y) {
  return x.found == y.found && std::memcmp(&x.gap_m, &y.gap_m, sizeof(double)) == 0 &&
         std::memcmp(&x.dz_m, &y.dz_m, sizeof(double)) == 0;
}

// A sagging line from a hand to a kite with a random wobble, as the fighters' lines look.
std::vector<Vec3> random_line(Rng& rng, int segments) {
  const Vec3 hand(rng.uniform(-20, 20), rng.uniform(-20, 20), 1.0);
  const Vec3 kite = hand + Vec3(rng.uniform(30, 80), rng.uniform(-40, 40), rng.uniform(20, 60));
  std::vector<Vec3> x;
  for (int i = 0; i <= segments; ++i) {
    const double s = static_cast<double>(i) / segments;
    Vec3 p = hand + (kite - hand) * s;
    p.z() -= 8.0 * s * (1.0 - s);
    p += Vec3(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3));
    x.push_back(p);
  }
  return x;
}

TEST(LineCrossing, FindsWhatComparingEveryPairFinds) {
  Rng rng(11);
  int crossed = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int na = 1 + static_cast<int>(rng.uniform(0, 120)), nb = 1 + static_cast<int>(rng.uniform(0, 120));
    const std::vector<Vec3> a = random_line(rng, na), b = random_line(rng, nb);
    const LineCrossing fast = closest_crossing(a, b), all = closest_crossing_all_pairs(a, b);
    EXPECT_TRUE(same(fast, all)) << "trial " << trial << ": found " << fast.found << "/" << all.found << ", dz "
                                 << fast.dz_m << "/" << all.dz_m;
    crossed += all.found;
  }
  EXPECT_GT(crossed, 50);  // the lines do cross often enough to test it
  EXPECT_LT(crossed, 350);
}

// Lines through each other's nodes (crossings at t or u of exactly 0 or 1), and a line against
// itself (every segment parallel to one and meeting its neighbours at their ends).
TEST(LineCrossing, CrossingsAtNodesAreFoundAsEveryPairFindsThem) {
  const std::vector<Vec3> a = straight(Vec3(0, 0, 0), Vec3(8, 8, 4), 8);
  const std::vector<Vec3> b = straight(Vec3(0, 8, 1), Vec3(8, 0, 1), 8);  // through a's node (4, 4)
  EXPECT_TRUE(same(closest_crossing(a, b), closest_crossing_all_pairs(a, b)));
  EXPECT_TRUE(closest_crossing(a, b).found);
  EXPECT_TRUE(same(closest_crossing(a, a), closest_crossing_all_pairs(a, a)));
  Rng rng(3);
  const std::vector<Vec3> c = random_line(rng, 100);
  EXPECT_TRUE(same(closest_crossing(c, c), closest_crossing_all_pairs(c, c)));
}

TEST(LineCrossing, ShortLinesAreHandled) {
  EXPECT_FALSE(closest_crossing({}, straight(Vec3(0, 0, 0), Vec3(1, 1, 1), 3)).found);
  EXPECT_FALSE(closest_crossing({Vec3(0, 0, 0)}, straight(Vec3(0, 0, 0), Vec3(1, 1, 1), 3)).found);
  const std::vector<Vec3> one = {Vec3(-1, 0.5, 0), Vec3(1, 0.5, 0)};
  EXPECT_TRUE(closest_crossing(one, straight(Vec3(0, 0, 0), Vec3(0, 1, 1), 3)).found);
}

}  // namespace
}  // namespace kenka::detail
