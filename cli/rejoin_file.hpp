// What `kenka join` keeps so that its player can take its kite back (issue #33): the match, the
// player, the host's key and this client's identity key, in the user's state directory
// ($XDG_STATE_HOME/kenka/, else ~/.local/state/kenka/), one file a match, mode 0600, written
// atomically. `kenka join --rejoin MATCH` reads it back; a file that others can read, or that is
// malformed, is refused with a message that names it.
#pragma once

#include <cstdint>
#include <string>

#include "protocol/keys.hpp"

namespace kenka::cli {

struct RejoinRecord {
  std::string match, name, host_key;  // host_key: its fingerprint
  int player = -1;
  std::uint64_t incarnation = 0;
  net::SigningKey identity;
};

// The folder, made (0700) where missing. Throws std::runtime_error where there is none to use.
std::string state_dir();
// The file for `match` (a match id of letters, digits, '.', '_' and '-').
std::string rejoin_path(const std::string& match);
void save_rejoin(const RejoinRecord& r);
// Throws std::runtime_error naming the file and what is wrong with it.
RejoinRecord load_rejoin(const std::string& match);

}  // namespace kenka::cli
