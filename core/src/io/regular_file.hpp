// Reading a file that must be a file: a path that names a device, a FIFO, a folder or a socket
// is refused before a byte is read (/dev/zero would otherwise be read until memory runs out,
// and a FIFO would block the open), and so is a file larger than its kind may be. Links are
// followed: an asset folder of links to shared designs is ordinary.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace kenka::detail {

// Caps by kind (issue #34): the largest of the shipped assets is a few kB; these leave room
// for hand-made ones a thousand times larger and refuse what no design or arena could need.
constexpr std::size_t kMaxKiteFileBytes = 1u << 20;      // 1 MiB
constexpr std::size_t kMaxArenaFileBytes = 1u << 20;     // 1 MiB
constexpr std::size_t kMaxAeroFileBytes = 1u << 20;      // 1 MiB
constexpr std::size_t kMaxTerrainFileBytes = 64u << 20;  // 64 MiB: 16 Mpx of 16-bit PGM and its header

struct FileBytes {
  std::string bytes;
  std::string error;  // empty when read: otherwise "PATH: why", never the file's contents
};

// `kind` names the file in the error ("a kite file"). `max_bytes` of 0: no cap.
FileBytes read_regular_file(const std::string& path, std::size_t max_bytes, const char* kind);

// The file opened for reading (a descriptor, its size in `size_bytes`), or -1 with `error` set,
// under the same rules: for what is read a part at a time (a replay).
int open_regular_file(const std::string& path, const char* kind, std::uint64_t& size_bytes, std::string& error);

// What kind of thing `mode` (st_mode) names, for messages: "a folder", "a character device", ...
const char* file_type_name(unsigned mode);

}  // namespace kenka::detail
