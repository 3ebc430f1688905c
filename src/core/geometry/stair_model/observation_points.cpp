#include "observation_points.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace stairnet {
namespace stair_passes {

int detectStride(const SurfaceClouds& clouds) {
  int best = 0;
  for (const auto* pixels : {&clouds.tread_pixels, &clouds.riser_pixels}) {
    for (std::size_t i = 1; i < pixels->size() && best != 1; ++i) {
      const cv::Point& a = (*pixels)[i - 1];
      const cv::Point& b = (*pixels)[i];
      const int step = b.x - a.x;
      if (b.y == a.y && step > 0 && (best == 0 || step < best)) best = step;
    }
  }
  return best > 0 ? best : 1;
}

void loadPoints(const SurfaceCloud& cloud, const std::vector<cv::Point>& pixels,
                const PinholeIntrinsics& intrinsics, const Eigen::Isometry3d& target_from_camera,
                const char* name, SurfacePoints& out) {
  if (pixels.size() != cloud.points.size()) {
    throw std::invalid_argument(std::string("StairModelEstimator: ") + name + " cloud has " +
                                std::to_string(cloud.points.size()) + " points but " +
                                std::to_string(pixels.size()) + " pixels");
  }
  // Written through raw pointers into buffers kept between frames, then trimmed to the kept
  // points (push_back's capacity checks cost as much as the transform).
  out.points.resize(cloud.points.size());
  out.pixels.resize(cloud.points.size());
  out.origin = target_from_camera.translation().cast<float>();
  const Eigen::Matrix3f rotation = target_from_camera.linear().cast<float>();
  const Eigen::Vector3f translation = out.origin;
  Eigen::Vector3f* points = out.points.data();
  cv::Point* kept_pixels = out.pixels.data();
  std::size_t kept = 0;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const SurfacePoint& p = cloud.points[i];
    const cv::Point& pixel = pixels[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
    if (pixel.x < 0 || pixel.y < 0 || pixel.x >= intrinsics.width || pixel.y >= intrinsics.height) {
      continue;
    }
    points[kept] = rotation * Eigen::Vector3f(p.x, p.y, p.z) + translation;
    kept_pixels[kept] = pixel;
    ++kept;
  }
  out.points.resize(kept);
  out.pixels.resize(kept);
}

}  // namespace stair_passes
}  // namespace stairnet
