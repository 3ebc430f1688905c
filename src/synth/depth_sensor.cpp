#include "stairnet/synth/depth_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "stairnet/synth/seeded_random.hpp"

namespace stairnet {
namespace synth {

void DepthSensor::simulate(const cv::Mat& clean_depth, const cv::Mat& clean_bgr,
                           const cv::Mat& face_index, const Scene& scene, const CameraView& view,
                           const DepthSensorSettings& settings, std::uint64_t seed,
                           cv::Mat& depth_mm) {
  if (clean_depth.type() != CV_32F || clean_bgr.type() != CV_8UC3 || face_index.type() != CV_16U ||
      clean_depth.size() != clean_bgr.size() || clean_depth.size() != face_index.size()) {
    throw std::invalid_argument(
        "DepthSensor: expected CV_32F depth, CV_8UC3 image and CV_16U face map of one size");
  }
  const Eigen::Matrix3d camera_from_stair = view.stair_from_camera.linear().transpose();
  camera_normals_.resize(scene.faces.size());
  dropouts_.resize(scene.faces.size());
  for (std::size_t f = 0; f < scene.faces.size(); ++f) {
    camera_normals_[f] = (camera_from_stair * scene.faces[f].normal).cast<float>();
    dropouts_[f] = scene.materials[scene.faces[f].material].depth_dropout;
  }
  const PinholeIntrinsics& k = view.intrinsics;
  const int width = clean_depth.cols, height = clean_depth.rows;
  depth_mm.create(height, width, CV_16U);
  PixelNoise noise(seed);
  const auto sigma_scale = static_cast<float>(0.001 * settings.noise_k);
  const auto edge_abs = static_cast<float>(settings.edge_abs);
  const auto edge_rel = static_cast<float>(settings.edge_rel);
  const auto min_range = static_cast<float>(settings.min_range);
  const auto max_range = static_cast<float>(settings.max_range);
  const auto dark_level = static_cast<float>(settings.dark_level);
  const auto dark_dropout = static_cast<float>(settings.dark_dropout);
  const auto speckle = static_cast<float>(settings.speckle_dropout);
  const auto grazing = static_cast<float>(settings.grazing_cosine);
  const auto inv_fx = static_cast<float>(1.0 / k.fx), inv_fy = static_cast<float>(1.0 / k.fy);
  const int shadow_span = std::max(0, settings.max_shadow_px) + 1;
  const auto flying = static_cast<float>(settings.flying_pixels);
  const auto step = static_cast<float>(settings.disparity_step_px);
  const auto focal_baseline = static_cast<float>(settings.stereo_focal_baseline);

  for (int v = 0; v < height; ++v) {
    const float* z_row = clean_depth.ptr<float>(v);
    const float* z_up = clean_depth.ptr<float>(std::max(v - 1, 0));
    const float* z_down = clean_depth.ptr<float>(std::min(v + 1, height - 1));
    const cv::Vec3b* color = clean_bgr.ptr<cv::Vec3b>(v);
    const std::uint16_t* ids = face_index.ptr<std::uint16_t>(v);
    std::uint16_t* out = depth_mm.ptr<std::uint16_t>(v);
    const float ry = (static_cast<float>(v) - static_cast<float>(k.cy)) * inv_fy;
    for (int u = 0; u < width; ++u) {
      // One draw per pixel whatever happens to it, so the noise pattern depends only on the seed.
      const std::uint64_t bits = noise.next();
      const float z = z_row[u];
      out[u] = 0;
      if (ids[u] == 0 || z < min_range || z > max_range) continue;
      const float threshold = edge_abs + edge_rel * z;
      const float left = z_row[std::max(u - 1, 0)], right = z_row[std::min(u + 1, width - 1)];
      const float jump = std::max(std::max(std::fabs(left - z), std::fabs(right - z)),
                                  std::max(std::fabs(z_up[u] - z), std::fabs(z_down[u] - z)));
      const float uniform = PixelNoise::unit(static_cast<std::uint32_t>(bits >> 32));
      if (jump > threshold) {
        // A flying pixel: the stereo match mixes the two sides of the edge.
        if (uniform < flying) {
          float other = left;
          for (const float neighbour : {right, z_up[u], z_down[u]}) {
            if (std::fabs(neighbour - z) > std::fabs(other - z)) other = neighbour;
          }
          const float mixed = z + PixelNoise::unit(static_cast<std::uint32_t>(bits)) * (other - z);
          if (other > 0.0f && mixed >= min_range && mixed <= max_range) {
            out[u] = static_cast<std::uint16_t>(std::lround(mixed * 1000.0f));
          }
        }
        continue;
      }
      if (uniform < speckle) continue;
      const float luminance = 0.114f * color[u][0] + 0.587f * color[u][1] + 0.299f * color[u][2];
      if (luminance < dark_level && uniform < speckle + dark_dropout) continue;
      if (uniform < speckle + dropouts_[ids[u] - 1]) continue;
      const Eigen::Vector3f& normal = camera_normals_[ids[u] - 1];
      const float rx = (static_cast<float>(u) - static_cast<float>(k.cx)) * inv_fx;
      const float cosine = std::fabs(normal.x() * rx + normal.y() * ry + normal.z()) /
                           std::sqrt(rx * rx + ry * ry + 1.0f);
      if (cosine < grazing) continue;
      const float sigma = sigma_scale * z * z;
      float measured = z + sigma * PixelNoise::approxNormal(static_cast<std::uint32_t>(bits));
      if (step > 0.0f && measured > 0.0f) {
        // Disparity focal_baseline / z, rounded to the matcher's subpixel step.
        const float disparity = std::round(focal_baseline / (measured * step)) * step;
        measured = disparity > 0.0f ? focal_baseline / disparity : 0.0f;
      }
      if (measured < min_range || measured > max_range) continue;
      out[u] = static_cast<std::uint16_t>(std::lround(measured * 1000.0f));
    }
    // Stereo shadow: left of a near object's left edge the right imager cannot see the far
    // surface. Width 0..max_shadow_px, drawn per edge.
    for (int u = 1; u < width; ++u) {
      const float near_z = z_row[u], far_z = z_row[u - 1];
      if (near_z <= 0.0f || far_z - near_z <= edge_abs + edge_rel * near_z) continue;
      const int span = static_cast<int>(noise.next() % static_cast<std::uint64_t>(shadow_span));
      for (int s = 1; s <= span && u - 1 - s >= 0; ++s) out[u - 1 - s] = 0;
    }
  }
}

}  // namespace synth
}  // namespace stairnet
