#pragma once

// Generated stair views for the StairModelEstimator tests: a rendered test stair with optional
// stray surfaces and mask errors, its clouds, and the estimate.

#include <cmath>
#include <cstdint>
#include <vector>

#include "geometry_test_stairs.hpp"
#include "stairnet/geometry/stair_model.hpp"

namespace stairnet {
namespace test {

struct Scenario {
  TestStair stair;
  Eigen::Isometry3d stair_from_camera = Eigen::Isometry3d::Identity();
  double noise_k = 0.0;
  double outliers = 0.0;
  int stride = 1;
  bool with_lines = false;
  // A horizontal patch that is not a step but is labelled tread (what a network does with a
  // box or a wall top): x and y ranges in the stair frame and its height; empty when x0 >= x1.
  double stray_x0 = 0.0, stray_x1 = 0.0, stray_y0 = 0.0, stray_y1 = 0.0, stray_z = 0.0;
  // A vertical patch facing sideways (a side wall) labelled riser: the plane y = wall_y, x and z
  // ranges; none when wall_x0 >= wall_x1.
  double wall_y = 0.0, wall_x0 = 0.0, wall_x1 = 0.0, wall_z0 = 0.0, wall_z1 = 0.0;
  // The front face of a box standing on the floor (background): the plane x = box_x, y within
  // [box_y0, box_y1], up to the height box_z1; none when box_y0 >= box_y1.
  double box_x = 0.0, box_y0 = 0.0, box_y1 = 0.0, box_z1 = 0.0;
  // Mask only: the riser below step spill_step's nosing labelled tread from spill_depth below
  // the nosing up, over y within [spill_y0, spill_y1] (none when spill_y0 >= spill_y1).
  int spill_step = 0;
  double spill_depth = 0.0, spill_y0 = 0.0, spill_y1 = 0.0;
  // Mask only: the risers labelled background, as where a caller withholds the riser class (the
  // depth's tread-only pass); the observation says so unless risers_claimed_labelled (a network
  // that misses every riser).
  bool risers_unlabelled = false;
  bool risers_claimed_labelled = false;
  // Give the estimator the depth image (StairObservation::depth).
  bool with_depth_image = false;
};

// Paints an axis-aligned rectangle of the stair frame, labelled `surface`, into the rendering
// where it is nearer than what is there: the plane coordinate[axis] = level, the other two
// coordinates (in x, y, z order) within [low0, high0] and [low1, high1].
inline void paintRectangle(const Scenario& s, const PinholeIntrinsics& k, int axis, double level,
                           double low0, double high0, double low1, double high1,
                           SurfaceClass surface, RenderedStair& out) {
  const Eigen::Vector3d origin = s.stair_from_camera.translation();
  const int first = axis == 0 ? 1 : 0;
  const int second = axis == 2 ? 1 : 2;
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const Eigen::Vector3d d =
          s.stair_from_camera.linear() * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      const double t = (level - origin[axis]) / d[axis];  // the depth: d has camera z = 1
      const Eigen::Vector3d p = origin + t * d;
      const float depth = out.depth.at<float>(v, u);
      if (t > 0.0 && p[first] >= low0 && p[first] <= high0 && p[second] >= low1 &&
          p[second] <= high1 && !(depth <= t)) {
        out.class_mask.at<std::uint8_t>(v, u) = surface;
        out.depth.at<float>(v, u) = static_cast<float>(t);
      }
    }
  }
}

// The scenario's stray tread patch, sideways wall and box, when it has them.
inline void paintStrays(const Scenario& s, const PinholeIntrinsics& k, RenderedStair& out) {
  if (s.stray_x0 < s.stray_x1) {
    paintRectangle(s, k, 2, s.stray_z, s.stray_x0, s.stray_x1, s.stray_y0, s.stray_y1, kTread, out);
  }
  if (s.wall_x0 < s.wall_x1) {
    paintRectangle(s, k, 1, s.wall_y, s.wall_x0, s.wall_x1, s.wall_z0, s.wall_z1, kRiser, out);
  }
  if (s.box_y0 < s.box_y1) {
    paintRectangle(s, k, 0, s.box_x, s.box_y0, s.box_y1, -s.stair.rise, s.box_z1, kBackground, out);
  }
}

// The scenario's mask spill over a riser's top (the depth stays the riser's).
inline void paintSpill(const Scenario& s, const PinholeIntrinsics& k, RenderedStair& out) {
  if (!(s.spill_y0 < s.spill_y1)) return;
  const Eigen::Vector3d origin = s.stair_from_camera.translation();
  const double x = s.stair.nosingX(s.spill_step);
  const double z = s.stair.treadHeight(s.spill_step);
  for (int v = 0; v < k.height; ++v) {
    for (int u = 0; u < k.width; ++u) {
      const float depth = out.depth.at<float>(v, u);
      if (!std::isfinite(depth)) continue;
      const Eigen::Vector3d p =
          origin + depth * (s.stair_from_camera.linear() *
                            Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0));
      if (std::abs(p.x() - x) < 1e-3 && p.z() > z - s.spill_depth && p.y() >= s.spill_y0 &&
          p.y() <= s.spill_y1) {
        out.class_mask.at<std::uint8_t>(v, u) = kTread;
      }
    }
  }
}

// Target frame = the stair frame itself (z up), so the expected values are the stair's own.
struct Result {
  StairEstimate estimate;
  SurfaceClouds clouds;
  std::vector<SurfaceSummary> surfaces;  // the estimator's measured surfaces
};

inline Result run(const Scenario& s, StairModelParams params = {}) {
  const PinholeIntrinsics k = testIntrinsics();
  RenderedStair rendered;
  renderTestStair(s.stair, s.stair_from_camera, k, rendered);
  paintStrays(s, k, rendered);
  paintSpill(s, k, rendered);
  if (s.risers_unlabelled) rendered.class_mask.setTo(kBackground, rendered.class_mask == kRiser);
  if (s.noise_k > 0.0 || s.outliers > 0.0) addDepthNoise(rendered.depth, s.noise_k, s.outliers, 7);
  Result result;
  buildTestClouds(rendered, k, s.stride, result.clouds);
  const std::vector<StairLine> lines = testNosingLines(s.stair, s.stair_from_camera, k);
  StairObservation observation;
  observation.clouds = &result.clouds;
  observation.lines = s.with_lines ? &lines : nullptr;
  observation.intrinsics = k;
  observation.target_from_camera = s.stair_from_camera;
  observation.depth = s.with_depth_image ? &rendered.depth : nullptr;
  observation.risers_labelled = !s.risers_unlabelled || s.risers_claimed_labelled;
  StairModelEstimator estimator(params);
  estimator.estimate(observation, result.estimate);
  result.surfaces = estimator.debug().surfaces;
  return result;
}

inline Scenario ascendingFront(double distance = 1.5, double height = 1.0) {
  Scenario s;
  const Eigen::Vector3d eye(-distance, 0.0, height - s.stair.rise);
  s.stair_from_camera = cameraLookingAt(eye, Eigen::Vector3d(0.6, 0.0, 0.0));
  return s;
}

inline Scenario descendingFromLanding(double distance = 1.0, double height = 1.0) {
  Scenario s;
  const double top_x = s.stair.nosingX(s.stair.steps);
  const double top_z = s.stair.treadHeight(s.stair.steps);
  const Eigen::Vector3d eye(top_x + distance, 0.0, top_z + height);
  s.stair_from_camera = cameraLookingAt(eye, Eigen::Vector3d(0.0, 0.0, -0.2));
  return s;
}

// The ascending view from above the flight with a stray patch: x and y ranges, height.
inline Scenario withStrayTread(double x0, double x1, double y0, double y1, double z) {
  Scenario s = ascendingFront(1.8, 1.6);
  s.stray_x0 = x0;
  s.stray_x1 = x1;
  s.stray_y0 = y0;
  s.stray_y1 = y1;
  s.stray_z = z;
  return s;
}

}  // namespace test
}  // namespace stairnet
