// Whether a flier's state is all finite numbers: the step's last line of defence, and the
// contacts' entry check (FCL's tree build recursed without end on a NaN box, and a NaN line
// pressed on another spread its NaN to it).
#include <Eigen/Core>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "flier/flier_stages.hpp"
#include "platform/wide_kernels.hpp"

namespace kenka::detail {

namespace {

// Every number of the chain's positions and velocities at once: x - x is +0 (all bits clear)
// for every finite x and a NaN for an infinity or a NaN (IEEE 754, rounding to nearest), so the
// bits of the differences, or-ed together, are clear exactly when all are finite. Two
// operations a number and no branch, so the compiler packs them (a check of each node's
// coordinates in turn, leaving at the first bad one, was 2 % of a flight's time; the exponent
// field tested with integer shifts, 1 %).
KENKA_CHAIN_CLONES bool all_finite(const Vec3* p, std::size_t n) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 is three doubles, packed");
  const double* d = n > 0 ? p->data() : nullptr;
  // Four partial results, so that the loads are not waiting on one chain of or-s.
  std::uint64_t bad[4] = {0, 0, 0, 0};
  const std::size_t count = 3 * n;
  std::size_t i = 0;
  for (; i + 4 <= count; i += 4) {
    for (int k = 0; k < 4; ++k) bad[k] |= std::bit_cast<std::uint64_t>(d[i + k] - d[i + k]);
  }
  for (; i < count; ++i) bad[0] |= std::bit_cast<std::uint64_t>(d[i] - d[i]);
  return (bad[0] | bad[1] | bad[2] | bad[3]) == 0;
}

// Finite and no farther than limit from 0 on any axis: the finite test above, and the largest
// magnitude beside it (a NaN would slip past a max, so the bits test stays).
KENKA_CHAIN_CLONES bool all_within(const Vec3* p, std::size_t n, double limit) {
  const double* d = n > 0 ? p->data() : nullptr;
  std::uint64_t bad = 0;
  double most = 0.0;
  for (std::size_t i = 0; i < 3 * n; ++i) {
    bad |= std::bit_cast<std::uint64_t>(d[i] - d[i]);
    most = std::max(most, std::abs(d[i]));
  }
  return bad == 0 && most <= limit;
}

bool chain_finite(const ChainState& c) {
  return all_finite(c.x.data(), c.x.size()) && all_finite(c.v.data(), c.v.size());
}

}  // namespace

bool flier_finite(const FlierState& f) {
  const auto& k = f.kite;
  if (!k.x.allFinite() || !k.v.allFinite() || !k.q.coeffs().allFinite() || !k.w_body.allFinite()) return false;
  if (!chain_finite(f.line) || !chain_finite(f.remnant)) return false;
  for (const auto& t : f.tails)
    if (!chain_finite(t)) return false;
  return true;
}

bool flier_in_world(const FlierState& f, double limit_m) {
  if (!all_within(&f.kite.x, 1, limit_m)) return false;
  if (!all_within(f.line.x.data(), f.line.x.size(), limit_m)) return false;
  if (!all_within(f.remnant.x.data(), f.remnant.x.size(), limit_m)) return false;
  for (const auto& t : f.tails)
    if (!all_within(t.x.data(), t.x.size(), limit_m)) return false;
  return true;
}

}  // namespace kenka::detail
