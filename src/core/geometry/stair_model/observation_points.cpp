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
  const int width = intrinsics.width, height = intrinsics.height;
  // Every point is written and kept only where it is finite and inside the image: no branch
  // per point (a dropped point is overwritten by the next).
  const SurfacePoint* const cloud_points = cloud.points.data();
  const std::size_t count = cloud.points.size();
  for (std::size_t i = 0; i < count; ++i) {
    const SurfacePoint& p = cloud_points[i];
    const cv::Point& pixel = pixels[i];
    const bool finite = std::isfinite(p.x) & std::isfinite(p.y) & std::isfinite(p.z);
    const bool inside = (pixel.x >= 0) & (pixel.y >= 0) & (pixel.x < width) & (pixel.y < height);
    points[kept] = rotation * Eigen::Vector3f(p.x, p.y, p.z) + translation;
    kept_pixels[kept] = pixel;
    kept += static_cast<std::size_t>(finite & inside);
  }
  out.points.resize(kept);
  out.pixels.resize(kept);
}

}  // namespace stair_passes
}  // namespace stairnet
