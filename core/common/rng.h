#pragma once
// Seeded random streams. One session seed derives an independent stream per consumer (by name),
// so adding a consumer or drawing more numbers in one stream never shifts another stream.

#include <cstdint>
#include <random>
#include <string_view>

namespace toponav {

/// SplitMix64 finaliser; a good 64-bit mixer for deriving seeds.
std::uint64_t mixSeed(std::uint64_t x);
/// Stable 64-bit FNV-1a hash of a name (independent of platform and std::hash).
std::uint64_t hashName(std::string_view name);
/// Seed of the stream `name` under `seed`.
std::uint64_t deriveSeed(std::uint64_t seed, std::string_view name);

/// A random stream: a 64-bit Mersenne Twister with portable distributions (the std ones are
/// implementation-defined, which would break replay across standard libraries).
class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed = 0) : engine_(seed), seed_(seed) {}
  RandomStream(std::uint64_t sessionSeed, std::string_view name)
      : RandomStream(deriveSeed(sessionSeed, name)) {}

  std::uint64_t seed() const { return seed_; }
  std::uint64_t nextU64() { return engine_(); }
  /// Uniform in [0, 1).
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n), n > 0, without modulo bias.
  std::uint64_t index(std::uint64_t n);
  /// Standard normal (Box-Muller, both values used).
  double normal();
  double normal(double mean, double sd) { return mean + sd * normal(); }
  /// Normal with mean 0 and the given sd, truncated at +-k sd (redrawn outside).
  double truncatedNormal(double sd, double k = 3.0);
  /// A derived stream for a sub-consumer; does not advance this stream.
  RandomStream child(std::string_view name) const { return RandomStream(seed_, name); }

 private:
  std::mt19937_64 engine_;
  std::uint64_t seed_;
  bool hasSpare_ = false;
  double spare_ = 0.0;
};

}  // namespace toponav
