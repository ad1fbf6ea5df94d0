#include "io/regular_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace kenka::detail {

const char* file_type_name(unsigned mode) {
  switch (mode & S_IFMT) {
    case S_IFREG:
      return "a regular file";
    case S_IFDIR:
      return "a folder";
    case S_IFCHR:
      return "a character device";
    case S_IFBLK:
      return "a block device";
    case S_IFIFO:
      return "a FIFO";
    case S_IFSOCK:
      return "a socket";
    case S_IFLNK:
      return "a symbolic link";
    default:
      return "not a regular file";
  }
}

namespace {

std::string mib(std::size_t bytes) {
  return std::to_string(bytes >> 20) + " MiB";
}

}  // namespace

int open_regular_file(const std::string& path, const char* kind, std::uint64_t& size_bytes, std::string& error) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    error = path + ": cannot open file (" + std::strerror(errno) + ")";
    return -1;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    error = path + ": cannot read file (" + std::strerror(errno) + ")";
  } else if (!S_ISREG(st.st_mode)) {
    error = path + ": " + file_type_name(st.st_mode) + ", not " + kind;
  } else {
    size_bytes = static_cast<std::uint64_t>(st.st_size);
    return fd;
  }
  ::close(fd);
  return -1;
}

FileBytes read_regular_file(const std::string& path, std::size_t max_bytes, const char* kind) {
  FileBytes out;
  std::uint64_t size = 0;
  const int fd = open_regular_file(path, kind, size, out.error);
  if (fd < 0) return out;
  if (max_bytes != 0 && size > max_bytes) {
    out.error = path + ": " + std::to_string(size) + " bytes, more than the " + mib(max_bytes) + " " + kind + " may be";
  } else {
    // Read to the end, not to st_size: a file that grows while it is read is still capped.
    out.bytes.reserve(static_cast<std::size_t>(size));
    char buf[1 << 16];
    for (;;) {
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
      if (n < 0) {
        out.error = path + ": read error (" + std::strerror(errno) + ")";
        break;
      }
      if (n == 0) break;
      out.bytes.append(buf, static_cast<std::size_t>(n));
      if (max_bytes != 0 && out.bytes.size() > max_bytes) {
        out.error = path + ": more than the " + mib(max_bytes) + " " + kind + " may be";
        break;
      }
    }
  }
  ::close(fd);
  if (!out.error.empty()) out.bytes.clear();
  return out;
}

}  // namespace kenka::detail
