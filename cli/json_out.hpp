// The commands' --json output: one JSON object a line, written with nlohmann-json so that names
// and paths are escaped and numbers are numbers (NaN becomes null), its fields in the order given.
#pragma once

#include <cstdint>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace kenka::cli {

using Json = nlohmann::ordered_json;

// A state hash as the commands print it: 16 hex digits.
inline std::string hex16(std::uint64_t v) {
  char s[17];
  std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(v));
  return s;
}

// The object on stdout, on a line of its own. Invalid UTF-8 in a name is replaced, not thrown on.
inline void print_json(const Json& j) {
  std::printf("%s\n", j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
}

}  // namespace kenka::cli
