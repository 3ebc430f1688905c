#pragma once

#include <cstdint>
#include <random>

namespace stairnet {
namespace synth {

// Deterministic random numbers for scene sampling. std::mt19937's output sequence is fixed by
// the C++ standard, but the standard library's distributions are not, so the uniform and normal
// draws are implemented here: the same seed gives the same scene with any compiler.
class SeededRandom {
 public:
  explicit SeededRandom(std::uint32_t seed) : engine_(seed) {}

  std::uint32_t next() { return static_cast<std::uint32_t>(engine_()); }
  // [0, 1) with 53 random bits.
  double uniform01();
  // [lo, hi); returns lo when hi <= lo.
  double uniform(double lo, double hi);
  // Integer in [lo, hi], unbiased (rejection sampling).
  int integer(int lo, int hi);
  bool chance(double probability) { return uniform01() < probability; }
  // Box-Muller; the second value of each pair is kept for the next call.
  double normal(double mean, double sigma);

 private:
  std::mt19937 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// Seed of an independent stream: sample `index` of stream `stream` from a base seed (splitmix64
// mixing), so that any one dataset sample can be regenerated on its own.
std::uint32_t deriveSeed(std::uint64_t seed, std::uint64_t index, std::uint64_t stream = 0);

// A very cheap generator (xorshift64*) for per-pixel sensor noise, where mt19937 and
// Box-Muller would cost more than the rendering.
class PixelNoise {
 public:
  explicit PixelNoise(std::uint64_t seed) : state_(seed * 0x9E3779B97F4A7C15ull + 1) {}

  std::uint64_t next() {
    state_ ^= state_ >> 12;
    state_ ^= state_ << 25;
    state_ ^= state_ >> 27;
    return state_ * 0x2545F4914F6CDD1Dull;
  }
  // Approximately standard normal: sum of four uniform bytes (Irwin-Hall), mean 0, variance 1,
  // bounded at +-3.46. Uses 32 bits of `bits`.
  static float approxNormal(std::uint32_t bits) {
    const int sum = static_cast<int>(bits & 0xFF) + static_cast<int>((bits >> 8) & 0xFF) +
                    static_cast<int>((bits >> 16) & 0xFF) + static_cast<int>(bits >> 24);
    // Four bytes: mean 4 * 127.5, standard deviation sqrt(4 * (256^2 - 1) / 12).
    constexpr float kMean = 510.0f;
    constexpr float kInvSigma = 1.0f / 147.7984f;
    return (static_cast<float>(sum) - kMean) * kInvSigma;
  }
  // [0, 1) from the top 24 bits of a 32-bit value.
  static float unit(std::uint32_t bits) {
    return static_cast<float>(bits >> 8) * (1.0f / 16777216.0f);
  }

 private:
  std::uint64_t state_;
};

}  // namespace synth
}  // namespace stairnet
