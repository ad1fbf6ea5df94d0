// Pictures of the wind for a person to look at: wind speed as colour on a horizontal plane
// and on a vertical cut along the wind, with a scale bar, as PNG (OpenCV).
#pragma once

#include <string>

#include "kenka/arena.hpp"
#include "kenka/wind_grid.hpp"

namespace kenka::cli {

// Writes <prefix>-plan.png and <prefix>-section.png atomically; throws std::runtime_error.
void write_wind_pictures(const std::string& prefix, const Arena& arena, const WindGridModel& grid,
                         const WindGridState& state, const WindInflow& inflow);

}  // namespace kenka::cli
