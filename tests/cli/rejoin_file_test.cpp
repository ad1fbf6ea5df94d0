// What `kenka join` keeps for a rejoin (issue #33, cli/rejoin_file.hpp): written 0600 and read
// back to the same key; a file others can read, a planted link, a malformed or foreign one, or a
// match id that would step out of the folder, refused with a message naming the problem.
#include "cli/rejoin_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace kenka::cli {
namespace {

class RejoinFile : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/kenka-rejoin-XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    ::setenv("XDG_STATE_HOME", dir_.c_str(), 1);
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }
  static std::string refusal(const std::string& match) {
    try {
      load_rejoin(match);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }
  std::string dir_;
};

RejoinRecord record() {
  RejoinRecord r;
  r.match = "meadow-1a2b";
  r.name = "alice";
  r.player = 3;
  r.incarnation = 0xfedcba9876543210ull;
  r.identity = net::SigningKey::generate();
  r.host_key = net::fingerprint(net::SigningKey::generate().public_key);
  return r;
}

TEST_F(RejoinFile, WrittenPrivateAndReadBack) {
  const RejoinRecord r = record();
  save_rejoin(r);
  struct stat st {};
  ASSERT_EQ(::stat(rejoin_path(r.match).c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const RejoinRecord back = load_rejoin(r.match);
  EXPECT_EQ(back.player, 3);
  EXPECT_EQ(back.name, "alice");
  EXPECT_EQ(back.incarnation, r.incarnation);
  EXPECT_EQ(back.host_key, r.host_key);
  EXPECT_EQ(back.identity.public_key, r.identity.public_key);
  EXPECT_EQ(back.identity.secret, r.identity.secret);
}

TEST_F(RejoinFile, MissingOpenOrMalformedFilesAreRefusedByName) {
  EXPECT_NE(refusal("nothing-here").find("is missing"), std::string::npos);
  const RejoinRecord r = record();
  save_rejoin(r);
  const std::string path = rejoin_path(r.match);
  ::chmod(path.c_str(), 0644);
  EXPECT_NE(refusal(r.match).find("others can read it (mode 0644)"), std::string::npos);
  ::chmod(path.c_str(), 0600);
  for (const char* text : {"not json", "{}",
                           "{\"match\":\"meadow-1a2b\",\"player\":3,\"name\":\"a\",\"host_key\":\"x\","
                           "\"incarnation\":\"1\",\"identity_secret\":\"00\"}"}) {
    std::ofstream(path) << text;
    ::chmod(path.c_str(), 0600);
    const std::string why = refusal(r.match);
    EXPECT_NE(why.find(path), std::string::npos) << text;
    EXPECT_NE(why.find("not a rejoin file"), std::string::npos) << why;
  }
  // A secret of the right length that is not a key (its public half is not its seed's).
  std::ofstream(path) << "{\"match\":\"meadow-1a2b\",\"player\":3,\"name\":\"a\",\"host_key\":\"" << r.host_key
                      << "\",\"incarnation\":\"1\",\"identity_secret\":\"" << std::string(128, '1') << "\"}";
  EXPECT_NE(refusal(r.match).find("not an Ed25519 key"), std::string::npos);
}

TEST_F(RejoinFile, ALinkIsNotFollowedAndIdsCannotLeaveTheFolder) {
  const RejoinRecord r = record();
  save_rejoin(r);
  const std::string path = rejoin_path(r.match);
  const std::string target = dir_ + "/elsewhere.json";
  ::rename(path.c_str(), target.c_str());
  ASSERT_EQ(::symlink(target.c_str(), path.c_str()), 0);
  EXPECT_NE(refusal(r.match).find("not a plain file"), std::string::npos);
  for (const char* bad : {"../escape", "a/b", ".hidden", ""}) {
    EXPECT_THROW(rejoin_path(bad), std::runtime_error) << bad;
  }
}

}  // namespace
}  // namespace kenka::cli
