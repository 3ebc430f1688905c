#include "stairnet/geometry/order_statistic.hpp"

#include <algorithm>

namespace stairnet {
namespace {

// Below this many values a plain sort is cheaper than another partition pass.
constexpr std::size_t kSortBelow = 16;

float medianOfThree(float a, float b, float c) {
  return std::max(std::min(a, b), std::min(std::max(a, b), c));
}

}  // namespace

float kthSmallest(float* values, std::size_t count, std::size_t k, float* scratch) {
  // Each pass reads a range of one buffer and writes the start of the other.
  float* const buffers[2] = {values, scratch};
  int reading = 0;
  float* from = values;
  while (count > kSortBelow) {
    float* const to = buffers[1 - reading];
    const float pivot = medianOfThree(from[0], from[count / 2], from[count - 1]);
    // Three-way partition: the smaller values from the front, the larger from the back. Each
    // value is written to both free ends and kept by the end it belongs to; the slots left
    // between them are the pivot's equals (a stray copy there is never read).
    std::size_t low = 0, high = count;
    for (std::size_t i = 0; i < count; ++i) {
      const float value = from[i];
      to[low] = value;
      to[high - 1] = value;
      low += value < pivot ? 1 : 0;
      high -= pivot < value ? 1 : 0;
    }
    if (k < low) {
      from = to;
      count = low;
    } else if (k < high) {
      return pivot;  // the pivot is one of the values: its equals are never empty
    } else {
      from = to + high;
      count -= high;
      k -= high;
    }
    reading = 1 - reading;
  }
  std::sort(from, from + count);
  return from[k];
}

std::size_t keepBelow(float* values, std::size_t count, float bound) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const float value = values[i];
    values[kept] = value;
    kept += value < bound ? 1 : 0;
  }
  return kept;
}

}  // namespace stairnet
