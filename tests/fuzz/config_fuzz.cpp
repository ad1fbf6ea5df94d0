// The match config as text (issue #34): config_from_text, as a replay's header and a host's
// announcement are read (docs/replay-format.md, "The config"). It names its arena and kites;
// they are found in the source tree's assets. A ReplayError (or an AssetError from an asset it
// names) is the config refused, a correct outcome; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "kenka/asset_error.hpp"
#include "kenka/replay.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  kenka::fuzz::use_source_assets();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    std::string arena_ref;
    (void)kenka::config_from_text(std::string(reinterpret_cast<const char*>(data), size), "fuzz config", arena_ref);
    kenka::fuzz::note("config read");
  } catch (const kenka::ReplayError& e) {
    kenka::fuzz::note(std::string("config refused: ") + e.what());
  } catch (const kenka::AssetError& e) {
    kenka::fuzz::note(std::string("config refused: ") + e.what());
  }
  return 0;
}
