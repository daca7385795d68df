#pragma once
// A small deterministic random source (xoshiro256**, seeded by splitmix64) with its own
// distributions, so that the same seed gives the same run bit for bit with any standard library.

#include <cstdint>

namespace gazed::sim {

class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  std::uint64_t next();
  /// Uniform in [0, 1), 53 random bits.
  double uniform();
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box-Muller, one value per call).
  double gaussian();
  /// An independent stream derived from this one's seed and `stream`.
  static Rng derived(std::uint64_t seed, std::uint64_t stream);

 private:
  std::uint64_t s_[4];
};

}  // namespace gazed::sim
