// Inputs that must be files (issue #34): a device, a FIFO or a folder is refused before a byte
// is read, and a file larger than its kind may be is refused; the error names the path and what
// it is, never the contents.
#include "io/regular_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace kenka::detail {
namespace {

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("kenka-test-" + name + "-" + std::to_string(::getpid()))).string();
}

TEST(RegularFile, AFileIsReadWhole) {
  const std::string path = temp("plain");
  std::ofstream(path) << "name x\n";
  const FileBytes f = read_regular_file(path, 1024, "a kite file");
  EXPECT_EQ(f.error, "");
  EXPECT_EQ(f.bytes, "name x\n");
  // A link to a file is the file (asset folders of links are ordinary).
  const std::string link = temp("link");
  std::filesystem::create_symlink(path, link);
  EXPECT_EQ(read_regular_file(link, 1024, "a kite file").bytes, "name x\n");
  std::filesystem::remove(link);
  std::filesystem::remove(path);
}

TEST(RegularFile, DevicesFifosAndFoldersAreRefusedUnread) {
  EXPECT_EQ(read_regular_file("/dev/zero", 1 << 20, "a kite file").error,
            "/dev/zero: a character device, not a kite file");
  EXPECT_EQ(read_regular_file("/tmp", 1 << 20, "an arena file").error, "/tmp: a folder, not an arena file");
  const std::string fifo = temp("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // With no writer, an open without O_NONBLOCK would wait for ever: this returns at once.
  EXPECT_EQ(read_regular_file(fifo, 1 << 20, "a replay").error, fifo + ": a FIFO, not a replay");
  std::filesystem::remove(fifo);
  EXPECT_NE(read_regular_file(temp("missing"), 1 << 20, "a replay").error.find("cannot open file (No such file"),
            std::string::npos);
}

TEST(RegularFile, AFileLargerThanItsKindMayBeIsRefused) {
  const std::string path = temp("large");
  std::ofstream(path) << std::string(3u << 20, 'x');
  const FileBytes f = read_regular_file(path, kMaxKiteFileBytes, "a kite file");
  EXPECT_EQ(f.error, path + ": 3145728 bytes, more than the 1 MiB a kite file may be");
  EXPECT_TRUE(f.bytes.empty());
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace kenka::detail
