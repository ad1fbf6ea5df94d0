// The wind made visible: drifting particles carried by the world's wind (the grid's, trilinear,
// where the world has one; else its uniform wind), drawn as short streaks along their velocity.
// Seeded, so a replay renders the same streaks each time.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "kenka/rng.hpp"
#include "kenka/world.hpp"

namespace kenka::render {

class WindStreaks {
 public:
  // `count` particles in the box [lo, hi] (the air over the arena).
  WindStreaks(const Vec3& lo, const Vec3& hi, int count = 500, std::uint64_t seed = 1);
  // Moves every particle with the wind for `dt_s`; one that leaves the box comes back at a random
  // point of its upwind side.
  void advance(const Model& model, const State& state, double dt_s);
  // Each particle's streak: where it was `trail_s` ago (at its present speed) to where it is.
  std::vector<std::pair<Vec3, Vec3>> streaks(double trail_s = 0.25) const;
  const std::vector<Vec3>& positions() const { return p_; }

 private:
  Vec3 wind_at(const Model& model, const State& state, const Vec3& p) const;
  Vec3 lo_, hi_;
  Rng rng_;
  std::vector<Vec3> p_, u_;
};

}  // namespace kenka::render
