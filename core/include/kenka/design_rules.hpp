// What a hosted match allows of a kite (issue #35): a design shared by someone else must load
// (kite_design.hpp's bounds already hold every number to something a kite can be) and must also
// be fair to fly against: no larger, heavier or more detailed than the game allows.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "kenka/kite_design.hpp"

namespace kenka {

// The game's limits, not the physics': the issue's, chosen above every shipped design (the
// rokkaku, 1.8 m and 0.2 kg, is the largest) and the kites of a fight (a battle rokkaku is
// 1.8 m; an edo-dako can be far larger, but not over a crowded field).
struct DesignLimits {
  double max_size_m = 3.0;              // the outline's larger side
  double max_mass_kg = 1.0;             // sail, spars and tails
  std::size_t max_outline_points = 64;  // what `kenka kite from-image` makes at most
};

// "" when the design is within the limits; else one line saying which it breaks, with its
// figure and the limit ("3.40 m across; a match allows at most 3 m").
std::string design_problem(const KiteDesign& design, const DesignLimits& limits = {});

// A sail's picture carried with the match (PNG bytes): the limits. 1024 px a side is
// twice the renderer's 512-px layers (client/render/renderer.cpp), so that nothing drawn is lost;
// the shipped pictures are 80 to 100 kB at about 900 px.
struct TextureLimits {
  std::size_t max_bytes = 1'000'000;  // 1 MB
  int max_side_px = 1024;
};

// "" when `png` is a PNG (its signature and IHDR, W3C PNG 2nd edition, sections 5.2 and 11.2.2)
// within the limits; else one line ("1.4 MB; a match allows at most 1 MB", "2048 x 512 px; ...",
// "not a PNG picture"). The pixels are not decoded here: the renderer's decoder does that, and a
// picture that fails there is drawn as washi.
std::string texture_problem(const std::string& png, const TextureLimits& limits = {});
// A PNG's size from its signature and IHDR; false where `png` has neither.
bool png_size(const std::string& png, std::uint32_t& width_px, std::uint32_t& height_px);

}  // namespace kenka
