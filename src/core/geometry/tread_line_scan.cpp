#include "tread_line_scan.hpp"

#include <algorithm>
#include <cmath>

#include "stairnet/depth_pixel.hpp"
#include "stairnet/geometry/depth_tolerance.hpp"
#include "stairnet/geometry/robust_statistics.hpp"

namespace stairnet {
namespace foothold_scan {

namespace {

// A line is judged off the plane when the median of its residuals exceeds
// kThresholdScale * planeTolerance / sqrt(n) + kThresholdFloor (the median's noise shrinks with
// the number of points; the floor covers a slightly tilted plane fit).
constexpr double kThresholdScale = 1.6;
constexpr double kThresholdFloor = 0.004;
// How far the fitted tread plane may sit from the true one (metres, along its normal). Along a
// ray that meets the plane at a grazing angle this becomes a large depth difference.
constexpr double kPlaneHeightError = 0.005;
// A line with fewer valid points than this share tells nothing (holes are unknown).
constexpr double kMinValidShare = 0.3;
constexpr int kMinValidPoints = 3;
// Rays meeting the tread plane at less than this angle's sine (6 degrees) read nothing of it:
// the plane's own height error alone would be 5 cm of depth there.
constexpr double kMinIncidenceSine = 0.1;
// The pixel footprint across a line is measured over this distance on the plane.
constexpr double kFootprintProbe = 0.01;

// The largest bias of a mean of depths rounded to the disparity step q at depth z, with
// Gaussian noise sigma_per_m2 * z^2 before the rounding: the rounding error is a sawtooth of
// amplitude q / 2, whose first harmonic (amplitude q / pi) the noise damps by
// exp(-2 pi^2 sigma^2 / q^2). The measured spread holds the rounding's own (q^2 / 12). Points
// whose true depths spread evenly over `span` metres sample the sawtooth at every phase n =
// span / q times over, which damps the harmonic by sin(pi n) / (pi n), here its envelope.
double roundingBias(double z, double sigma_per_m2, double span) {
  const double q = z * z * kDisparityStep / kFocalBaseline;
  if (!(q > 0.0)) return 0.0;
  const double spread = sigma_per_m2 * z * z;
  const double variance = std::max(0.0, spread * spread - q * q / 12.0);
  const double phases = std::max(0.0, span) / q;
  const double averaging = std::min(1.0, 1.0 / (M_PI * phases));
  return std::min(0.5 * q,
                  averaging * q / M_PI * std::exp(-2.0 * M_PI * M_PI * variance / (q * q)));
}

}  // namespace

TreadPlaneSampler::TreadPlaneSampler(const cv::Mat& depth, const PinholeIntrinsics& intrinsics,
                                     const Eigen::Isometry3d& frame_from_camera,
                                     const Plane& tread_plane, const Foothold& foothold)
    : depth_(depth),
      intrinsics_(intrinsics),
      camera_from_frame_(frame_from_camera.inverse()),
      camera_(frame_from_camera.translation()),
      plane_(tread_plane),
      plane_in_camera_(tread_plane.transformed(camera_from_frame_)),
      origin_(foothold.region[0]),
      climb_((foothold.region[1] - foothold.region[0]) / foothold.depth),
      lateral_((foothold.region[3] - foothold.region[0]) / foothold.width),
      frame_from_camera_(frame_from_camera) {}

Eigen::Vector3d TreadPlaneSampler::point(double u, double v) const {
  Eigen::Vector3d point = origin_ + u * climb_ + v * lateral_;
  return point - plane_.signedDistance(point) * plane_.normal;
}

bool TreadPlaneSampler::pixelOf(const Eigen::Vector3d& point, Eigen::Vector2d& pixel) const {
  const Eigen::Vector3d in_camera = camera_from_frame_ * point;
  if (!(in_camera.z() > 0.05)) return false;
  pixel = Eigen::Vector2d(intrinsics_.fx * in_camera.x() / in_camera.z() + intrinsics_.cx,
                          intrinsics_.fy * in_camera.y() / in_camera.z() + intrinsics_.cy);
  return true;
}

bool TreadPlaneSampler::inImage(double u, double v) const {
  Eigen::Vector2d pixel;
  return pixelOf(point(u, v), pixel) && pixel.x() >= -0.5 && pixel.y() >= -0.5 &&
         pixel.x() < intrinsics_.width - 0.5 && pixel.y() < intrinsics_.height - 0.5;
}

bool TreadPlaneSampler::residual(double u, double v, double& residual, double& tolerance,
                                 Eigen::Vector2d* seen, double offset, double* plane_depth) const {
  Eigen::Vector2d pixel;
  if (!pixelOf(point(u, v), pixel)) return false;
  const int col = static_cast<int>(std::lround(pixel.x()));
  const int row = static_cast<int>(std::lround(pixel.y()));
  const float measured = depthMetres(depth_, col, row);
  if (!isValidDepth(measured)) return false;
  const Eigen::Vector3d ray((col - intrinsics_.cx) / intrinsics_.fx,
                            (row - intrinsics_.cy) / intrinsics_.fy, 1.0);
  const double incidence = std::abs(plane_in_camera_.normal.dot(ray));
  if (!(incidence >= kMinIncidenceSine * ray.norm())) return false;
  const double plane_z = plane_in_camera_.rayParameter(Eigen::Vector3d::Zero(), ray);
  if (!(plane_z > 0.0)) return false;
  residual = measured - plane_z;
  if (plane_depth) *plane_depth = plane_z;
  tolerance = planeTolerance(plane_z * plane_z) + kPlaneHeightError / incidence;
  if (seen) {
    const Eigen::Vector3d on_surface =
        frame_from_camera_ * Eigen::Vector3d((plane_z + offset) * ray);
    *seen = Eigen::Vector2d(climb_.dot(on_surface - origin_), lateral_.dot(on_surface - origin_));
  }
  return true;
}

LineVerdict TreadPlaneSampler::line(double u, double v, double du, double dv, int count,
                                    double offset, double inward_sign) {
  residuals_.clear();
  shifts_.clear();
  const bool along_u = std::abs(du) > std::abs(dv);
  double tolerance_sum = 0.0;
  double nearest = INFINITY, farthest = 0.0;
  for (int i = 0; i < count; ++i) {
    double r, tolerance, plane_z;
    Eigen::Vector2d seen;
    const double point_u = u + i * du, point_v = v + i * dv;
    if (!residual(point_u, point_v, r, tolerance, &seen, offset, &plane_z)) continue;
    nearest = std::min(nearest, plane_z);
    farthest = std::max(farthest, plane_z);
    residuals_.push_back(r - offset);
    shifts_.push_back(inward_sign * (along_u ? seen.y() - point_v : seen.x() - point_u));
    tolerance_sum += tolerance;
  }
  LineVerdict verdict;
  const int valid = static_cast<int>(residuals_.size());
  if (valid < kMinValidPoints || valid < kMinValidShare * count) return verdict;
  verdict.threshold = kThresholdScale * tolerance_sum / valid / std::sqrt(valid) + kThresholdFloor;
  const double middle = upperMedian(residuals_);
  verdict.residual = middle;
  verdict.inward_shift = upperMedian(shifts_);
  verdict.state = middle > verdict.threshold    ? LineState::kFarther
                  : middle < -verdict.threshold ? LineState::kNearer
                                                : LineState::kOnPlane;
  // Across the line: along v for a line along u (a side's), along u for one along v.
  const double mid_u = u + 0.5 * (count - 1) * du, mid_v = v + 0.5 * (count - 1) * dv;
  Eigen::Vector2d a, b;
  if (pixelOf(point(mid_u, mid_v), a) &&
      pixelOf(point(mid_u + (along_u ? 0.0 : kFootprintProbe),
                    mid_v + (along_u ? kFootprintProbe : 0.0)),
              b) &&
      (b - a).norm() > 0.0) {
    verdict.pixel = kFootprintProbe / (b - a).norm();
  }
  // Only a front's or back's lines know the surface past their edge (the riser); past a side
  // lies the ground or a wall, or a sloped side at any angle.
  if (!along_u) {
    const Eigen::Vector3d mid = point(mid_u, mid_v);
    const double across = std::abs(climb_.dot(mid - camera_));
    const double z = (camera_from_frame_ * mid).z();
    if (across > 0.0) verdict.growth = z / across;
    // The line's own pixels span the depths nearest..farthest: the rounding's phases they cover.
    verdict.rounding = roundingBias(z, noise_per_m2_, farthest - nearest);
  }
  return verdict;
}

}  // namespace foothold_scan
}  // namespace stairnet
