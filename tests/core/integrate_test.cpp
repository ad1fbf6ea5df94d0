// The chains' integration reads the grid's wind at their nodes once a tick (integrate.cpp):
// the drag of the tick's later substeps uses those reads, unless the reel renumbered the nodes.
// Checked against sample_wind itself at the nodes' places (a second read of the same field).
#include <gtest/gtest.h>

#include <vector>

#include "kenka/chain.hpp"
#include "kenka/wind_grid.hpp"
#include "kenka/world.hpp"
#include "step/stages.hpp"

namespace kenka::detail {
namespace {

struct ShearedAir {
  Model model;
  WindGridState wind;
  ShearedAir() {
    model.wind.has_grid = true;
    model.wind.grid = make_wind_grid(8, 8, 8, 1.0);
    wind = make_wind_state(model.wind.grid, WindInflow{});
    // u grows with height, 2 m/s at the ground to 10 at the top: a node that moves up reads
    // more wind.
    const WindGridModel& g = model.wind.grid;
    for (int k = 0; k < g.nz; ++k) {
      for (int j = 0; j < g.ny; ++j) {
        for (int i = 0; i <= g.nx; ++i) wind.u[i + (g.nx + 1) * (j + g.ny * k)] = 2.0f + static_cast<float>(k);
      }
    }
    std::fill(wind.v.begin(), wind.v.end(), 0.0f);
    std::fill(wind.w.begin(), wind.w.end(), 0.0f);
  }
  std::vector<Vec3> read_at(const ChainState& c) const {
    std::vector<Vec3> out;
    for (const Vec3& x : c.x) out.push_back(sample_wind(model.wind.grid, wind, x));
    return out;
  }
};

ChainMaterial thin_line() {
  ChainMaterial line;
  line.drag = ChainDrag::Cylinder;
  line.width_m = 1e-3;
  line.mass_per_m = 1e-3;
  return line;
}

// One substep of a free chain (no kite, no hand): springs, then the integration.
void substep(const ShearedAir& air, const ChainMaterial& mat, ChainState& c, ChainScratch& cs, bool first) {
  const KiteModel km;
  const KiteBodyState kite;
  KiteScratch ks;
  FlierWork work;
  const double h = 1.0 / 240.0;
  chain_springs(air.model, mat, remnant_ends(), km, kite, c, cs, ks, h, work);
  integrate_chain(air.model, air.wind, mat, remnant_ends(), c, cs, h, work, first);
}

TEST(IntegrateChain, ReadsTheWindAtTheNodesOnceATick) {
  const ShearedAir air;
  const ChainMaterial mat = thin_line();
  // A slack chain rising through the shear (its rest length longer than its span: no spring
  // pulls), thrown upward so that its nodes cross into faster air within the tick.
  ChainState c = make_straight_chain(Vec3(3.0, 4.0, 2.0), Vec3(3.5, 4.0, 4.0), 3.0, 4);
  for (Vec3& v : c.v) v = Vec3(0.0, 0.0, 20.0);
  ChainScratch cs;
  const std::vector<Vec3> at_start = air.read_at(c);
  substep(air, mat, c, cs, true);
  ASSERT_EQ(cs.wind.size(), at_start.size());
  for (std::size_t j = 0; j < at_start.size(); ++j) EXPECT_EQ(cs.wind[j], at_start[j]) << "node " << j;
  // The tick's second substep: the nodes have moved up (8 cm) and the air there is faster, but
  // the drag keeps the tick's first reads.
  const std::vector<Vec3> moved = air.read_at(c);
  EXPECT_GT(moved[2].x(), at_start[2].x() + 0.05);
  substep(air, mat, c, cs, false);
  for (std::size_t j = 0; j < at_start.size(); ++j) EXPECT_EQ(cs.wind[j], at_start[j]) << "node " << j;
  // The next tick reads afresh.
  const std::vector<Vec3> next = air.read_at(c);
  substep(air, mat, c, cs, true);
  for (std::size_t j = 0; j < next.size(); ++j) EXPECT_EQ(cs.wind[j], next[j]) << "node " << j;
}

TEST(IntegrateChain, ReadsAgainWhenTheReelRenumberedTheNodes) {
  const ShearedAir air;
  const ChainMaterial mat = thin_line();
  ChainState c = make_straight_chain(Vec3(3.0, 4.0, 2.0), Vec3(3.5, 4.0, 4.0), 3.0, 4);
  ChainScratch cs;
  substep(air, mat, c, cs, true);
  // Line let out within the tick: a node more (reel.cpp puts it next to the hand), so the
  // reads kept no longer belong to the nodes' numbers.
  ChainState longer = make_straight_chain(Vec3(3.0, 4.0, 1.0), Vec3(3.5, 4.0, 4.0), 4.0, 5);
  const std::vector<Vec3> at_longer = air.read_at(longer);
  substep(air, mat, longer, cs, false);
  ASSERT_EQ(cs.wind.size(), at_longer.size());
  for (std::size_t j = 0; j < at_longer.size(); ++j) EXPECT_EQ(cs.wind[j], at_longer[j]) << "node " << j;
}

}  // namespace
}  // namespace kenka::detail
