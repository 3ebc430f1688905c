#pragma once

// The k-th smallest of a few hundred floats, as std::nth_element finds it, in branch-free
// partition passes: the robust plane fitter takes a median per hypothesis, and
// nth_element's data-dependent branches mispredict on about every other element.

#include <cstddef>
#include <vector>

namespace stairnet {

// The value std::nth_element(values, values + k, values + count) would leave at values[k]: the
// k-th smallest (0-based, k < count) by operator<. The values must hold no NaN. Both `values`
// and `scratch` (room for `count` values) are overwritten.
float kthSmallest(float* values, std::size_t count, std::size_t k, float* scratch);
// The same with a scratch buffer the caller keeps between calls.
inline float kthSmallest(float* values, std::size_t count, std::size_t k,
                         std::vector<float>& scratch) {
  if (scratch.size() < count) scratch.resize(count);
  return kthSmallest(values, count, k, scratch.data());
}

// Moves the values below `bound` to the front of values[0, count), in their order, and returns
// how many there are (the rest of the array is left unspecified).
std::size_t keepBelow(float* values, std::size_t count, float bound);

}  // namespace stairnet
