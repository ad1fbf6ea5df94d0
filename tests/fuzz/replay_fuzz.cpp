// The replay reader (issue #34): parse_replay on the file's bytes, then every chunk again through
// ReplayReader, decoding inputs and keyframes (version 2's zstd frames and deltas), every
// keyframe through deserialize_state (and the state hash over what came back) and the header's config through
// config_from_text, as `kenka replay verify`, `seek` and `render` read a shared file. Each input
// is read twice: as it is, and with every chunk's checksum fixed up, as an attacker who edits
// a replay fixes them (else a mutated chunk never gets past its checksum). A ReplayError or an
// AssetError is the file refused, a correct outcome; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "kenka/asset_error.hpp"
#include "kenka/replay.hpp"
#include "kenka/world.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

void read(const std::string& bytes) {
  kenka::Replay r;
  try {
    r = kenka::parse_replay(bytes, "fuzz.kenkarpl");
  } catch (const kenka::ReplayError& e) {
    kenka::fuzz::note(std::string("replay refused: ") + e.what());
    return;
  }
  kenka::fuzz::note("replay read: " + std::to_string(r.chunks) + " chunks, " + std::to_string(r.keyframes.size()) +
                    " keyframes");
  try {
    kenka::ReplayReader reader(r);
    kenka::ReplayChunk c;
    while (reader.next(c)) {
      if (c.kind != kenka::ReplayChunk::Kind::Keyframe) continue;
      try {
        const kenka::State s = kenka::deserialize_state(c.state, "fuzz.kenkarpl keyframe");
        volatile std::uint64_t h = kenka::state_hash(s);
        (void)h;
        kenka::fuzz::note("keyframe " + std::to_string(c.tick) + " read");
      } catch (const kenka::ReplayError& e) {
        kenka::fuzz::note(std::string("keyframe refused: ") + e.what());
      }
    }
  } catch (const kenka::ReplayError& e) {
    kenka::fuzz::note(std::string("replay refused on decoding: ") + e.what());
  }
  try {
    std::string arena_ref;
    (void)kenka::config_from_text(r.config_text, "fuzz.kenkarpl", arena_ref);
    kenka::fuzz::note("config read");
  } catch (const kenka::ReplayError& e) {
    kenka::fuzz::note(std::string("config refused: ") + e.what());
  } catch (const kenka::AssetError& e) {
    kenka::fuzz::note(std::string("config refused: ") + e.what());
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  kenka::fuzz::use_source_assets();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  read(bytes);
  const std::string fixed = kenka::fuzz::fix_replay_checksums(bytes);
  if (fixed != bytes) read(fixed);
  return 0;
}
