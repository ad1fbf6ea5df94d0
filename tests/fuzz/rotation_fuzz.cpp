// kenka serve's rotation file (issue #36, server/rotation.cpp): parse_rotation on any text,
// which checks every entry whole (offer_config loads its arena and kites). A RotationError
// naming the file and the line is the file refused, a correct outcome; any other exception, a
// crash or a hang is a finding. An entry accepted must make a match config whose slots are in
// range and whose kites are named.
#include <cstddef>
#include <cstdint>
#include <string>

#include "server/rotation.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  kenka::fuzz::use_source_assets();
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto entries = kenka::server::parse_rotation(text, "fuzz.txt");
    for (const auto& e : entries) {
      const kenka::MatchConfig c = kenka::server::offer_config(e.offer);
      if (c.players.size() < 2 || c.players.size() > 16 || e.name.empty() || e.name.size() > 26) __builtin_trap();
      for (const auto& p : c.players)
        if (p.kite.empty()) __builtin_trap();
    }
    kenka::fuzz::note("rotation of " + std::to_string(entries.size()) + " entries");
  } catch (const kenka::server::RotationError& e) {
    const std::string what = e.what();
    if (what.rfind("fuzz.txt", 0) != 0) __builtin_trap();  // every refusal names the file
    kenka::fuzz::note(std::string("refused: ") + e.what());
  }
  return 0;
}
