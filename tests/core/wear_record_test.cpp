// The wear record's search (wear_record.hpp) against the plain scan it stands for: every spot in
// order, those worn less than the threshold skipped.
#include "kenka/wear_record.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>

namespace kenka {
namespace {

std::vector<std::int64_t> found(const WearRecord& r, double m3, std::size_t stop_after = SIZE_MAX) {
  std::vector<std::int64_t> bins;
  r.find_worn(m3, [&](const WearSpot& w) {
    bins.push_back(w.bin);
    return bins.size() >= stop_after;
  });
  return bins;
}

std::vector<std::int64_t> scanned(const WearRecord& r, double m3, std::size_t stop_after = SIZE_MAX) {
  std::vector<std::int64_t> bins;
  for (const WearSpot& w : r) {
    if (w.worn_m3 < m3) continue;
    bins.push_back(w.bin);
    if (bins.size() >= stop_after) break;
  }
  return bins;
}

// The record against a plain ordered map of its spots (the second method): the same spots in
// the same order, and its size.
using Reference = std::map<std::int64_t, WearSpot>;
void expect_same(const WearRecord& r, const Reference& ref) {
  ASSERT_EQ(r.size(), ref.size());
  auto w = r.begin();
  for (const auto& [bin, spot] : ref) {
    ASSERT_TRUE(w != r.end());
    ASSERT_EQ(w->bin, bin);
    ASSERT_EQ(w->worn_m3, spot.worn_m3);
    ASSERT_EQ(w->last_cutter, spot.last_cutter);
    ++w;
  }
  EXPECT_TRUE(w == r.end());
}

TEST(WearRecord, FindsWhatTheScanFindsInItsOrderThroughPutsAndReplacements) {
  std::mt19937_64 rng(7);  // seeded: the same record every run
  std::uniform_int_distribution<std::int64_t> bin(-3000, 3000);
  std::uniform_real_distribution<double> worn(0.0, 1.0);
  WearRecord r;
  Reference ref;
  for (int round = 0; round < 400; ++round) {
    if (round % 3 == 0) {
      const WearSpot spot{bin(rng), worn(rng), round};
      r.put(spot);
      ref[spot.bin] = spot;
    } else {
      // A stretch replaced as apply_wear does it: the spots of bins [b0, b1] out, a run of
      // spots over that range (some kept, some new, some worn more) in; now and then an empty
      // one, which only takes spots out.
      const std::int64_t b0 = bin(rng), b1 = b0 + static_cast<std::int64_t>(worn(rng) * 700);
      std::vector<WearSpot> stretch;
      const bool none = round % 17 == 0;
      for (std::int64_t b = b0; b <= b1 && !none; b += 1 + static_cast<std::int64_t>(worn(rng) * 40)) {
        stretch.push_back({b, worn(rng) * worn(rng), round});
      }
      std::vector<WearSpot> before;
      r.spots_in(b0, b1, before);
      std::vector<WearSpot> expected;
      for (auto it = ref.lower_bound(b0); it != ref.end() && it->first <= b1; ++it) expected.push_back(it->second);
      ASSERT_EQ(before.size(), expected.size()) << "round " << round;
      for (std::size_t q = 0; q < before.size(); ++q) ASSERT_EQ(before[q].bin, expected[q].bin);
      r.replace(b0, b1, stretch);
      ref.erase(ref.lower_bound(b0), ref.upper_bound(b1));
      for (const WearSpot& w : stretch) ref[w.bin] = w;
    }
    expect_same(r, ref);
    for (double m3 : {-1.0, 0.0, 0.2, 0.5, 0.9, 0.99, 2.0}) {
      ASSERT_EQ(found(r, m3), scanned(r, m3)) << "round " << round << ", threshold " << m3;
      ASSERT_EQ(found(r, m3, 3), scanned(r, m3, 3)) << "round " << round << ", threshold " << m3;
    }
  }
  // Many blocks of 256 bins, on both sides of bin 0.
  EXPECT_GT(r.size(), 200u);
  EXPECT_LT(r.spots().front().bin, -2000);
  EXPECT_GT(r.spots().back().bin, 2000);
  // A copy and a swap carry the spots and their stretches.
  WearRecord copy = r, other;
  other.swap(copy);
  expect_same(other, ref);
  EXPECT_TRUE(copy.empty());
  EXPECT_EQ(found(other, 0.5), scanned(r, 0.5));
}

TEST(WearRecord, AReplacementThatWearsLessIsSeenToo) {
  WearRecord r;
  ASSERT_TRUE(r.assign({{10, 0.9, 0}, {300, 0.1, 0}, {600, 0.8, 0}}));
  EXPECT_EQ(found(r, 0.5), (std::vector<std::int64_t>{10, 600}));
  // Spot 600 replaced by a lighter one, spot 10 by two others in the same block.
  r.replace(600, 600, {{600, 0.3, 1}});
  r.replace(10, 12, {{11, 0.2, 1}, {12, 0.7, 1}});
  EXPECT_EQ(found(r, 0.5), (std::vector<std::int64_t>{12}));
  r.replace(11, 12, {});
  EXPECT_EQ(found(r, 0.0), (std::vector<std::int64_t>{300, 600}));
  r.put({300, 0.95, 2});
  EXPECT_EQ(r.size(), 2u);
  EXPECT_EQ(found(r, 0.5), (std::vector<std::int64_t>{300}));
}

TEST(WearRecord, ANaNThresholdOrSpotIsReadAsTheScanReadsIt) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  WearRecord r;
  ASSERT_TRUE(r.assign({{-600, 0.1, 0}, {5, nan, 0}, {900, 0.2, 0}}));
  EXPECT_EQ(found(r, nan), scanned(r, nan));  // worn < NaN is false: every spot
  EXPECT_EQ(found(r, 0.5), scanned(r, 0.5));  // the NaN spot kept, as the scan keeps it
  EXPECT_EQ(found(r, 0.5), (std::vector<std::int64_t>{5}));
}

TEST(WearRecord, SpotsOutOfOrderAreRefused) {
  WearRecord r;
  EXPECT_FALSE(r.assign({{5, 0.1, 0}, {5, 0.2, 0}}));
  EXPECT_TRUE(r.empty());
  EXPECT_FALSE(r.assign({{9, 0.1, 0}, {2, 0.2, 0}}));
  EXPECT_TRUE(found(r, 0.0).empty());
  EXPECT_TRUE(r.assign({}));
}

}  // namespace
}  // namespace kenka
