#include "stairnet/synth/scene_faces.hpp"

#include <cmath>

namespace stairnet {
namespace synth {

void addRectangle(std::vector<Face>& faces, const Eigen::Vector3d& corner, const Eigen::Vector3d& a,
                  const Eigen::Vector3d& b, SurfaceClass surface, int step, MaterialSlot material) {
  if (a.squaredNorm() <= 0.0 || b.squaredNorm() <= 0.0) return;
  Face face;
  face.corners = {corner, corner + a, corner + a + b, corner + b};
  face.normal = a.cross(b).normalized();
  face.offset = face.normal.dot(corner);
  face.u_axis = a.normalized();
  face.v_axis = b.normalized();
  face.surface = surface;
  face.step = static_cast<std::uint8_t>(step);
  face.material = material;
  faces.push_back(face);
}

void addOrientedBox(std::vector<Face>& faces, const Eigen::Vector3d& center,
                    const Eigen::Vector3d& size, double yaw_deg, double pitch_deg,
                    MaterialSlot material) {
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(pitch_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()))
          .toRotationMatrix();
  const Eigen::Vector3d x = rotation.col(0) * size.x(), y = rotation.col(1) * size.y();
  const Eigen::Vector3d z = rotation.col(2) * size.z();
  const Eigen::Vector3d low = center - 0.5 * (x + y + z);  // corner at -x -y -z
  // Each face's normal (a x b) points out of the box.
  addRectangle(faces, low, y, x, kBackground, 0, material);      // -z
  addRectangle(faces, low + z, x, y, kBackground, 0, material);  // +z
  addRectangle(faces, low, x, z, kBackground, 0, material);      // -y
  addRectangle(faces, low + y, z, x, kBackground, 0, material);  // +y
  addRectangle(faces, low, z, y, kBackground, 0, material);      // -x
  addRectangle(faces, low + x, y, z, kBackground, 0, material);  // +x
}

}  // namespace synth
}  // namespace stairnet
