#include "studio/picture_header.hpp"

namespace kenka::studio {

namespace {

std::uint32_t be32(const std::vector<unsigned char>& b, std::size_t i) {
  return (std::uint32_t{b[i]} << 24) | (std::uint32_t{b[i + 1]} << 16) | (std::uint32_t{b[i + 2]} << 8) | b[i + 3];
}
std::uint32_t be16(const std::vector<unsigned char>& b, std::size_t i) {
  return (std::uint32_t{b[i]} << 8) | b[i + 1];
}

}  // namespace

std::optional<PictureSize> picture_size(const std::vector<unsigned char>& b) {
  static const unsigned char kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (b.size() >= 24 && std::equal(kPng, kPng + 8, b.begin())) {
    // The first chunk is IHDR: its length, its type, then width and height.
    if (b[12] != 'I' || b[13] != 'H' || b[14] != 'D' || b[15] != 'R') return std::nullopt;
    return PictureSize{be32(b, 16), be32(b, 20), "PNG"};
  }
  if (b.size() >= 4 && b[0] == 0xff && b[1] == 0xd8) {
    // Segments after SOI: a marker (0xff, its code; fill bytes of 0xff may come first), then
    // for most a two-byte length that counts itself. The first start-of-frame (SOF0-SOF15 but
    // DHT 0xc4, JPG 0xc8 and DAC 0xcc) gives the precision, the height, the width.
    std::size_t i = 2;
    while (i + 1 < b.size()) {
      if (b[i] != 0xff) return std::nullopt;
      std::size_t m = i + 1;
      while (m < b.size() && b[m] == 0xff) ++m;
      if (m >= b.size()) return std::nullopt;
      const unsigned char code = b[m];
      i = m + 1;
      if (code == 0x01 || (code >= 0xd0 && code <= 0xd8)) continue;  // no length
      if (code == 0xd9 || code == 0xda) return std::nullopt;         // the end, or the scan, before a frame
      if (i + 2 > b.size()) return std::nullopt;
      const std::size_t len = be16(b, i);
      if (len < 2) return std::nullopt;
      if (code >= 0xc0 && code <= 0xcf && code != 0xc4 && code != 0xc8 && code != 0xcc) {
        if (len < 7 || i + 7 > b.size()) return std::nullopt;
        return PictureSize{be16(b, i + 5), be16(b, i + 3), "JPEG"};
      }
      i += len;
    }
  }
  return std::nullopt;
}

}  // namespace kenka::studio
