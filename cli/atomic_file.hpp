// Writes a file atomically: to a temporary beside it, then rename(2), so a reader never sees
// half a file and a failed write leaves the old one in place. A FIFO is written directly and
// "-" is standard output; a link, a device, a folder or a socket is refused
// (kenka/output_file.hpp).
#pragma once

#include <string>

namespace kenka::cli {

// Throws std::runtime_error naming the path and the reason. `mode`: the new file's permissions
// (less the umask); 0600 for a secret, which is never readable by others, not even briefly.
void write_file_atomically(const std::string& path, const std::string& contents, unsigned mode = 0666);

}  // namespace kenka::cli
