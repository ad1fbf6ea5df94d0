// Where outputs may go (issue #34): a new or regular file (replaced atomically by the writer),
// a FIFO (written directly), "-"; a link, a device or a folder is refused, named for what it is.
#include "kenka/output_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace kenka {
namespace {

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("kenka-test-" + name + "-" + std::to_string(::getpid()))).string();
}

TEST(OutputFile, EachKindOfPathIsToldApart) {
  std::string why;
  const std::string file = temp("out"), link = temp("out-link"), fifo = temp("out-fifo");
  EXPECT_EQ(output_target(file, why), OutputTarget::New);
  std::ofstream(file) << "old";
  EXPECT_EQ(output_target(file, why), OutputTarget::Regular);
  EXPECT_EQ(output_target("-", why), OutputTarget::Stdout);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(output_target(fifo, why), OutputTarget::Fifo);
  std::filesystem::create_symlink(file, link);
  EXPECT_EQ(output_target(link, why), OutputTarget::Refused);  // a link to a regular file too
  EXPECT_EQ(why, link +
                     " is a symbolic link: kenka replaces only regular files (or writes to a FIFO, or to "
                     "standard output for '-')");
  EXPECT_EQ(output_target("/dev/full", why), OutputTarget::Refused);
  EXPECT_NE(why.find("/dev/full is a character device"), std::string::npos) << why;
  EXPECT_EQ(output_target("/tmp", why), OutputTarget::Refused);
  EXPECT_NE(why.find("a folder"), std::string::npos) << why;
  for (const auto& p : {file, link, fifo}) std::filesystem::remove(p);
}

}  // namespace
}  // namespace kenka
