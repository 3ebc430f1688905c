#include "level_probe.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stairnet/depth_pixel.hpp"
#include "stairnet/geometry/depth_tolerance.hpp"

namespace stairnet {
namespace stair_passes {
namespace {

constexpr int kSamples = 15;
constexpr double kProbePerTolerance = 2.5;
constexpr int kProbeColumns = 2;

}  // namespace

LevelProbe probeLevelLine(const StairObservation& observation, const Axes& axes, double x,
                          double probe, double y_low, double y_high, double z,
                          double height_slack) {
  const cv::Mat& depth = *observation.depth;
  const PinholeIntrinsics& k = observation.intrinsics;
  const Eigen::Isometry3d camera_from_target = observation.target_from_camera.inverse();
  // The camera's height above the line: a ray through a sample meets the raised (lowered) plane
  // at the sample's depth times 1 -(+) height_slack / drop. From below the line, neither.
  const double drop = axes.z.dot(observation.target_from_camera.translation()) - z;
  const double raised_share = drop > height_slack ? 1.0 - height_slack / drop : 0.0;
  const double lowered_share =
      drop > 0.0 ? 1.0 + height_slack / drop : std::numeric_limits<double>::infinity();
  LevelProbe result;
  result.samples = kSamples;
  for (int s = 0; s < kSamples; ++s) {
    const double y = y_low + (s + 0.5) / kSamples * (y_high - y_low);
    const Eigen::Vector3d edge = camera_from_target * axes.fromFrame(x, y, z);
    const double distance =
        std::max(probe, kProbePerTolerance * planeTolerance(edge.z() * edge.z()));
    const Eigen::Vector3d p = camera_from_target * axes.fromFrame(x - distance, y, z);
    if (!(p.z() > 0.0)) continue;
    const int u = static_cast<int>(std::lround(k.fx * p.x() / p.z() + k.cx));
    const int v = static_cast<int>(std::lround(k.fy * p.y() / p.z() + k.cy));
    if (u < 0 || v < 0 || u >= depth.cols || v >= depth.rows) {
      ++result.outside;
      continue;
    }
    double measured = kNotEstimated;
    for (int du = 0; du <= 2 * kProbeColumns && std::isnan(measured); ++du) {
      const int offset = (du % 2 == 0 ? 1 : -1) * ((du + 1) / 2);  // 0, -1, 1, -2, 2, ...
      measured = depthMetres(depth, u + offset, v);
    }
    if (std::isnan(measured)) continue;
    ++result.valid;
    const double tolerance = planeTolerance(p.z() * p.z());
    result.on_plane += std::abs(measured - p.z()) <= tolerance;
    result.nearer += measured < raised_share * p.z() - tolerance;
    result.farther += measured > lowered_share * p.z() + tolerance;
  }
  return result;
}

}  // namespace stair_passes
}  // namespace stairnet
