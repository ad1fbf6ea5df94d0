// The chase camera (issue #32) against the pinhole model it is built on: a point at angle a above
// the camera's axis lands tan(a) / tan(fov / 2) of the half-height above the frame's centre, so
// the player's kite must land a third of the way down from the top edge, and the nearest
// opponent's kite inside the frame, wherever the two are.
#include "client/render/camera.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "kenka/match.hpp"

namespace kenka::render {
namespace {

// Where a world point lands: x and y from -1 (left, bottom) to 1 (right, top); false behind.
bool ndc(const Camera& c, double aspect, const Vec3& p, double& x, double& y) {
  const Eigen::Vector4d v = c.projection(aspect) * c.view() * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
  if (v.w() <= 0.0) return false;
  x = v.x() / v.w();
  y = v.y() / v.w();
  return true;
}

State two_kites(const Vec3& hand, const Vec3& kite, const Vec3& other_kite) {
  State s;
  s.fliers.resize(2);
  s.fliers[0].hand = hand;
  s.fliers[0].kite.x = kite;
  s.fliers[1].hand = hand + Vec3(0, 30, 0);
  s.fliers[1].kite.x = other_kite;
  return s;
}

TEST(ChaseCamera, HoldsThePlayersKiteAThirdDownFromTheTop) {
  const double aspect = 16.0 / 9.0;
  for (const Vec3& kite : {Vec3(40, 0, 30), Vec3(20, -10, 45), Vec3(60, 15, 12)}) {
    const State s = two_kites(Vec3(0, 0, 1.5), kite, kite + Vec3(0, 3, 2));
    const Camera c = place_camera({CameraKind::Chase, 0}, s, 0.0, aspect);
    double x = 0, y = 0;
    ASSERT_TRUE(ndc(c, aspect, kite, x, y));
    // One third down from the top: y = 1 - 2/3 = 1/3, on the vertical through the centre.
    EXPECT_NEAR(y, 1.0 / 3.0, 0.01) << kite.transpose();
    EXPECT_NEAR(x, 0.0, 0.01) << kite.transpose();
    // Behind and above the hand: the hand itself is in front of the camera.
    EXPECT_GT((c.target - c.eye).dot(s.fliers[0].hand - c.eye), 0.0);
    EXPECT_GT(c.eye.z(), s.fliers[0].hand.z());
  }
}

TEST(ChaseCamera, TurnsToKeepTheNearestOpponentInTheFrame) {
  const double aspect = 16.0 / 9.0;
  // The opponent's kite about 50 degrees to the side of the player's, seen from the hand:
  // outside a frame aimed at the player's kite (its half-width is about 43 degrees at this lens
  // and aspect), inside one turned towards it.
  const Vec3 kite(40, 0, 30);
  const Vec3 other(40 * std::cos(0.9), 40 * std::sin(0.9), 30);
  const State s = two_kites(Vec3(0, 0, 1.5), kite, other);
  const Camera c = place_camera({CameraKind::Chase, 0}, s, 0.0, aspect);
  double x = 0, y = 0, ox = 0, oy = 0;
  ASSERT_TRUE(ndc(c, aspect, kite, x, y));
  ASSERT_TRUE(ndc(c, aspect, other, ox, oy));
  EXPECT_LE(std::abs(ox), 1.0) << "the opponent's kite left the frame";
  EXPECT_LE(std::abs(x), 1.0) << "the player's kite left the frame";
  EXPECT_GT(std::abs(x), 0.05) << "the camera did not turn";
  // An opponent already in the frame does not turn it.
  const State near = two_kites(Vec3(0, 0, 1.5), kite, kite + Vec3(0, 5, 0));
  const Camera c2 = place_camera({CameraKind::Chase, 0}, near, 0.0, aspect);
  ASSERT_TRUE(ndc(c2, aspect, kite, x, y));
  EXPECT_NEAR(x, 0.0, 0.01);
}

TEST(ChaseCamera, IsNamedLikeTheOthers) {
  CameraChoice c;
  std::string why;
  ASSERT_TRUE(parse_camera("chase:1", c, why)) << why;
  EXPECT_EQ(c.kind, CameraKind::Chase);
  EXPECT_EQ(c.player, 1);
  EXPECT_FALSE(parse_camera("chaser", c, why));
  EXPECT_NE(why.find("chase[:PLAYER]"), std::string::npos) << why;
}

}  // namespace
}  // namespace kenka::render
