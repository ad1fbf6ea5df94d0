// Height maps (issue #34): parse_height_map on a PGM file's bytes (binary P5 or plain P2, 8 or
// 16 bits; height_map.hpp), laid over valley.arena's footprint (320 m x 200 m, white at 30 m),
// then HeightMap::at, bilinear between the pixels, at points inside, on and beyond the edges.
// An AssetError is the file refused, a correct outcome; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "kenka/asset_error.hpp"
#include "kenka/height_map.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const kenka::Vec2 extent(320.0, 200.0);
    const kenka::HeightMap m =
        kenka::parse_height_map(std::string(reinterpret_cast<const char*>(data), size), "fuzz.pgm", 30.0, extent);
    volatile double h = 0.0;
    for (double u : {-1.0, 0.0, 0.001, 0.37, 0.5, 0.999, 1.0, 2.0})
      for (double v : {-1.0, 0.0, 0.5, 1.0, 2.0}) h = h + m.at(kenka::Vec2(u * extent.x(), v * extent.y()));
    kenka::fuzz::note("height map " + std::to_string(m.width) + " x " + std::to_string(m.height) + " read");
  } catch (const kenka::AssetError& e) {
    kenka::fuzz::note(std::string("height map refused: ") + e.what());
  }
  return 0;
}
