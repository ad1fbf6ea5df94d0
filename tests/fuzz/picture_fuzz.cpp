// Pictures for `kenka kite from-image` (issue #35): decode_picture on a file's bytes (the PNG or
// JPEG header read by studio/picture_header.cpp, then OpenCV's decoders), and where that gives a
// picture, kite_from_image on it: the sail found, the outline simplified, the design checked by
// the core's loader, the texture made. Pictures over a megapixel by their header are left out
// (the fuzzer's time goes to many small ones; the cap itself is a unit test). A FromImageError is
// the picture refused, a correct outcome; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "studio/from_image.hpp"
#include "studio/picture_header.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<unsigned char> bytes(data, data + size);
  const auto header = kenka::studio::picture_size(bytes);
  if (header && static_cast<double>(header->width) * header->height > 1e6) return 0;
  try {
    const cv::Mat picture = kenka::studio::decode_picture(bytes, "fuzz.png", /*quiet=*/true);
    kenka::studio::FromImageOptions opt;
    opt.texture_name = "fuzz.png";
    opt.tails = static_cast<int>(size % 3);
    const kenka::studio::FromImageResult r = kenka::studio::kite_from_image(picture, opt, "fuzz.png");
    kenka::fuzz::note("picture made a kite of " + std::to_string(r.design.outline.size()) + " points");
  } catch (const kenka::studio::FromImageError& e) {
    kenka::fuzz::note(std::string("picture refused: ") + e.what());
  }
  return 0;
}
