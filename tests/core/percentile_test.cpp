// The quantile of the host's, the client's and `kenka wind`'s reports (kenka/percentile.hpp):
// nearest rank, the index p (n - 1) rounded half up.
#include "kenka/percentile.hpp"

#include <gtest/gtest.h>

namespace kenka {
namespace {

TEST(Percentile, IsTheNearestRankOfTheSortedValues) {
  EXPECT_EQ(percentile({}, 0.5), 0.0);
  EXPECT_EQ(percentile({7.0}, 0.99), 7.0);
  EXPECT_EQ(percentile({3.0, 1.0, 2.0}, 0.0), 1.0);
  EXPECT_EQ(percentile({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_EQ(percentile({3.0, 1.0, 2.0}, 1.0), 3.0);
  EXPECT_EQ(percentile({4.0, 1.0, 3.0, 2.0}, 0.5), 3.0);  // index 1.5 rounds up to 2
  std::vector<double> hundred;
  for (int i = 100; i >= 1; --i) hundred.push_back(i);
  EXPECT_EQ(percentile(hundred, 0.99), 99.0);  // index 98.01
  EXPECT_EQ(percentile(hundred, 0.95), 95.0);  // index 94.05
  EXPECT_EQ(percentile(hundred, 0.5), 51.0);   // index 49.5, half up
}

}  // namespace
}  // namespace kenka
