#include "stairnet/synth/shader.hpp"

#include <algorithm>

#include "stairnet/synth/procedural_material.hpp"

namespace stairnet {
namespace synth {

void Shader::shade(const Scene& scene, const CameraView& view, const Appearance& appearance,
                   const cv::Mat& depth, const cv::Mat& face_index, cv::Mat& bgr) {
  const PinholeIntrinsics& k = view.intrinsics;
  const Eigen::Matrix3d camera_to_stair = view.stair_from_camera.linear();
  const Eigen::Vector3d camera_position = view.stair_from_camera.translation();
  const Eigen::Vector3d light = appearance.light_direction.normalized();

  faces_.resize(scene.faces.size());
  for (std::size_t f = 0; f < scene.faces.size(); ++f) {
    const Face& face = scene.faces[f];
    FaceShading& shading = faces_[f];
    shading.light = static_cast<float>(appearance.ambient +
                                       appearance.diffuse * std::max(0.0, face.normal.dot(light)));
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
    shading.material = &scene.materials[face.material];
  }

  bgr.create(face_index.size(), CV_8UC3);
  const auto falloff = static_cast<float>(appearance.light_falloff);
  const auto inv_fx = static_cast<float>(1.0 / k.fx), inv_fy = static_cast<float>(1.0 / k.fy);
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
      const float brightness = 255.0f * face.light / (1.0f + falloff * z * z);
      const cv::Vec3f color = materialAlbedo(*face.material, s, t) * brightness;
      out[u] = cv::Vec3b(cv::saturate_cast<std::uint8_t>(color[0]),
                         cv::saturate_cast<std::uint8_t>(color[1]),
                         cv::saturate_cast<std::uint8_t>(color[2]));
    }
  }
}

}  // namespace synth
}  // namespace stairnet
