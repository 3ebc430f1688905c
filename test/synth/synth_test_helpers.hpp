#pragma once

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "stairnet/synth/scene.hpp"
#include "stairnet/synth/scene_faces.hpp"

namespace stairnet {
namespace synth {
namespace test {

// A fresh, empty folder under the system temp folder, removed when the object goes.
class TempFolder {
 public:
  explicit TempFolder(const std::string& name) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("stairnet_synth_" + name + "_" + (info ? std::string(info->name()) : "") + "_" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  std::string str() const { return path_.string(); }
  std::string operator/(const std::string& child) const { return (path_ / child).string(); }

 private:
  std::filesystem::path path_;
};

inline std::string readFile(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
}

// A rectangle face: corner, corner + a, corner + a + b, corner + b; normal a x b.
inline Face rectangleFace(const Eigen::Vector3d& corner, const Eigen::Vector3d& a,
                          const Eigen::Vector3d& b, SurfaceClass surface = kBackground,
                          int step = 0) {
  std::vector<Face> faces;
  addRectangle(faces, corner, a, b, surface, step, kWallMaterial);
  return faces.at(0);
}

// A camera at the stair-frame origin looking along +x (optical z = stair x), no tilt.
inline Eigen::Isometry3d cameraLookingAlongX() {
  Eigen::Matrix3d rotation;
  rotation << 0, 0, 1,  //
      -1, 0, 0,         //
      0, -1, 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation;
  return pose;
}

}  // namespace test
}  // namespace synth
}  // namespace stairnet
