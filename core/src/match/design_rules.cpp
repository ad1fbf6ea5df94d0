#include "kenka/design_rules.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "kenka/asset_error.hpp"
#include "kenka/kite_model.hpp"

namespace kenka {

std::string design_problem(const KiteDesign& d, const DesignLimits& limits) {
  char b[200];
  if (d.outline.size() > limits.max_outline_points) {
    std::snprintf(b, sizeof b, "an outline of %zu points; a match allows at most %zu", d.outline.size(),
                  limits.max_outline_points);
    return b;
  }
  Vec2 lo = Vec2::Constant(1e300), hi = Vec2::Constant(-1e300);
  for (const Vec2& p : d.outline) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double size = (hi - lo).maxCoeff();
  if (!(size <= limits.max_size_m)) {
    std::snprintf(b, sizeof b, "%.2f m %s; a match allows at most %g m", size,
                  (hi - lo).x() >= (hi - lo).y() ? "across" : "tall", limits.max_size_m);
    return b;
  }
  double mass = 0.0;
  try {
    mass = build_kite_model(d).mass_kg;
  } catch (const AssetError& e) {
    return e.what();
  }
  for (const TailSpec& t : d.tails) mass += t.length_m * t.width_m * t.density_kg_m2;
  if (!(mass <= limits.max_mass_kg)) {
    std::snprintf(b, sizeof b, "%.2f kg with its spars and tails; a match allows at most %g kg", mass,
                  limits.max_mass_kg);
    return b;
  }
  return "";
}

bool png_size(const std::string& png, std::uint32_t& width_px, std::uint32_t& height_px) {
  // The signature, then the first chunk, which must be IHDR of 13 bytes: width and height are
  // its first two big-endian u32s (PNG 2nd edition, sections 5.2, 5.3 and 11.2.2).
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  const auto* u = reinterpret_cast<const unsigned char*>(png.data());
  if (png.size() < 33 || !std::equal(kSignature, kSignature + 8, u) || std::memcmp(u + 12, "IHDR", 4) != 0)
    return false;
  const auto be32 = [&](std::size_t at) {
    return (std::uint32_t{u[at]} << 24) | (std::uint32_t{u[at + 1]} << 16) | (std::uint32_t{u[at + 2]} << 8) |
           u[at + 3];
  };
  if (be32(8) != 13) return false;
  width_px = be32(16);
  height_px = be32(20);
  return true;
}

std::string texture_problem(const std::string& png, const TextureLimits& limits) {
  char b[200];
  if (png.size() > limits.max_bytes) {
    std::snprintf(b, sizeof b, "a picture of %.2f MB; a match allows at most %.2g MB", png.size() / 1e6,
                  limits.max_bytes / 1e6);
    return b;
  }
  std::uint32_t w = 0, h = 0;
  if (!png_size(png, w, h)) return "not a PNG picture";
  if (w == 0 || h == 0) return "not a PNG picture (its header is broken)";
  if (w > static_cast<std::uint32_t>(limits.max_side_px) || h > static_cast<std::uint32_t>(limits.max_side_px)) {
    std::snprintf(b, sizeof b, "a picture of %u x %u px; a match allows at most %d x %d", w, h, limits.max_side_px,
                  limits.max_side_px);
    return b;
  }
  return "";
}

}  // namespace kenka
