#pragma once

#include <vector>

#include <Eigen/Core>

namespace stairnet {

// One column's sample of where the floor ends at a drop: the edge point (target frame) and the
// distance off a line it may lie and still be on it (its noise).
struct DropEdgePoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double tolerance = 0.04;
  int column = 0;
  int floor_start_row = 0;  // where the floor that ends here begins in the column
};

// A horizontal line through edge points: centre and unit direction (both horizontal, at height
// 0 along `up`), the indices of the points on it and their median distance off it.
struct DropEdgeLine {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  std::vector<int> inliers;
  double median_residual = 0.0;
};

// The straight edges among `points`, most supported first: lines drawn through point pairs
// (deterministic samples), the one with the most points within their tolerance refitted to them
// by least squares; its points removed, again, while at least min_points are left. The floor of
// a landing with open sides ends at its front edge and at both sides: each is one line.
std::vector<DropEdgeLine> fitDropEdgeLines(const std::vector<DropEdgePoint>& points,
                                           const Eigen::Vector3d& up, int min_points,
                                           int max_lines = 3);

}  // namespace stairnet
