// Which match `kenka join --any` takes (issue #36, client/match_directory.hpp): one with a free
// slot that starts soonest, of the label asked for, of this protocol, never one that is over.
#include "client/match_directory.hpp"

#include <gtest/gtest.h>

namespace kenka::client {
namespace {

ListedMatch m(const std::string& id, kenka_net_MatchPhase phase, int free, double start_in_s,
              const std::string& label = "casual") {
  ListedMatch l;
  l.id = id;
  l.label = label;
  l.phase = phase;
  l.protocol = kenka_net_kProtocolVersion;
  l.slots = 8;
  l.free_slots = free;
  l.start_in_s = start_in_s;
  return l;
}

TEST(MatchDirectory, AnyTakesTheFreeSlotThatPlaysSoonest) {
  std::vector<ListedMatch> all = {m("full", kenka_net_LOBBY, 0, 1.0), m("fills", kenka_net_LOBBY, 5, -1.0),
                                  m("in-30", kenka_net_LOBBY, 7, 30.0), m("in-10", kenka_net_LOBBY, 7, 10.0)};
  ASSERT_NE(soonest_free(all, ""), nullptr);
  EXPECT_EQ(soonest_free(all, "")->id, "in-10");
  // A running match with a free slot plays at once.
  all.push_back(m("running", kenka_net_RUNNING, 1, 0.0));
  EXPECT_EQ(soonest_free(all, "")->id, "running");
  // Over or closing: never.
  all.back().phase = kenka_net_OVER;
  EXPECT_EQ(soonest_free(all, "")->id, "in-10");
  // Of those that start when full, the nearest to full.
  std::vector<ListedMatch> filling = {m("five", kenka_net_LOBBY, 5, -1.0), m("two", kenka_net_LOBBY, 2, -1.0)};
  EXPECT_EQ(soonest_free(filling, "")->id, "two");
  // A label, and another protocol.
  all.push_back(m("duel", kenka_net_LOBBY, 1, 60.0, "duel"));
  EXPECT_EQ(soonest_free(all, "duel")->id, "duel");
  EXPECT_EQ(soonest_free(all, "ranked"), nullptr);
  all.back().protocol = kenka_net_kProtocolVersion - 1;
  EXPECT_EQ(soonest_free(all, "duel"), nullptr);
}

}  // namespace
}  // namespace kenka::client
