#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "stairnet/letterbox.hpp"
#include "stairnet/synth/frame_generator.hpp"
#include "stairnet/synth/json_writer.hpp"

namespace stairnet {
namespace synth {

// Pieces of the ground-truth JSON, reused by the dataset, sequence and frame outputs.
// Poses: {"translation": [x, y, z], "rotation": [qx, qy, qz, qw]} (ROS order), parent_from_child.
void writePose(JsonWriter& json, const Eigen::Isometry3d& parent_from_child);
void writeIntrinsics(JsonWriter& json, const PinholeIntrinsics& intrinsics);
// Shape, direction, stair pose in the world, and per step the riser and tread planes
// ([nx, ny, nz, d] with n . p = d, n out of the solid) and the nosing and concave edges, in
// both the stair and the world frame.
void writeStairGeometry(JsonWriter& json, const StairGeometry& geometry);
void writeSceneParameters(JsonWriter& json, const SceneParameters& parameters);
// [{"type": "convex", "class": 0, "step": k, "start": [x, y], "end": [x, y]}, ...]
void writeLines(JsonWriter& json, const std::vector<GroundTruthLine>& lines);

// What one frame's ground truth file records besides the frame itself.
struct FrameRecord {
  long long index = 0;
  bool has_stamp = false;
  double stamp = 0.0;                                      // seconds from the start of a sequence
  std::vector<std::pair<std::string, std::string>> files;  // role -> path relative to the output
  std::vector<std::pair<std::string, Eigen::Isometry3d>> poses;  // extra named poses
  const Letterbox* letterbox = nullptr;  // dataset samples: the letterbox and the input lines
};

std::string frameGroundTruthJson(const SyntheticFrame& frame, const FrameRecord& record);

}  // namespace synth
}  // namespace stairnet
