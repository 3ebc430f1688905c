#include "stairnet/synth/shader.hpp"

#include <algorithm>
#include <cmath>

#include "stairnet/synth/procedural_material.hpp"

namespace stairnet {
namespace synth {

void Shader::shade(const Scene& scene, const CameraView& view, const Appearance& appearance,
                   const cv::Mat& depth, const cv::Mat& face_index, cv::Mat& bgr) {
  const PinholeIntrinsics& k = view.intrinsics;
  const Eigen::Matrix3d camera_to_stair = view.stair_from_camera.linear();
  const Eigen::Vector3d camera_position = view.stair_from_camera.translation();
  const Eigen::Vector3d light = appearance.light_direction.normalized();
  const bool sun = appearance.sun_shadows;
  const bool headlamp = appearance.lighting == LightingLevel::kHeadlamp;
  if (sun) shadow_map_.build(scene, view, depth, light);

  faces_.resize(scene.faces.size());
  for (std::size_t f = 0; f < scene.faces.size(); ++f) {
    const Face& face = scene.faces[f];
    FaceShading& shading = faces_[f];
    const double cosine = face.normal.dot(light);
    shading.light =
        static_cast<float>(appearance.ambient + appearance.diffuse * std::max(0.0, cosine));
    shading.ambient = static_cast<float>(appearance.ambient);
    // A texel's depth spread over a surface turned by theta from the light: texel * tan(theta).
    shading.shadow_bias =
        sun && cosine > 0.02
            ? static_cast<float>(
                  0.004 + shadow_map_.texelSize() *
                              (1.5 + std::min(8.0, std::sqrt(1.0 - cosine * cosine) / cosine)))
            : 0.0f;
    // p . axis = C . axis + z * (R r) . axis = C . axis + z * r . (R^T axis).
    const Eigen::Vector3d s_dir = camera_to_stair.transpose() * face.u_axis;
    const Eigen::Vector3d t_dir = camera_to_stair.transpose() * face.v_axis;
    shading.s_base = static_cast<float>(camera_position.dot(face.u_axis));
    shading.s_dx = static_cast<float>(s_dir.x());
    shading.s_dy = static_cast<float>(s_dir.y());
    shading.s_dz = static_cast<float>(s_dir.z());
    shading.t_base = static_cast<float>(camera_position.dot(face.v_axis));
    shading.t_dx = static_cast<float>(t_dir.x());
    shading.t_dy = static_cast<float>(t_dir.y());
    shading.t_dz = static_cast<float>(t_dir.z());
    shading.trim_begin = face.trim_begin;
    shading.trim_end = face.trim_end;
    shading.camera_normal = (camera_to_stair.transpose() * face.normal).cast<float>();
    shading.material = &scene.materials[face.material];
    shading.trim = &scene.materials[kTrimMaterial];
  }

  bgr.create(face_index.size(), CV_8UC3);
  const auto falloff = static_cast<float>(appearance.light_falloff);
  const auto ambient = static_cast<float>(appearance.ambient);
  const auto diffuse = static_cast<float>(appearance.diffuse);
  const auto inv_fx = static_cast<float>(1.0 / k.fx), inv_fy = static_cast<float>(1.0 / k.fy);
  const Eigen::Matrix3f rotation = camera_to_stair.cast<float>();
  const Eigen::Vector3f origin = camera_position.cast<float>();
  for (int v = 0; v < face_index.rows; ++v) {
    const std::uint16_t* ids = face_index.ptr<std::uint16_t>(v);
    const float* z_row = depth.ptr<float>(v);
    cv::Vec3b* out = bgr.ptr<cv::Vec3b>(v);
    const float ry = (static_cast<float>(v) - static_cast<float>(k.cy)) * inv_fy;
    for (int u = 0; u < face_index.cols; ++u) {
      if (ids[u] == 0) {
        out[u] = cv::Vec3b(8, 8, 8);
        continue;
      }
      const FaceShading& face = faces_[ids[u] - 1];
      const float z = z_row[u];
      const float rx = (static_cast<float>(u) - static_cast<float>(k.cx)) * inv_fx;
      const float s = face.s_base + z * (face.s_dx * rx + face.s_dy * ry + face.s_dz);
      const float t = face.t_base + z * (face.t_dx * rx + face.t_dy * ry + face.t_dz);
      float light_level = face.light;
      if (face.shadow_bias > 0.0f &&
          !shadow_map_.lit(origin + z * (rotation * Eigen::Vector3f(rx, ry, 1.0f)),
                           face.shadow_bias)) {
        light_level = face.ambient;
      }
      if (headlamp) {
        const Eigen::Vector3f& n = face.camera_normal;
        const float towards = -(n.x() * rx + n.y() * ry + n.z()) / std::sqrt(rx * rx + ry * ry + 1);
        light_level = ambient + diffuse * std::max(0.0f, towards);
      }
      const bool trimmed = t >= face.trim_begin && t < face.trim_end;
      const float brightness = 255.0f * light_level / (1.0f + falloff * z * z);
      const cv::Vec3f color =
          materialAlbedo(trimmed ? *face.trim : *face.material, s, t) * brightness;
      out[u] = cv::Vec3b(cv::saturate_cast<std::uint8_t>(color[0]),
                         cv::saturate_cast<std::uint8_t>(color[1]),
                         cv::saturate_cast<std::uint8_t>(color[2]));
    }
  }
}

}  // namespace synth
}  // namespace stairnet
