// Terrain from a file: a greyscale PGM image (Netpbm, binary P5 or plain P2, 8 or 16 bits) laid
// over the arena's footprint, black at 0 m and white at the height given in the arena file. Row
// 0 of the image is the arena's far edge (y = its size), as in a map; pixel centres are sample
// points, read bilinearly between them and held at the edges.
#pragma once

#include <string>
#include <vector>

#include "kenka/math.hpp"

namespace kenka {

struct HeightMap {
  int width = 0, height = 0;     // pixels
  std::vector<float> height_m;   // width * height, row 0 at y = extent.y()
  Vec2 extent_m = Vec2::Zero();  // the footprint it covers, from (0, 0)

  bool empty() const { return height_m.empty(); }
  double at(const Vec2& p_m) const;  // 0 where empty
};

// Reads `path`; grey g of maxval M becomes g / M * top_m metres. Throws AssetError naming the
// file and the problem (not a PGM, truncated, too large, ...).
HeightMap load_height_map(const std::string& path, double top_m, const Vec2& extent_m);
HeightMap parse_height_map(const std::string& bytes, const std::string& source, double top_m, const Vec2& extent_m);

}  // namespace kenka
