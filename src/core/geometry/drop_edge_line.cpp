#include "stairnet/geometry/drop_edge_line.hpp"
#include "stairnet/geometry/robust_statistics.hpp"

#include <cstdint>
#include <random>

#include <Eigen/Eigenvalues>

namespace stairnet {
namespace {

constexpr int kLineSamples = 300;
constexpr double kMinSampleSpan = 0.1;  // metres between a sample pair's points
constexpr int kRefits = 2;

double offLine(const Eigen::Vector3d& p, const Eigen::Vector3d& centre,
               const Eigen::Vector3d& direction) {
  const Eigen::Vector3d d = p - centre;
  return (d - d.dot(direction) * direction).norm();
}

// The points of `candidates` within their tolerance of the line.
std::vector<int> pointsOn(const std::vector<Eigen::Vector3d>& flat,
                          const std::vector<DropEdgePoint>& points,
                          const std::vector<int>& candidates, const Eigen::Vector3d& centre,
                          const Eigen::Vector3d& direction) {
  std::vector<int> on;
  for (const int i : candidates) {
    if (offLine(flat[i], centre, direction) <= points[i].tolerance) on.push_back(i);
  }
  return on;
}

// Least squares: the principal axis of the points (horizontal already).
void fitLine(const std::vector<Eigen::Vector3d>& flat, const std::vector<int>& indices,
             const Eigen::Vector3d& up, DropEdgeLine& line) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const int i : indices) centre += flat[i];
  centre /= static_cast<double>(indices.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const int i : indices) scatter += (flat[i] - centre) * (flat[i] - centre).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  Eigen::Vector3d direction = solver.eigenvectors().col(2);
  direction -= up.dot(direction) * up;
  line.centre = centre;
  line.direction = direction.normalized();
}

}  // namespace

std::vector<DropEdgeLine> fitDropEdgeLines(const std::vector<DropEdgePoint>& points,
                                           const Eigen::Vector3d& up, int min_points,
                                           int max_lines) {
  const Eigen::Vector3d z = up.normalized();
  std::vector<Eigen::Vector3d> flat;
  flat.reserve(points.size());
  for (const DropEdgePoint& p : points) flat.push_back(p.point - z.dot(p.point) * z);
  std::vector<int> left(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) left[i] = static_cast<int>(i);

  std::vector<DropEdgeLine> lines;
  std::minstd_rand random(12345);  // fixed: the same frame gives the same lines
  min_points = std::max(min_points, 2);
  while (static_cast<int>(lines.size()) < max_lines &&
         static_cast<int>(left.size()) >= min_points) {
    const int n = static_cast<int>(left.size());
    std::uniform_int_distribution<int> pick(0, n - 1);
    std::size_t best_count = 0;
    Eigen::Vector3d best_centre = Eigen::Vector3d::Zero(), best_direction = Eigen::Vector3d::Zero();
    for (int sample = 0; sample < kLineSamples; ++sample) {
      const Eigen::Vector3d& a = flat[left[pick(random)]];
      const Eigen::Vector3d& b = flat[left[pick(random)]];
      if ((b - a).norm() < kMinSampleSpan) continue;
      const Eigen::Vector3d direction = (b - a).normalized();
      const std::size_t count = pointsOn(flat, points, left, a, direction).size();
      if (count > best_count) {
        best_count = count;
        best_centre = a;
        best_direction = direction;
      }
    }
    if (static_cast<int>(best_count) < min_points) break;
    DropEdgeLine line;
    line.inliers = pointsOn(flat, points, left, best_centre, best_direction);
    for (int refit = 0; refit < kRefits && static_cast<int>(line.inliers.size()) >= min_points;
         ++refit) {
      fitLine(flat, line.inliers, z, line);
      line.inliers = pointsOn(flat, points, left, line.centre, line.direction);
    }
    if (static_cast<int>(line.inliers.size()) < min_points) break;
    std::vector<double> residuals;
    for (const int i : line.inliers)
      residuals.push_back(offLine(flat[i], line.centre, line.direction));
    line.median_residual = upperMedian(residuals);
    std::vector<int> rest;
    std::size_t k = 0;
    for (const int i : left) {
      while (k < line.inliers.size() && line.inliers[k] < i) ++k;
      if (k >= line.inliers.size() || line.inliers[k] != i) rest.push_back(i);
    }
    left.swap(rest);
    lines.push_back(std::move(line));
  }
  return lines;
}

}  // namespace stairnet
