// The wind a flier feels: the grid's where the model has one, else its uniform wind. Private to
// core; defined in wind_at.cpp.
#pragma once

#include <vector>

#include "kenka/world.hpp"

namespace kenka::detail {

Vec3 wind_at(const Model& model, const WindGridState& wind, const Vec3& p);
void wind_at_batch(const Model& model, const WindGridState& wind, const std::vector<Vec3>& points,
                   std::vector<Vec3>& out);

}  // namespace kenka::detail
