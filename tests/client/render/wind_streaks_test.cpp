// The wind's streaks: carried exactly with a uniform wind (x + u dt), and a particle that
// leaves the box comes back on its upwind face.
#include "client/render/wind_streaks.hpp"

#include <gtest/gtest.h>

namespace kenka::render {
namespace {

TEST(WindStreaks, MoveWithTheWindAndComeBackUpwind) {
  Model m;
  m.wind.velocity_m_s = Vec3(5.0, 0.0, 0.0);
  State s;
  WindStreaks w(Vec3(0, 0, 0), Vec3(100, 50, 40), 200, 3);
  const std::vector<Vec3> before = w.positions();
  w.advance(m, s, 0.1);
  int moved = 0, back = 0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    const Vec3& p = w.positions()[i];
    if ((p - (before[i] + Vec3(0.5, 0, 0))).norm() < 1e-12) {
      ++moved;
    } else {
      EXPECT_GT(before[i].x(), 99.5) << "only one that crossed the downwind face is put back";
      EXPECT_LT(p.x(), 0.2) << "put back on the upwind face";
      ++back;
    }
  }
  EXPECT_EQ(moved + back, 200);
  EXPECT_GT(moved, 190);
  // Streaks trail upwind of each particle, at its speed.
  for (const auto& [a, b] : w.streaks(0.2)) EXPECT_NEAR((b - a).x(), 1.0, 1e-12);
}

}  // namespace
}  // namespace kenka::render
