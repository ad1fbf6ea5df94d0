// A player's name as the host keeps it (issue #33): what a stranger sent, made safe to print in
// a terminal, a log, the replay's config line and the page. Control characters and the replay
// format's field separator '|' become '_', bytes that are not UTF-8 become '?', spaces at either
// end go, and it is cut (at a character's boundary) to `max_bytes`.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace kenka::server {

struct SaneName {
  std::string name;
  bool changed = false;  // the sanitising changed something
};

SaneName sanitise_name(std::string_view raw, std::size_t max_bytes = 32);

}  // namespace kenka::server
