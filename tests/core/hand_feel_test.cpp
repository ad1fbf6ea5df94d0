// What the host feeds a player's hand (kenka/hand_feel.hpp): the tension at the hand, E A / L
// and the direction of what the hand holds, the line or after a cut the remnant.
#include "kenka/hand_feel.hpp"

#include <gtest/gtest.h>

#include "kenka/chain.hpp"

namespace kenka {
namespace {

FlierModel model_with_stiffness(double ea_n) {
  FlierModel m;
  m.line.axial_stiffness_n = ea_n;
  return m;
}

TEST(HandFeel, IsTheTensionAtTheHandTheLinesStiffnessAndItsDirection) {
  FlierState f;
  f.line = make_straight_chain(Vec3(0, 0, 1), Vec3(0, 30, 41), 50.0, 10);
  f.line.tension_n.assign(10, 5.0);
  f.line.tension_n[0] = 42.0;
  const HandFeel feel = hand_feel(model_with_stiffness(2.0e4), f);
  EXPECT_EQ(feel.tension_n, 42.0);
  EXPECT_NEAR(feel.stiffness_n_m, 2.0e4 / 50.0, 1e-9);
  EXPECT_NEAR((feel.direction - Vec3(0, 0.6, 0.8)).norm(), 0.0, 1e-12);
}

TEST(HandFeel, AfterACutFollowsTheRemnantAndAShortLineCountsAsOneMetre) {
  FlierState f;
  f.line = make_straight_chain(Vec3(0, 0, 1), Vec3(0, 0.3, 1.4), 0.5, 2);
  f.line_cut = true;
  f.remnant = make_straight_chain(Vec3(0, 0, 1), Vec3(3, 0, -3), 5.0, 4);
  const HandFeel feel = hand_feel(model_with_stiffness(2.0e4), f);
  EXPECT_EQ(feel.tension_n, 0.0);  // no tension computed yet
  EXPECT_NEAR(feel.stiffness_n_m, 2.0e4, 1e-9);
  EXPECT_NEAR((feel.direction - Vec3(0.6, 0, -0.8)).norm(), 0.0, 1e-12);
}

TEST(HandFeel, WithNothingToFollowPointsUp) {
  FlierState f;
  f.line = make_straight_chain(Vec3(1, 2, 3), Vec3(1, 2, 3), 10.0, 1);  // both ends at the hand
  EXPECT_EQ(hand_feel(model_with_stiffness(1.0), f).direction, Vec3(0, 0, 1));
  f.line_cut = true;  // and a remnant without a segment: the line's direction, still none
  EXPECT_EQ(hand_feel(model_with_stiffness(1.0), f).direction, Vec3(0, 0, 1));
}

}  // namespace
}  // namespace kenka
