// A stranger's name made safe to print (issue #33, server/player_name.hpp): control characters
// and the replay format's '|' replaced, bytes that are not UTF-8 (RFC 3629) replaced, a name
// of any script kept, cut only at a character's boundary.
#include "server/player_name.hpp"

#include <gtest/gtest.h>

namespace kenka::server {
namespace {

TEST(PlayerName, PrintableNamesStayAsTheyAre) {
  EXPECT_EQ(sanitise_name("alice").name, "alice");
  EXPECT_FALSE(sanitise_name("alice").changed);
  EXPECT_EQ(sanitise_name("喧嘩凧").name, "喧嘩凧");  // three 3-byte characters
  EXPECT_FALSE(sanitise_name("喧嘩凧").changed);
}

TEST(PlayerName, ControlsSeparatorsAndBrokenUtf8AreReplaced) {
  EXPECT_EQ(sanitise_name("a\x1b[2Jb").name, "a_[2Jb");  // a terminal escape
  EXPECT_EQ(sanitise_name("a|b\nc\x7f").name, "a_b_c_");
  EXPECT_EQ(sanitise_name("a\xc2\x9b"
                          "b")
                .name,
            "a_b");  // C1 control (CSI)
  EXPECT_EQ(sanitise_name("a\xff"
                          "b")
                .name,
            "a?b");  // never UTF-8
  EXPECT_EQ(sanitise_name("a\xc0\xaf"
                          "b")
                .name,
            "a??b");  // an overlong '/'
  EXPECT_EQ(sanitise_name("a\xed\xa0\x80"
                          "b")
                .name,
            "a???b");                                 // a surrogate
  EXPECT_EQ(sanitise_name("a\xe5\x96").name, "a??");  // cut short
  EXPECT_TRUE(sanitise_name("a|b").changed);
}

TEST(PlayerName, SpacesAtTheEndsGoAndAllSpaceIsEmpty) {
  EXPECT_EQ(sanitise_name("  bob  ").name, "bob");
  EXPECT_EQ(sanitise_name("   ").name, "");
  EXPECT_EQ(sanitise_name("").name, "");
}

TEST(PlayerName, ALongNameIsCutAtACharactersBoundary) {
  const std::string ascii(31, 'x');
  const SaneName n = sanitise_name(ascii + "喧", 32);  // 31 + 3 bytes: the character does not fit
  EXPECT_EQ(n.name, ascii);
  EXPECT_TRUE(n.changed);
  EXPECT_EQ(sanitise_name(std::string(1 << 20, 'a'), 32).name.size(), 32u);  // a megabyte
}

}  // namespace
}  // namespace kenka::server
