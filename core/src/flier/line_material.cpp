#include "kenka/line_material.hpp"

#include <array>

namespace kenka {

namespace {
constexpr std::array<LineMaterialSpec, 3> kMaterials{{
    {"polyester", 3.1e8, 14.0, 1380.0},
    {"nylon", 2.1e8, 5.0, 1140.0},
    {"dyneema", 5.8e8, 57.0, 975.0},
}};
}  // namespace

const LineMaterialSpec* find_line_material(const std::string& name) {
  for (const auto& m : kMaterials) {
    if (name == m.name) return &m;
  }
  return nullptr;
}

ChainMaterial make_line_material(const LineMaterialSpec& spec, double diameter_m) {
  ChainMaterial m;
  m.drag = ChainDrag::Cylinder;
  m.width_m = diameter_m;
  m.mass_per_m = spec.density_kg_m3 * kPi * 0.25 * diameter_m * diameter_m;
  m.breaking_load_n = spec.breaking_stress_n_m2 * diameter_m * diameter_m;
  m.axial_stiffness_n = spec.stiffness_over_break * m.breaking_load_n;
  return m;
}

ChainMaterial make_tail_material(double width_m, double density_kg_m2) {
  ChainMaterial m;
  m.drag = ChainDrag::Ribbon;
  m.width_m = width_m;
  m.mass_per_m = width_m * density_kg_m2;
  // A paper or plastic ribbon: stretch is the projection's business; the spring only damps.
  m.axial_stiffness_n = 1.0e3;
  m.breaking_load_n = 0.0;
  return m;
}

}  // namespace kenka
