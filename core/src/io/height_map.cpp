#include "kenka/height_map.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "io/regular_file.hpp"
#include "io/text_file.hpp"
#include "kenka/asset_error.hpp"

namespace kenka {

namespace {

[[noreturn]] void bad(const std::string& source, const std::string& what) {
  throw AssetError(source + ": " + what);
}

// The header's next number: whitespace and '#' comments between tokens (Netpbm's rules).
int header_number(const std::string& b, std::size_t& at, const std::string& source, const char* what) {
  for (;;) {
    while (at < b.size() && std::isspace(static_cast<unsigned char>(b[at]))) ++at;
    if (at < b.size() && b[at] == '#') {
      while (at < b.size() && b[at] != '\n') ++at;
      continue;
    }
    break;
  }
  if (at >= b.size() || !std::isdigit(static_cast<unsigned char>(b[at]))) {
    bad(source, std::string("PGM header: expected the ") + what + " at byte " + std::to_string(at));
  }
  long v = 0;
  while (at < b.size() && std::isdigit(static_cast<unsigned char>(b[at]))) {
    v = v * 10 + (b[at++] - '0');
    if (v > 1000000) bad(source, std::string("PGM header: the ") + what + " is too large");
  }
  return static_cast<int>(v);
}

}  // namespace

HeightMap parse_height_map(const std::string& b, const std::string& source, double top_m, const Vec2& extent_m) {
  if (b.size() < 2 || b[0] != 'P' || (b[1] != '5' && b[1] != '2')) {
    bad(source, "not a PGM image (expected 'P5' or 'P2' at the start)");
  }
  const bool binary = b[1] == '5';
  std::size_t at = 2;
  HeightMap m;
  m.width = header_number(b, at, source, "width");
  m.height = header_number(b, at, source, "height");
  const int maxval = header_number(b, at, source, "maximum grey value");
  if (m.width < 2 || m.height < 2) bad(source, "a height map needs at least 2 x 2 pixels");
  if (static_cast<long>(m.width) * m.height > 16L * 1024 * 1024)
    bad(source, "a height map has at most 16 million pixels");
  if (maxval < 1 || maxval > 65535) bad(source, "the maximum grey value must be 1 to 65535");
  if (!(top_m >= 0.0) || !std::isfinite(top_m)) bad(source, "the height of white must be a finite height >= 0");
  m.extent_m = extent_m;
  m.height_m.resize(static_cast<std::size_t>(m.width) * m.height);
  const double scale = top_m / maxval;
  if (binary) {
    ++at;  // exactly one whitespace byte ends the header
    const int bytes = maxval < 256 ? 1 : 2;
    const std::size_t need = m.height_m.size() * bytes;
    if (b.size() < at + need) {
      bad(source, "truncated: " + std::to_string(need) + " bytes of pixels expected after byte " + std::to_string(at) +
                      ", " + std::to_string(b.size() - std::min(b.size(), at)) + " found");
    }
    for (std::size_t p = 0; p < m.height_m.size(); ++p) {
      const auto* q = reinterpret_cast<const unsigned char*>(b.data() + at + p * bytes);
      const int grey = bytes == 1 ? q[0] : (q[0] << 8) | q[1];  // 16-bit PGM is big-endian
      if (grey > maxval) bad(source, "pixel " + std::to_string(p) + " is above the maximum grey value");
      m.height_m[p] = static_cast<float>(grey * scale);
    }
  } else {
    for (std::size_t p = 0; p < m.height_m.size(); ++p) {
      const int grey = header_number(b, at, source, "next pixel");
      if (grey > maxval) bad(source, "pixel " + std::to_string(p) + " is above the maximum grey value");
      m.height_m[p] = static_cast<float>(grey * scale);
    }
  }
  return m;
}

HeightMap load_height_map(const std::string& path, double top_m, const Vec2& extent_m) {
  return parse_height_map(detail::read_text_file(path, detail::kMaxTerrainFileBytes, "a terrain image"), path, top_m,
                          extent_m);
}

double HeightMap::at(const Vec2& p) const {
  if (empty()) return 0.0;
  // Pixel (c, r) centre at x = (c + 0.5) w, y = extent - (r + 0.5) h.
  const double gx = clamp_coordinate(p.x() / extent_m.x() * width - 0.5, 0.0, width - 1.0);
  const double gy = clamp_coordinate((extent_m.y() - p.y()) / extent_m.y() * height - 0.5, 0.0, height - 1.0);
  const int c = std::min(static_cast<int>(gx), width - 2), r = std::min(static_cast<int>(gy), height - 2);
  const double tx = gx - c, ty = gy - r;
  auto h = [&](int cc, int rr) { return static_cast<double>(height_m[static_cast<std::size_t>(rr) * width + cc]); };
  const double top = h(c, r) + tx * (h(c + 1, r) - h(c, r));
  const double bottom = h(c, r + 1) + tx * (h(c + 1, r + 1) - h(c, r + 1));
  return top + ty * (bottom - top);
}

}  // namespace kenka
