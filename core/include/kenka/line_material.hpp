// Kite line materials. Figures (indicative, for braided lines) from the project's physics
// notes: breaking load ~ sigma d^2 and axial stiffness E A ~ k x breaking load, with
// polyester sigma 3.1e8 N/m^2, k 14; nylon 2.1e8, 5; Dyneema (UHMWPE) 5.8e8, 57.
// Densities: Dyneema 975 kg/m^3 (notes); polyester (PET) 1380 and nylon 6,6 1140 kg/m^3
// are handbook polymer densities.
#pragma once

#include <string>

#include "kenka/chain.hpp"

namespace kenka {

struct LineMaterialSpec {
  const char* name;
  double breaking_stress_n_m2;  // breaking load / d^2
  double stiffness_over_break;  // E A / breaking load
  double density_kg_m3;
};

// nullptr if `name` is not one of polyester, nylon, dyneema.
const LineMaterialSpec* find_line_material(const std::string& name);

// A solid round line of this material and diameter.
ChainMaterial make_line_material(const LineMaterialSpec& spec, double diameter_m);

// A ribbon tail.
ChainMaterial make_tail_material(double width_m, double density_kg_m2);

}  // namespace kenka
