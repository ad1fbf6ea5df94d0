// Arenas (issue #34): parse_arena on an .arena file's text (assets/arenas/README.md), named as
// if it lay in assets/arenas/ so that a `terrain valley.pgm` line loads the real height map;
// then the ground height at a few points and, for an arena of at most kMaxGridCells wind cells,
// build_arena_grid (the wind grid the match builds from it; larger ones are left out to keep
// the runs fast: the parser itself allows 4 million). An AssetError is the arena refused, a
// correct outcome; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "kenka/arena.hpp"
#include "kenka/asset_error.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {
constexpr double kMaxGridCells = 262144;  // 64^3
std::string source;
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  kenka::fuzz::use_source_assets();
  source = kenka::fuzz::assets() + "/arenas/fuzz.arena";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const kenka::Arena a = kenka::parse_arena(std::string(reinterpret_cast<const char*>(data), size), source);
    volatile double h = 0.0;
    for (double u : {-0.5, 0.0, 0.25, 0.5, 1.0, 1.5})
      h = h + a.ground_height_m(kenka::Vec2(u * a.size_m.x(), (1.0 - u) * a.size_m.y()));
    const kenka::Vec3 cells = a.size_m / a.cell_m;
    if (cells.prod() <= kMaxGridCells) {
      const kenka::WindGridModel g = kenka::build_arena_grid(a);
      (void)g;
      kenka::fuzz::note("arena read, its grid built");
    } else {
      kenka::fuzz::note("arena read (too many cells to build its grid here)");
    }
  } catch (const kenka::AssetError& e) {
    kenka::fuzz::note(std::string("arena refused: ") + e.what());
  }
  return 0;
}
