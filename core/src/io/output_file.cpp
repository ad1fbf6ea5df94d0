#include "kenka/output_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

#include "io/regular_file.hpp"

namespace kenka {

OutputTarget output_target(const std::string& path, std::string& why) {
  if (path == "-") return OutputTarget::Stdout;
  struct stat st {};
  // lstat: a link is refused as itself, not judged by what it points at.
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return OutputTarget::New;
    why = path + ": " + std::strerror(errno);
    return OutputTarget::Refused;
  }
  if (S_ISREG(st.st_mode)) return OutputTarget::Regular;
  if (S_ISFIFO(st.st_mode)) return OutputTarget::Fifo;
  why = path + " is " + detail::file_type_name(st.st_mode) +
        ": kenka replaces only regular files (or writes to a FIFO, or to standard output for '-')";
  return OutputTarget::Refused;
}

}  // namespace kenka
