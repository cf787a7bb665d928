#pragma once
// Seeded, named random streams.
//
// Each consumer of randomness (a sensor's noise, a fault's noise, a dispersion draw) owns a
// RandomStream seeded from (run seed, stream name), so adding a noise source elsewhere does not
// change this one's samples and results do not depend on evaluation order or thread count.
// The generator is xoshiro256** seeded through SplitMix64 and the normal variate is computed
// here (polar Box-Muller), so sequences are identical across standard libraries and compilers.

#include <cstdint>
#include <string_view>

namespace emaphm {

class RandomStream {
 public:
  RandomStream() : RandomStream(0, "") {}
  RandomStream(uint64_t seed, std::string_view stream_name);

  /// Next raw 64-bit value.
  uint64_t NextU64();
  /// Uniform in [0, 1).
  double Uniform();
  /// Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Standard normal N(0, 1).
  double Normal();
  /// N(mean, sigma^2).
  double Normal(double mean, double sigma) { return mean + sigma * Normal(); }

  /// FNV-1a hash of a name, used to derive a stream's seed.
  static uint64_t HashName(std::string_view name);

 private:
  uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// The N(0, 1) draws of one RandomStream, generated a block at a time: the same sequence as
/// calling RandomStream::Normal() one draw at a time (tested), but a block's draws are
/// independent, so their latency chains (logarithm, division, square root) overlap instead of
/// stalling the work around each single draw. For consumers that only draw normals (sensor
/// noise, sampled once per step between dependent controller work).
class NormalBlockStream {
 public:
  static constexpr int kBlock = 32;

  NormalBlockStream() = default;
  NormalBlockStream(uint64_t seed, std::string_view stream_name) : stream_(seed, stream_name) {}

  /// Next standard normal draw.
  double Next() {
    if (next_ == kBlock) [[unlikely]] Refill();
    return block_[next_++];
  }

 private:
  void Refill();

  RandomStream stream_;
  double block_[kBlock] = {};
  int next_ = kBlock;
};

}  // namespace emaphm
