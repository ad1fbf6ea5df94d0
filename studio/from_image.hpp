// A kite design from a drawing or a photo (issue #35, `kenka kite from-image`): the sail found in
// the picture with OpenCV, its outer contour simplified to a polygon in metres, spars placed and
// sized by the kite maker's rule (spar_rule.hpp), and the picture kept as the sail's texture.
#pragma once

#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "kenka/kite_design.hpp"

namespace kenka::studio {

// A picture that cannot become a kite: one line naming the problem, for exit 2.
class FromImageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class SparRule { Auto, Cross, None };

struct FromImageOptions {
  double height_m = 1.2;  // the kite's height, bottom to top of the sail
  std::string name;       // the design's name (the CLI's default: the picture's file stem)
  SparRule spars = SparRule::Auto;
  int tails = 0;              // ribbon tails hung from the bottom edge
  double tolerance_cm = 1.0;  // how far the polygon may stray from the contour, at --height
  std::size_t max_vertices = 64;
  std::string texture_name;  // the texture record's file name ("" writes none)
};

struct FromImageResult {
  KiteDesign design;
  std::string kite_text;   // the .kite file, ready to write
  cv::Mat texture;         // BGRA, the picture cropped to the outline's box, alpha = the sail
  std::string sail_from;   // "the alpha channel" or "the colour threshold"
  bool symmetric = false;  // mirror-symmetric about a vertical axis
  double symmetry = 0.0;   // intersection over union of the sail and its mirror image
  double area_m2 = 0.0;
  double width_m = 0.0;
  double tolerance_cm = 0.0;  // the tolerance used (raised where 64 vertices needed it)
};

// Megapixels beyond which a picture is refused before it is decoded (issue #35).
constexpr double kMaxMegapixels = 40.0;

// Decodes a picture's bytes (PNG or JPEG): at most 40 megapixels by its header, read before
// anything is decoded, and decoding to the size the header says. `quiet`: libpng and libjpeg say
// what they find wrong on standard error (OpenCV gives them no handler of their own), which a
// command that promises one line of error must not let through; quiet silences standard error
// while they run (the process's, so only where no other thread writes there). Throws
// FromImageError naming `source`.
cv::Mat decode_picture(const std::vector<unsigned char>& bytes, const std::string& source, bool quiet = false);
// Reads a picture file: a regular file of at most 256 MiB, then decode_picture.
cv::Mat read_picture(const std::string& path, bool quiet = false);

// The design from a decoded picture (8-bit, 1, 3 or 4 channels). Throws FromImageError for a
// blank or uniform picture, no closed region, a sail that touches the border, a sail with a
// hole through it, or an outline the design loader refuses.
FromImageResult kite_from_image(const cv::Mat& picture, const FromImageOptions& options,
                                const std::string& source = "the picture");

}  // namespace kenka::studio
