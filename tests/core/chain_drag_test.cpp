// The line's air drag per node against the cross-flow principle (Hoerner, "Fluid-Dynamic
// Drag", 1965, ch. 3: only the flow normal to a cylinder drags, F = 1/2 rho C_D d l |U_n| U_n)
// with White's circular-cylinder C_D (White, "Viscous Fluid Flow", 1991, fig. 1-5: 1.45 at
// Re 100, 1.2 at 300, 1.0 at 1000), linear in log10 Re between those points, evaluated here
// with the library's log10 as a second method beside the drag's own logarithm.
#include "flier/chain_drag.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "kenka/chain.hpp"
#include "kenka/world.hpp"
#include "step/stages.hpp"

namespace kenka::detail {
namespace {

double white_cd(double re) {
  if (re <= 100.0) return 1.45;
  if (re >= 1000.0) return 1.0;
  const double lg = std::log10(re);
  if (lg < std::log10(300.0)) return 1.45 + (lg - 2.0) / (std::log10(300.0) - 2.0) * (1.2 - 1.45);
  return 1.2 + (lg - std::log10(300.0)) / (3.0 - std::log10(300.0)) * (1.0 - 1.2);
}

ChainMaterial line_of_08mm() {
  ChainMaterial line;
  line.drag = ChainDrag::Cylinder;
  line.width_m = 0.8e-3;
  line.mass_per_m = 0.5e-3;
  return line;
}

TEST(ChainDrag, CylinderNodeDragsByTheCrossFlowAtWhitesDragCoefficient) {
  Model model;
  const ChainMaterial line = line_of_08mm();
  // Three nodes along x, 0.5 m apart: node 1's tangent is x and it stands for 0.5 m of line.
  const ChainState c = make_straight_chain(Vec3::Zero(), Vec3(1.0, 0.0, 0.0), 1.0, 2);
  const double rho = model.env.air_density_kg_m3, nu = model.env.air_kinematic_viscosity_m2_s;
  int checked = 0;
  // Normal speeds from Re 50 to 2000, each with a component along the line that must not count.
  for (double re = 50.0; re <= 2000.0; re *= 1.07) {
    const double un = re * nu / line.width_m;
    const Vec3 wind(0.7 * un, 0.6 * un, 0.8 * un);  // |(y, z)| = un
    const NodeDrag d = chain_node_drag(model, line, c, 1, wind);
    const double expected = 0.5 * rho * white_cd(re) * line.width_m * 0.5 * un;
    EXPECT_NEAR(d.normal_coef, expected, 1e-12 * expected) << "Re " << re;
    EXPECT_EQ(d.tangent_coef, 0.0);
    EXPECT_NEAR(std::abs(d.tangent.x()), 1.0, 1e-15);
    ++checked;
  }
  EXPECT_GT(checked, 50);
  // White's points themselves.
  for (double re : {100.0, 300.0, 1000.0}) {
    const double un = re * nu / line.width_m;
    const NodeDrag d = chain_node_drag(model, line, c, 1, Vec3(0.0, 0.0, un));
    EXPECT_NEAR(d.normal_coef / (0.5 * rho * line.width_m * 0.5 * un), white_cd(re), 1e-12);
  }
}

// The line's drag coefficients are worked two nodes at a time where the processor allows
// (chain_drag.cpp): each must be the one-at-a-time formula's to the bit, over Re from 0 to past
// White's range, White's points themselves included.
TEST(ChainDrag, EveryNodeOfALineGetsTheOneNodeFormulasBits) {
  Model model;
  const ChainMaterial line = line_of_08mm();
  const int segments = 60;
  // Along x, so that each node's tangent is x exactly and the flow across it is (0, wy, wz).
  const ChainState c = make_straight_chain(Vec3::Zero(), Vec3(30.0, 0.0, 0.0), 30.0, segments);
  const double nu = model.env.air_kinematic_viscosity_m2_s;
  std::vector<Vec3> wind(c.x.size());
  for (std::size_t j = 0; j < wind.size(); ++j) {
    double re = 50.0 * std::pow(1.07, static_cast<double>(j));  // 50 .. about 2900
    if (j == 7) re = 100.0;
    if (j == 20) re = 300.0;
    if (j == 31) re = 1000.0;
    if (j == 40) re = 0.0;
    const double un = re * nu / line.width_m;
    wind[j] = Vec3(0.3 * un, 0.6 * un, 0.8 * un);  // |(y, z)| = un
  }
  ChainScratch cs;
  FlierWork work;
  chain_drag(model, line, c, wind.data(), cs, work);
  const double half_rho_width = 0.5 * model.env.air_density_kg_m3 * line.width_m;
  const double re_per_speed = line.width_m / nu;
  for (std::size_t j = 0; j < wind.size(); ++j) {
    const double speed = std::sqrt(wind[j].y() * wind[j].y() + wind[j].z() * wind[j].z());
    const double len = 0.5 * ((j > 0 ? c.rest_m[j - 1] : 0.0) + (j + 1 < wind.size() ? c.rest_m[j] : 0.0));
    const double expected = half_rho_width * cylinder_cd(speed * re_per_speed) * len * speed;
    EXPECT_EQ(cs.drag_normal[j], expected) << "node " << j;
  }
}

// A tail's drag is worked in passes over its nodes (chain_drag.cpp); each node gets what the
// one-node formulas (ribbon_coefficients) give, to the bit: in still air and a gale, with the
// flow along the ribbon, across it and between, at nodes of unequal length.
TEST(ChainDrag, EveryNodeOfARibbonGetsTheOneNodeFormulasBits) {
  Model model;
  ChainMaterial ribbon;  // the rectangle's tails: 4 cm wide, 80 g/m^2
  ribbon.drag = ChainDrag::Ribbon;
  ribbon.width_m = 0.04;
  ribbon.mass_per_m = 0.08 * 0.04;
  const int segments = 25;
  ChainState c = make_straight_chain(Vec3::Zero(), Vec3(2.0, 0.0, 0.0), 2.0, segments);
  c.rest_m[3] = 0.05;  // nodes of three lengths
  c.rest_m[17] = 0.12;
  std::vector<Vec3> wind(c.x.size());
  for (std::size_t j = 0; j < wind.size(); ++j) {
    const double speed = j == 4 ? 0.0 : j == 9 ? 1e-10 : 0.05 * std::pow(1.35, static_cast<double>(j));  // to 70 m/s
    const double angle = 0.3 * static_cast<double>(j);  // from along the ribbon (x) round to across it
    wind[j] = speed * Vec3(std::cos(angle), 0.6 * std::sin(angle), 0.8 * std::sin(angle));
  }
  wind[12] = Vec3(7.0, 0.0, 0.0);  // along it: no flow across
  ChainScratch cs;
  FlierWork work;
  chain_drag(model, ribbon, c, wind.data(), cs, work);
  const ChainDragConstants k(model, ribbon);
  int dragged = 0;
  for (std::size_t j = 0; j < wind.size(); ++j) {
    const Vec3& t = cs.tangent[j];
    const Vec3 u = wind[j] - c.v[j];
    const Vec3 un = u - u.dot(t) * t;
    const double len = 0.5 * ((j > 0 ? c.rest_m[j - 1] : 0.0) + (j + 1 < wind.size() ? c.rest_m[j] : 0.0));
    double normal = -1.0, tangent = -1.0;
    ribbon_coefficients(k, std::sqrt(u.squaredNorm()), std::sqrt(un.squaredNorm()), len, ribbon_aspect_term(k, len),
                        normal, tangent);
    EXPECT_EQ(cs.drag_normal[j], normal) << "node " << j;
    EXPECT_EQ(cs.drag_tangent[j], tangent) << "node " << j;
    dragged += normal > 0.0 && tangent > 0.0;
  }
  EXPECT_EQ(cs.drag_normal[4], 0.0);   // still air
  EXPECT_EQ(cs.drag_normal[12], 0.0);  // flow along the ribbon only: skin friction alone
  EXPECT_GT(cs.drag_tangent[12], 0.0);
  EXPECT_GT(dragged, 20);
}

}  // namespace
}  // namespace kenka::detail
