// A picture of a flight, as SVG (no library needed; any browser shows it): the line, kite and
// tails at the end seen from the side and from above, the kite's path, and the elevation and
// the tension at the hand over time.
#pragma once

#include <string>
#include <vector>

#include "kenka/scenario.hpp"

namespace kenka::cli {

std::string flight_svg(const std::string& title, const std::vector<FlightSample>& samples, const Flight& flight);

}  // namespace kenka::cli
