// Spar sections by sail area, the table in assets/kites/README.md ("Spars by sail area"): read
// off the shipped designs, whose sections bow a few centimetres at a typical pull, and extended
// one row for larger kites. Bamboo throughout (E 13 GPa, 670 kg/m^3: the physics notes).
#pragma once

namespace kenka::studio {

struct SparSection {
  double width_m, thickness_m;
};
struct SparSizes {
  SparSection spine, cross;
};

constexpr double kBambooYoungs_pa = 13e9;
constexpr double kBambooDensity_kg_m3 = 670.0;

// The row of the table for a sail of area_m2.
SparSizes spar_sizes(double area_m2);

}  // namespace kenka::studio
