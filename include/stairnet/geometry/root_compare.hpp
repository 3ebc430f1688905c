#pragma once

// Comparisons of lengths (square roots) decided from their squares where that is safe: the
// hot loops over depth points test many lengths against limits, and a square root's latency
// costs more than the rest of such a test. Each gives the same answer as comparing the roots
// themselves (NaN included; lengths above about 1e-19, where the squares still hold their
// precision): only values within kSquareGuard of each other take the roots.

#include <cmath>

namespace stairnet {

// A relative band far wider than the float rounding of a few products and one root (a few
// 1e-7), so outside it the squares order the values as the values themselves do.
constexpr float kSquareGuard = 1e-4f;

// -1 where a non-negative value is surely smaller than another, +1 surely larger, 0 where only
// the values can tell (within the band, or NaN), from their squares.
inline int compareBySquares(float lhs_squared, float rhs_squared) {
  if (lhs_squared < (1.0f - kSquareGuard) * rhs_squared) return -1;
  if (lhs_squared > (1.0f + kSquareGuard) * rhs_squared) return 1;
  return 0;
}

// Whether a non-negative value lies below another (<= or <: they differ only at ties, which
// exact() decides with the values themselves, as it does every close call), from their squares.
template <typename Exact>
bool belowBySquares(float lhs_squared, float rhs_squared, Exact exact) {
  const int order = compareBySquares(lhs_squared, rhs_squared);
  return order == 0 ? exact() : order < 0;
}

// std::sqrt(squared) <= limit (squared a sum of squares).
inline bool rootAtMost(float squared, float limit) {
  const auto exact = [&] { return std::sqrt(squared) <= limit; };
  return limit >= 0.0f ? belowBySquares(squared, limit * limit, exact) : exact();
}

// std::sqrt(squared) > limit (squared a sum of squares).
inline bool rootExceeds(float squared, float limit) {
  if (limit >= 0.0f) {
    const int order = compareBySquares(squared, limit * limit);
    if (order != 0) return order > 0;
  }
  return std::sqrt(squared) > limit;
}

}  // namespace stairnet
