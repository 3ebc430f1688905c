#include "stairnet/synth/seeded_random.hpp"

#include <cmath>

namespace stairnet {
namespace synth {

double SeededRandom::uniform01() {
  const std::uint64_t high = next() >> 5;  // 27 bits
  const std::uint64_t low = next() >> 6;   // 26 bits
  return static_cast<double>((high << 26) | low) * (1.0 / 9007199254740992.0);
}

double SeededRandom::uniform(double lo, double hi) {
  if (!(hi > lo)) return lo;
  return lo + (hi - lo) * uniform01();
}

int SeededRandom::integer(int lo, int hi) {
  if (hi <= lo) return lo;
  const std::uint64_t span = static_cast<std::uint64_t>(hi) - static_cast<std::uint64_t>(lo) + 1;
  // Reject the top partial copy of [0, span) so that every value is equally likely.
  const std::uint64_t limit = (std::uint64_t{1} << 32) - ((std::uint64_t{1} << 32) % span);
  std::uint64_t value;
  do {
    value = next();
  } while (value >= limit);
  return lo + static_cast<int>(value % span);
}

double SeededRandom::normal(double mean, double sigma) {
  if (has_spare_) {
    has_spare_ = false;
    return mean + sigma * spare_;
  }
  double u1 = uniform01();
  while (u1 <= 0.0) u1 = uniform01();
  const double u2 = uniform01();
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * M_PI * u2;
  spare_ = radius * std::sin(angle);
  has_spare_ = true;
  return mean + sigma * radius * std::cos(angle);
}

namespace {
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}
}  // namespace

std::uint32_t deriveSeed(std::uint64_t seed, std::uint64_t index, std::uint64_t stream) {
  const std::uint64_t mixed = splitmix64(splitmix64(splitmix64(seed) ^ index) ^ (stream + 1));
  return static_cast<std::uint32_t>(mixed ^ (mixed >> 32));
}

}  // namespace synth
}  // namespace stairnet
