// A quantile of measured times, for the reports of the host, the client and `kenka wind`.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace kenka {

// The p-quantile (0..1) of `v` by nearest rank: the value at index p (n - 1) rounded half up
// in the sorted values; 0 when empty.
inline double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(p * (v.size() - 1) + 0.5)));
  return v[k];
}

}  // namespace kenka
