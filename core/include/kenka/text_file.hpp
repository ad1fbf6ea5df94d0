// Reading a text file that must be a file (issue #34's rules, for the modules beyond the core:
// kenka serve's rotation): a device, a FIFO, a folder or a file over its cap is refused before
// a byte of it is read.
#pragma once

#include <cstddef>
#include <string>

namespace kenka {

// The file's bytes; throws AssetError "PATH: why" (never quoting the file) where `path` is not a
// regular file of at most `max_bytes`. `kind` names it in the error ("a rotation file").
std::string read_text_file(const std::string& path, std::size_t max_bytes, const char* kind);

}  // namespace kenka
