#include "stairnet/synth/rasterizer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stairnet {
namespace synth {

namespace {

constexpr int kMaxClippedVertices = 8;

struct ClippedPolygon {
  std::array<Eigen::Vector3d, kMaxClippedVertices> vertices;
  int count = 0;
};

// Sutherland-Hodgman against z >= near.
void clipNear(const std::array<Eigen::Vector3d, 4>& input, double near, ClippedPolygon& out) {
  out.count = 0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d& a = input[i];
    const Eigen::Vector3d& b = input[(i + 1) % 4];
    const bool a_in = a.z() >= near, b_in = b.z() >= near;
    if (a_in) out.vertices[out.count++] = a;
    if (a_in != b_in) {
      const double t = (near - a.z()) / (b.z() - a.z());
      out.vertices[out.count++] = a + t * (b - a);
    }
  }
}

}  // namespace

void Rasterizer::render(const Scene& scene, const CameraView& view, cv::Mat& depth,
                        cv::Mat& face_index) {
  const PinholeIntrinsics& k = view.intrinsics;
  if (!k.valid()) throw std::invalid_argument("Rasterizer: camera intrinsics are not valid");
  if (scene.faces.size() >= 65535) {
    throw std::invalid_argument("Rasterizer: " + std::to_string(scene.faces.size()) +
                                " faces do not fit the 16-bit face map");
  }
  const int width = k.width, height = k.height;
  inverse_depth_.create(height, width, CV_32F);
  inverse_depth_.setTo(0.0f);
  face_index.create(height, width, CV_16U);
  face_index.setTo(0);

  const Eigen::Isometry3d camera_from_stair = view.stair_from_camera.inverse();
  const Eigen::Matrix3d rotation = camera_from_stair.linear();
  const Eigen::Vector3d translation = camera_from_stair.translation();
  plane_coefficients_.assign(scene.faces.size(), Eigen::Vector3d::Zero());
  ClippedPolygon polygon;
  std::array<double, kMaxClippedVertices> px{}, py{};

  for (std::size_t f = 0; f < scene.faces.size(); ++f) {
    const Face& face = scene.faces[f];
    const Eigen::Vector3d normal = rotation * face.normal;
    const double offset = face.offset + normal.dot(translation);
    // The camera (origin) must be on the front side: normal . 0 > offset.
    if (offset >= -1e-9) continue;
    std::array<Eigen::Vector3d, 4> corners;
    for (int i = 0; i < 4; ++i) corners[i] = rotation * face.corners[i] + translation;
    clipNear(corners, kNearPlane, polygon);
    if (polygon.count < 3) continue;
    double min_y = 1e300, max_y = -1e300;
    for (int i = 0; i < polygon.count; ++i) {
      px[i] = k.fx * polygon.vertices[i].x() / polygon.vertices[i].z() + k.cx;
      py[i] = k.fy * polygon.vertices[i].y() / polygon.vertices[i].z() + k.cy;
      min_y = std::min(min_y, py[i]);
      max_y = std::max(max_y, py[i]);
    }
    const int row_begin = std::max(0, static_cast<int>(std::ceil(min_y)));
    const int row_end = std::min(height - 1, static_cast<int>(std::floor(max_y)));
    if (row_begin > row_end) continue;
    // 1/z = a*u + b*v + c over the plane normal . p = offset, with p = z * K^-1 [u v 1].
    const double a = normal.x() / (k.fx * offset);
    const double b = normal.y() / (k.fy * offset);
    const double c = (normal.z() - normal.x() * k.cx / k.fx - normal.y() * k.cy / k.fy) / offset;
    plane_coefficients_[f] = {a, b, c};
    const auto id = static_cast<std::uint16_t>(f + 1);
    for (int v = row_begin; v <= row_end; ++v) {
      // The convex polygon's span on this row: the extreme crossings of its edges.
      double left = 1e300, right = -1e300;
      for (int i = 0; i < polygon.count; ++i) {
        const int j = i + 1 == polygon.count ? 0 : i + 1;
        const double y0 = py[i], y1 = py[j];
        if ((v < y0 && v < y1) || (v > y0 && v > y1)) continue;
        double x;
        if (y0 == y1) {
          left = std::min(left, std::min(px[i], px[j]));
          right = std::max(right, std::max(px[i], px[j]));
          continue;
        }
        x = px[i] + (v - y0) * (px[j] - px[i]) / (y1 - y0);
        left = std::min(left, x);
        right = std::max(right, x);
      }
      if (left > right) continue;
      const int col_begin = std::max(0, static_cast<int>(std::ceil(left)));
      const int col_end = std::min(width - 1, static_cast<int>(std::floor(right)));
      if (col_begin > col_end) continue;
      float* inv_row = inverse_depth_.ptr<float>(v);
      std::uint16_t* id_row = face_index.ptr<std::uint16_t>(v);
      const double row_c = b * v + c;
      for (int u = col_begin; u <= col_end; ++u) {
        const auto inverse = static_cast<float>(a * u + row_c);
        if (inverse > inv_row[u]) {
          inv_row[u] = inverse;
          id_row[u] = id;
        }
      }
    }
  }

  // The visible face's plane, evaluated in double precision: the stored depth is the ray-plane
  // intersection rounded once to float.
  depth.create(height, width, CV_32F);
  for (int v = 0; v < height; ++v) {
    const std::uint16_t* id_row = face_index.ptr<std::uint16_t>(v);
    float* depth_row = depth.ptr<float>(v);
    for (int u = 0; u < width; ++u) {
      if (id_row[u] == 0) {
        depth_row[u] = 0.0f;
        continue;
      }
      const Eigen::Vector3d& plane = plane_coefficients_[id_row[u] - 1];
      depth_row[u] = static_cast<float>(1.0 / (plane.x() * u + plane.y() * v + plane.z()));
    }
  }
}

void labelPixels(const Scene& scene, const cv::Mat& face_index, cv::Mat& class_mask,
                 cv::Mat& step_mask) {
  class_mask.create(face_index.size(), CV_8U);
  step_mask.create(face_index.size(), CV_8U);
  for (int v = 0; v < face_index.rows; ++v) {
    const std::uint16_t* ids = face_index.ptr<std::uint16_t>(v);
    std::uint8_t* classes = class_mask.ptr<std::uint8_t>(v);
    std::uint8_t* steps = step_mask.ptr<std::uint8_t>(v);
    for (int u = 0; u < face_index.cols; ++u) {
      if (ids[u] == 0) {
        classes[u] = kBackground;
        steps[u] = 0;
      } else {
        const Face& face = scene.faces[ids[u] - 1];
        classes[u] = face.surface;
        steps[u] = face.step;
      }
    }
  }
}

}  // namespace synth
}  // namespace stairnet
