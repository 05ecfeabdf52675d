#include "core/statistics.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace handeye {
namespace {

// Values worked by hand from the definitions in core/statistics.h.
TEST(Statistics, MedianOddEvenEmpty) {
  EXPECT_DOUBLE_EQ(Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(Median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_DOUBLE_EQ(Median({}), 0.0);
}

TEST(Statistics, QuantileInterpolatesBetweenOrderStatistics) {
  // 0..10: h = 0.95 * 10 = 9.5, between 9 and 10.
  std::vector<double> v;
  for (int i = 10; i >= 0; --i) v.push_back(i);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.95), 9.5);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(Quantile(v, 1.0), 10.0);
  // Twenty values 1..20: h = 0.95 * 19 = 18.05 -> 19 + 0.05 * (20 - 19).
  std::vector<double> w;
  for (int i = 1; i <= 20; ++i) w.push_back(i);
  EXPECT_NEAR(Quantile(w, 0.95), 19.05, 1e-12);
  EXPECT_DOUBLE_EQ(Quantile(w, 0.5), Median(w));
  EXPECT_DOUBLE_EQ(Quantile({7.0}, 0.95), 7.0);
  EXPECT_DOUBLE_EQ(Quantile({}, 0.95), 0.0);
}

TEST(Statistics, Rms) {
  EXPECT_DOUBLE_EQ(Rms({3.0, 4.0}), std::sqrt(12.5));
  EXPECT_DOUBLE_EQ(Rms({}), 0.0);
}

}  // namespace
}  // namespace handeye
