#include "cli/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "kenka/output_file.hpp"

namespace kenka::cli {

namespace {

// A FIFO or standard output: written as a stream, there is nothing to replace.
void write_stream(const std::string& path, std::FILE* f, const std::string& contents) {
  const bool ok = std::fwrite(contents.data(), 1, contents.size(), f) == contents.size() && std::fflush(f) == 0;
  if (!ok) throw std::runtime_error(path + ": write failed (" + std::strerror(errno) + ")");
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& contents, unsigned mode) {
  std::string why;
  switch (output_target(path, why)) {
    case OutputTarget::Refused:
      throw std::runtime_error(why);
    case OutputTarget::Stdout:
      write_stream("standard output", stdout, contents);
      return;
    case OutputTarget::Fifo: {
      std::FILE* f = std::fopen(path.c_str(), "wb");
      if (f == nullptr) throw std::runtime_error(path + ": cannot write (" + std::strerror(errno) + ")");
      try {
        write_stream(path, f, contents);
      } catch (...) {
        std::fclose(f);
        throw;
      }
      std::fclose(f);
      return;
    }
    case OutputTarget::New:
    case OutputTarget::Regular:
      break;
  }
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  // O_EXCL and O_NOFOLLOW: a link planted at the temporary's name is not written through.
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, static_cast<mode_t>(mode));
  std::FILE* f = fd < 0 ? nullptr : ::fdopen(fd, "wb");
  if (f == nullptr) {
    const int e = errno;
    if (fd >= 0) ::close(fd);
    if (e != EEXIST) std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot write (" + std::strerror(e) + ")");
  }
  const bool ok = std::fwrite(contents.data(), 1, contents.size(), f) == contents.size() && std::fflush(f) == 0 &&
                  ::fsync(::fileno(f)) == 0;
  const int err = errno;
  if (std::fclose(f) != 0 || !ok) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": write failed (" + std::strerror(err) + ")");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename into place (" + std::strerror(e) + ")");
  }
}

}  // namespace kenka::cli
