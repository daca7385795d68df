#include "gazed/engine/latency.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gazed::engine {

double LatencyHistogram::upper_edge(int bucket) {
  if (bucket >= kBuckets - 1) return std::numeric_limits<double>::infinity();
  return std::exp2(static_cast<double>(bucket) / 4.0);  // bucket 0: [0, 1) µs
}

void LatencyHistogram::add(double us) {
  if (!(us >= 0)) us = 0;  // NaN or a negative clock step counts as zero
  int b = 0;
  if (us >= 1.0) b = 1 + static_cast<int>(std::floor(std::log2(us) * 4.0));
  if (b > kBuckets - 1) b = kBuckets - 1;
  // Float rounding at an edge: keep the invariant us < upper_edge(b).
  while (b < kBuckets - 1 && us >= upper_edge(b)) ++b;
  ++counts_[static_cast<std::size_t>(b)];
  ++count_;
  if (us > max_) max_ = us;
}

double LatencyHistogram::quantile(double q) const {
  if (count_ == 0) return 0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (int b = 0; b < kBuckets; ++b) {
    seen += counts_[static_cast<std::size_t>(b)];
    if (seen >= rank && seen > 0) return b == kBuckets - 1 ? max_ : std::min(upper_edge(b), max_);
  }
  return max_;
}

std::vector<std::pair<double, std::uint64_t>> LatencyHistogram::buckets() const {
  std::vector<std::pair<double, std::uint64_t>> out;
  for (int b = 0; b < kBuckets; ++b)
    if (counts_[static_cast<std::size_t>(b)] > 0)
      out.emplace_back(b == kBuckets - 1 ? max_ : upper_edge(b),
                       counts_[static_cast<std::size_t>(b)]);
  return out;
}

}  // namespace gazed::engine
