// A picture's size from its header, before anything is decoded (issue #35: a 40-megapixel cap
// that a crafted file cannot get past by making the decoder allocate first). PNG's IHDR (the
// PNG specification, 11.2.2) and JPEG's start-of-frame segment (ITU-T T.81, B.2.2).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace kenka::studio {

struct PictureSize {
  std::uint32_t width = 0, height = 0;
  std::string format;  // "PNG" or "JPEG"
};

// The size a PNG or JPEG says it has; nothing for anything else or a header cut short.
std::optional<PictureSize> picture_size(const std::vector<unsigned char>& bytes);

}  // namespace kenka::studio
