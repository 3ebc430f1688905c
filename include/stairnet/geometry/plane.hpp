#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace stairnet {

// The plane normal . p + offset = 0 with a unit normal.
struct Plane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;

  double signedDistance(const Eigen::Vector3d& point) const { return normal.dot(point) + offset; }
  // (a, b, c, d) of a x + b y + c z + d = 0, as StairStep.msg stores planes.
  Eigen::Vector4d coefficients() const { return {normal.x(), normal.y(), normal.z(), offset}; }
  // Parameter s of the point origin + s * direction on the plane; NaN when the ray is parallel.
  double rayParameter(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;
  // The same plane with its normal reversed.
  Plane flipped() const { return {-normal, -offset}; }
  // The plane expressed in another frame: new_from_old maps points of this plane's frame.
  Plane transformed(const Eigen::Isometry3d& new_from_old) const;
};

}  // namespace stairnet
