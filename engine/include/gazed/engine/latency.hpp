#pragma once
// The loop's timing figures (docs/daemon.md "Latency"), each kept as a fixed
// log-spaced histogram (no allocation per sample) with exact p50/p99 bounds
// from the bucket edges.

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace gazed::engine {

class LatencyHistogram {
 public:
  /// Buckets: [0,1) µs, then edges growing by 2^(1/4) up to ~1 s, then
  /// overflow.
  static constexpr int kBuckets = 84;

  void add(double microseconds);
  std::uint64_t count() const { return count_; }
  double max() const { return max_; }
  /// The upper edge of the bucket holding the q-quantile (0 < q <= 1), µs; 0
  /// when empty.
  double quantile(double q) const;
  /// (upper edge µs, count) for non-empty buckets.
  std::vector<std::pair<double, std::uint64_t>> buckets() const;
  static double upper_edge(int bucket);

 private:
  std::array<std::uint64_t, kBuckets> counts_{};
  std::uint64_t count_ = 0;
  double max_ = 0;
};

}  // namespace gazed::engine
