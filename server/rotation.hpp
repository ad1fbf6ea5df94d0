// kenka serve's rotation (issue #36): the matches a server offers, one entry after another and
// round again. The format is docs/operations.md's "The rotation file"; each entry is checked
// whole at start (its arena and kites loaded, every value in range), and a bad one is refused
// with its file and line.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "server/match_offer.hpp"

namespace kenka::server {

// "FILE:LINE: why"
class RotationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RotationEntry {
  std::string name;  // [name]: the start of its matches' ids (name-3f2a)
  int line = 0;      // of its [name]
  MatchOffer offer;
  std::map<std::string, int> key_lines;  // each key's line, for errors found after the parse
};

// The entries of a rotation's text, each checked by offer_config (so that a server never
// starts with an entry it cannot play). `source` names it in errors.
std::vector<RotationEntry> parse_rotation(const std::string& text, const std::string& source);
// Reads `path` (a regular file of at most 1 MiB) and parses it.
std::vector<RotationEntry> load_rotation(const std::string& path);
// The rotation of a server given none: one casual entry of `slots` on the meadow, whose free
// slots fighters and fliers take after `fill_after_s`.
std::vector<RotationEntry> default_rotation();

}  // namespace kenka::server
