// The bookkeeping of a tick's retry (retry_islands.hpp): which fliers are run again, when a
// retry takes in a flier it had left out, and how the two tries' hooks and findings are put
// together. The physics of it (a flier left out flies bit for bit as it does alone) is in
// step_test.cpp.
#include "step/retry_islands.hpp"

#include <gtest/gtest.h>

namespace kenka::detail {
namespace {

ContactStats stats(std::size_t fliers) {
  ContactStats s(fliers);
  for (auto& f : s.swept) f.resize(1);
  return s;
}

void link(ContactStats& s, std::size_t a, std::size_t b) {
  const std::size_t n = s.line_contacts.size();
  s.near[a * n + b] = s.near[b * n + a] = 1;
}

void sweep(ContactStats& s, std::size_t flier, const Vec3& lo, const Vec3& hi) {
  SweptBox box;
  box.grow(lo, hi);
  s.swept[flier][0].push_back(box);
}

Hook hook(int a, int b, double s_a) {
  Hook h;
  h.flier_a = a;
  h.flier_b = b;
  h.s_a_m = s_a;
  return h;
}

TEST(RetryIslands, SweptBoxesMeetWhenTheyTouchAndAnEmptyOneMeetsNone) {
  SweptBox a, b, empty;
  a.grow(Vec3(0, 0, 0), Vec3(1, 1, 1));
  b.grow(Vec3(1, 0.5, 0.5), Vec3(2, 2, 2));
  EXPECT_TRUE(a.overlaps(b));
  EXPECT_TRUE(b.overlaps(a));
  b = SweptBox();
  b.grow(Vec3(1.01, 0, 0), Vec3(2, 1, 1));
  EXPECT_FALSE(a.overlaps(b));
  EXPECT_FALSE(a.overlaps(empty));
  EXPECT_FALSE(empty.overlaps(empty));
}

TEST(RetryIslands, FliersNearEachOtherOrHookedAreOneIsland) {
  ContactStats s = stats(6);
  link(s, 2, 1);
  link(s, 1, 0);
  ContactState hooked;
  hooked.hooks.push_back(hook(3, 5, 0.0));
  const std::vector<int> island = islands(s, hooked, 6);
  EXPECT_EQ(island, (std::vector<int>{0, 0, 0, 3, 4, 3}));
  // Nothing links them: each flier alone.
  EXPECT_EQ(islands(stats(3), ContactState{}, 3), (std::vector<int>{0, 1, 2}));
}

TEST(RetryIslands, ARetryThatMeetsAFlierItLeftOutTakesItInWithItsIsland) {
  ContactStats first = stats(4);
  sweep(first, 0, Vec3(0, 0, 0), Vec3(5, 1, 1));
  sweep(first, 2, Vec3(10, 0, 0), Vec3(11, 1, 1));
  sweep(first, 3, Vec3(20, 0, 0), Vec3(21, 1, 1));
  link(first, 2, 3);
  const std::vector<int> island = islands(first, ContactState{}, 4);
  std::vector<std::uint8_t> active{1, 0, 0, 0};
  // The retry's flier 0 kept to where the first try had it: nobody joins.
  ContactStats retry = stats(4);
  sweep(retry, 0, Vec3(0, 0, 0), Vec3(5.5, 1, 1));
  EXPECT_FALSE(grow_retry(retry, first, island, active));
  EXPECT_EQ(active, (std::vector<std::uint8_t>{1, 0, 0, 0}));
  // It swept into flier 2's box: 2 joins, and 3 with it (their island), 1 stays out.
  sweep(retry, 0, Vec3(5, 0, 0), Vec3(10.5, 1, 1));
  EXPECT_TRUE(grow_retry(retry, first, island, active));
  EXPECT_EQ(active, (std::vector<std::uint8_t>{1, 0, 1, 1}));
}

TEST(RetryIslands, ARetryStartsFromItsFliersHooksAtTheTicksStartAndKeepsTheOthers) {
  ContactState at_start, now;
  at_start.hooks = {hook(0, 1, 1.0), hook(2, 3, 5.0)};
  now.hooks = {hook(0, 1, 1.5), hook(0, 1, 4.0), hook(2, 3, 5.5)};
  restore_hooks(now, at_start, {1, 1, 0, 0});
  ASSERT_EQ(now.hooks.size(), 2u);
  EXPECT_EQ(now.hooks[0].flier_a, 0);
  EXPECT_EQ(now.hooks[0].s_a_m, 1.0);  // the tick's start
  EXPECT_EQ(now.hooks[1].flier_a, 2);
  EXPECT_EQ(now.hooks[1].s_a_m, 5.5);  // as the first try left it
  // A retry of every flier starts from the tick's hooks exactly.
  ContactState again = now;
  restore_hooks(again, at_start, {1, 1, 1, 1});
  ASSERT_EQ(again.hooks.size(), at_start.hooks.size());
  for (std::size_t k = 0; k < again.hooks.size(); ++k) EXPECT_EQ(again.hooks[k].s_a_m, at_start.hooks[k].s_a_m);
}

TEST(RetryIslands, TheTicksFindingsAreTheRetrysForItsFliersAndTheFirstTrysForTheOthers) {
  ContactStats first = stats(3), retry = stats(3);
  first.line_contacts = {5, 0, 7};
  first.kite_contacts = {1, 0, 2};
  first.max_penetration_m = {0.01, 0.0, 0.02};
  first.new_contacts = {{10, EventKind::Contact, 0, 1, 3.0}, {10, EventKind::Contact, 2, 1, 4.0}};
  first.wear = {{0, 1.0, 2.0, 1e-9, 1}, {2, 3.0, 4.0, 2e-9, 1}};
  retry.line_contacts = {9, 4, 0};
  retry.kite_contacts = {3, 0, 0};
  retry.max_penetration_m = {0.005, 0.001, 0.0};
  retry.new_contacts = {{10, EventKind::Contact, 0, 1, 3.5}};
  retry.wear = {{1, 5.0, 6.0, 3e-9, 0}};
  const ContactStats out = merge(first, retry, {1, 1, 0});
  EXPECT_EQ(out.line_contacts, (std::vector<int>{9, 4, 7}));
  EXPECT_EQ(out.kite_contacts, (std::vector<int>{3, 0, 2}));
  EXPECT_EQ(out.max_penetration_m, (std::vector<double>{0.005, 0.001, 0.02}));
  ASSERT_EQ(out.new_contacts.size(), 2u);
  EXPECT_EQ(out.new_contacts[0].height_m, 4.0);  // flier 2's, from the first try
  EXPECT_EQ(out.new_contacts[1].height_m, 3.5);  // the retry's
  ASSERT_EQ(out.wear.size(), 2u);
  EXPECT_EQ(out.wear[0].flier, 2);
  EXPECT_EQ(out.wear[1].flier, 1);
}

}  // namespace
}  // namespace kenka::detail
