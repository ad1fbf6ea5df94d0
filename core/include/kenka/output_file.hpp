// Where an output goes (issue #34). kenka replaces a regular file atomically (a temporary
// beside it, then rename(2)); it writes a FIFO directly, as a pipe's reader expects; "-" is
// standard output where a command allows it; anything else a path may name (a symbolic link,
// a device, a folder, a socket) it refuses, so that `--record /dev/full` run as root never
// again replaces the device with a regular file, nor `--svg link` the file a link points to.
#pragma once

#include <string>

namespace kenka {

enum class OutputTarget {
  New,      // nothing there yet
  Regular,  // a regular file, replaced atomically
  Fifo,     // a named pipe, written directly
  Stdout,   // "-"
  Refused,  // anything else: `why` says what it is
};

// `why` is set for Refused ("PATH is a symbolic link: kenka replaces only regular files ...").
OutputTarget output_target(const std::string& path, std::string& why);

}  // namespace kenka
