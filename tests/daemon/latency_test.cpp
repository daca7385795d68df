#include "gazed/engine/latency.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gazed::engine {
namespace {

TEST(LatencyHistogram, EmptyHasNoQuantiles) {
  LatencyHistogram h;
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.quantile(0.5), 0.0);
  EXPECT_TRUE(h.buckets().empty());
}

TEST(LatencyHistogram, QuantilesBoundTheTrueValuesWithinOneBucket) {
  // 1..1000 µs uniformly: the true p50 is 500 µs and the true p99 990 µs. A bucket spans a
  // factor 2^(1/4) = 1.19, so the reported upper edge lies in [true, 1.19 true].
  LatencyHistogram h;
  for (int i = 1; i <= 1000; ++i) h.add(i);
  EXPECT_EQ(h.count(), 1000u);
  EXPECT_EQ(h.max(), 1000.0);
  EXPECT_GE(h.quantile(0.5), 500.0);
  EXPECT_LE(h.quantile(0.5), 500.0 * std::exp2(0.25));
  EXPECT_GE(h.quantile(0.99), 990.0);
  EXPECT_LE(h.quantile(0.99), 1000.0);  // never above the maximum seen
  std::uint64_t total = 0;
  for (const auto& [edge, n] : h.buckets()) total += n;
  EXPECT_EQ(total, 1000u);
}

TEST(LatencyHistogram, BucketEdgesHoldTheirValues) {
  for (int b = 1; b < LatencyHistogram::kBuckets - 1; ++b) {
    LatencyHistogram h;
    const double lower = LatencyHistogram::upper_edge(b - 1);
    h.add(lower);  // a value exactly on an edge belongs to the bucket above it
    ASSERT_EQ(h.buckets().size(), 1u);
    EXPECT_GT(h.buckets()[0].first, lower) << "bucket " << b;
  }
}

TEST(LatencyHistogram, NanAndNegativeCountAsZeroAndHugeAsOverflow) {
  LatencyHistogram h;
  h.add(std::nan(""));
  h.add(-5);
  h.add(1e12);
  EXPECT_EQ(h.count(), 3u);
  EXPECT_EQ(h.quantile(0.5), LatencyHistogram::upper_edge(0));
  EXPECT_EQ(h.quantile(1.0), 1e12);
}

}  // namespace
}  // namespace gazed::engine
