#pragma once

namespace stairnet {

// A measured depth lies on a plane when it is this close to the plane's along its ray (metres,
// and per square metre of range): the D435i's depth noise grows with the square of the range.
constexpr double kPlaneDistance = 0.015;
constexpr double kPlaneDistancePerM2 = 0.006;

inline double planeTolerance(double range_squared) {
  return kPlaneDistance + kPlaneDistancePerM2 * range_squared;
}

}  // namespace stairnet
