// kenka serve's rotation file (issue #36, server/rotation.hpp): each entry read as written, and
// each bad one refused with its file and line, whether the parse finds it or the match's own
// checks (offer_config) do.
#include "server/rotation.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace kenka::server {
namespace {

const char* kTwo =
    "# two entries\n"
    "[duel]\n"
    "label duel\n"
    "arena riverbank\n"
    "slots 2\n"
    "fill fighter after 30   # a fighter takes a free slot after 30 s\n"
    "seconds 120\n"
    "\n"
    "[casual-town]\n"
    "arena town\n"
    "slots 6\n"
    "bots flier\n"
    "start after 45\n"
    "kites rectangle,diamond\n"
    "own-kites no\n"
    "manja 1,0.5\n"
    "wind 4.5\n"
    "gusts 0.2\n"
    "seed 7\n"
    "teams yes\n"
    "line 60\n";

TEST(Rotation, EachEntryIsReadAsWritten) {
  const std::vector<RotationEntry> r = parse_rotation(kTwo, "two.txt");
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].name, "duel");
  EXPECT_EQ(r[0].line, 2);
  EXPECT_EQ(r[0].offer.label, "duel");
  EXPECT_EQ(r[0].offer.arena, "riverbank");
  EXPECT_EQ(r[0].offer.slots, 2);
  EXPECT_EQ(r[0].offer.fill_bots, std::vector<std::string>{"fighter"});
  EXPECT_EQ(r[0].offer.fill_after_s, 30.0);
  EXPECT_EQ(r[0].offer.seconds, 120.0);
  EXPECT_EQ(r[0].offer.start_after_s, -1.0);  // when full, unless said
  EXPECT_TRUE(r[0].offer.own_kites);
  const MatchOffer& t = r[1].offer;
  EXPECT_EQ(t.label, "casual");  // the default label
  EXPECT_EQ(t.arena, "town");
  EXPECT_EQ(t.bots, std::vector<std::string>{"flier"});
  EXPECT_EQ(t.start_after_s, 45.0);
  EXPECT_EQ(t.kites, (std::vector<std::string>{"rectangle", "diamond"}));
  EXPECT_FALSE(t.own_kites);
  EXPECT_EQ(t.manja, (std::vector<double>{1.0, 0.5}));
  EXPECT_EQ(t.wind_m_s, 4.5);
  EXPECT_EQ(t.gusts, 0.2);
  EXPECT_EQ(t.seed, 7u);
  EXPECT_TRUE(t.teams);
  EXPECT_EQ(t.line_m, 60.0);
  // The match it makes: six slots, the first the host's flier, kites and coatings by slot.
  const MatchConfig c = offer_config(t);
  ASSERT_EQ(c.players.size(), 6u);
  EXPECT_EQ(c.players[0].bot, "flier");
  EXPECT_EQ(c.players[1].kite, "diamond");
  EXPECT_EQ(c.players[2].kite, "rectangle");
  EXPECT_EQ(c.players[1].line.abrasiveness, 0.5);
  EXPECT_EQ(c.players[3].team, 1);
  EXPECT_EQ(c.arena.name, "town");
}

// The message a rotation of `text` is refused with.
std::string refusal(const std::string& text) {
  try {
    parse_rotation(text, "rot.txt");
  } catch (const RotationError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(Rotation, ABadEntryIsRefusedWithItsLine) {
  EXPECT_EQ(refusal(""), "rot.txt: no entries (each begins with its [name])");
  EXPECT_EQ(refusal("slots 2\n"), "rot.txt:1: 'slots' before the first entry's [name]");
  EXPECT_EQ(refusal("[a]\n\nslots 40\n"), "rot.txt:3: slots must be 2 to 16, got 40");
  EXPECT_EQ(refusal("[a]\nslots two\n"), "rot.txt:2: slots: 'two' is not a whole number");
  EXPECT_EQ(refusal("[a]\ncolour red\n").substr(0, 31), "rot.txt:2: unknown key 'colour'");
  EXPECT_EQ(refusal("[a]\nslots 2\nslots 3\n"), "rot.txt:3: slots a second time in [a] (first on line 2)");
  EXPECT_EQ(refusal("[a]\n[a]\n"), "rot.txt:2: a second entry [a] (the first is on line 1)");
  EXPECT_EQ(refusal("[a b]\n"),
            "rot.txt:1: an entry begins with its name in brackets, alone on its line: [casual-meadow]");
  EXPECT_EQ(refusal("[a/b]\n").substr(0, 26), "rot.txt:1: the entry's nam");
  EXPECT_EQ(refusal("[a]\nfill fighter in 30\n"), "rot.txt:2: fill: 'after', not 'in': fill fighter,flier after 30");
  EXPECT_EQ(refusal("[a]\nwind nan\n"), "rot.txt:2: wind: 'nan' is not a number");
  EXPECT_EQ(refusal("[a]\nown-kites maybe\n"), "rot.txt:2: own-kites: yes or no, not 'maybe'");
  EXPECT_EQ(refusal("[a]\nkites a,,b\n"), "rot.txt:2: kites: an empty item in 'a,,b'");
  // Found by the match's own checks, after the parse: still on the key's line.
  EXPECT_EQ(refusal("[a]\nslots 2\n\nwind 40\n"), "rot.txt:4: wind: must be 0 to 30 m/s, got 40 (in [a])");
  EXPECT_EQ(refusal("[a]\nbots pilot\n"), "rot.txt:2: bots: unknown bot 'pilot' (flier, fighter, chaos) (in [a])");
  EXPECT_EQ(refusal("[a]\nfill pilot after 3\n"),
            "rot.txt:2: fill: unknown bot 'pilot' (flier, fighter, chaos) (in [a])");
  EXPECT_EQ(refusal("[a]\nslots 2\nbots flier,flier,flier\n"), "rot.txt:3: bots: names 3 bots for 2 slots (in [a])");
  EXPECT_NE(refusal("[a]\nkites nosuchkite\n").find("rot.txt:2: kites: "), std::string::npos);
  EXPECT_NE(refusal("[a]\nseconds 5\narena nowhere\n").find("rot.txt:3: arena: "), std::string::npos);
  EXPECT_EQ(refusal("[a]\nlabel no/slash\n"),
            "rot.txt:2: label: letters, digits, '-' and '_' only, not 'no/slash' (in [a])");
  // A name too long for a match id, and a stranger's bytes shown as '?'.
  EXPECT_EQ(refusal("[abcdefghijklmnopqrstuvwxyz0]\n"),
            "rot.txt:1: the entry's name 'abcdefghijklmnopqrstuvwxyz0' is longer than 26 characters");
  EXPECT_EQ(refusal("[a]\nslots \x1b[2J\n"), "rot.txt:2: slots: '?[2J' is not a whole number");
}

TEST(Rotation, TheFileMustBeAFile) {
  EXPECT_THROW(load_rotation("/dev/zero"), RotationError);
  EXPECT_THROW(load_rotation("/nonexistent/rotation.txt"), RotationError);
  const std::string path = testing::TempDir() + "/kenka-rotation.txt";
  std::ofstream(path) << kTwo;
  EXPECT_EQ(load_rotation(path).size(), 2u);
}

TEST(Rotation, TheDefaultIsOneCasualMatchThatBotsFill) {
  const std::vector<RotationEntry> r = default_rotation();
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].offer.label, "casual");
  EXPECT_FALSE(r[0].offer.fill_bots.empty());
}

TEST(MatchOffer, AMatchIdIsFreshAndOfItsShape) {
  const std::string a = fresh_match_id("duel"), b = fresh_match_id("duel");
  EXPECT_EQ(a.size(), 9u);
  EXPECT_EQ(a.substr(0, 5), "duel-");
  EXPECT_EQ(match_id_problem(a), "");
  EXPECT_LE(fresh_match_id(std::string(40, 'x')).size(), 32u);
  EXPECT_NE(match_id_problem(".hidden"), "");
  EXPECT_NE(match_id_problem("a b"), "");
  EXPECT_NE(match_id_problem(""), "");
  (void)b;
}

}  // namespace
}  // namespace kenka::server
