// A keyframe as version 2 stores it before compressing (docs/replay-format.md): the State's bytes
// with each of the wind's four float arrays (u, v, w, pressure) rearranged into byte planes, all
// of its floats' first bytes, then all second bytes, and so on. The wind is most of a keyframe
// and changes throughout between keyframes; its floats' sign and exponent bytes, side by side,
// repeat where the raw floats do not (a shuffle as HDF5's and Blosc's filters do it).
#pragma once

#include <string>

namespace kenka::detail {

// The State's bytes (serialize_state) in planes. Throws std::invalid_argument where the bytes do
// not begin as a State does.
std::string to_planes(const std::string& state);

// Back; returns "" or what is wrong (counts that do not fit the bytes).
std::string from_planes(const std::string& stored, std::string& state);

}  // namespace kenka::detail
