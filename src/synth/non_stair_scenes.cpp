#include "stairnet/synth/non_stair_scenes.hpp"

#include <algorithm>
#include <cmath>

#include "stairnet/synth/scene_sampler.hpp"
#include "stairnet/synth/seeded_random.hpp"
#include "stairnet/synth/stair_geometry.hpp"

namespace stairnet {
namespace synth {
namespace {

// A piece of furniture is a few boxes placed relative to the piece's centre on the floor, then
// turned by its yaw about that centre.
struct Piece {
  Eigen::Vector3d centre;
  double yaw_rad;
  std::vector<BoxSpec>* boxes;

  void add(double x, double y, double z, double sx, double sy, double sz) const {
    const Eigen::Vector3d offset =
        Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d(x, y, z);
    boxes->push_back({centre + offset, {sx, sy, sz}, yaw_rad * 180.0 / M_PI});
  }
};

// One of: table, bed, sofa, shelf, chair, box, a person's legs. Seat, bed and table heights are
// those a flight's rise/run limits must tell from steps.
void addFurniture(SeededRandom& random, const Piece& piece) {
  switch (random.integer(0, 6)) {
    case 0: {  // table: top and four legs
      const double length = random.uniform(0.8, 1.6), depth = random.uniform(0.6, 0.9);
      const double height = random.uniform(0.68, 0.78);
      piece.add(0, 0, height - 0.04, depth, length, 0.04);
      for (const double sx : {-1.0, 1.0}) {
        for (const double sy : {-1.0, 1.0}) {
          piece.add(sx * (0.5 * depth - 0.05), sy * (0.5 * length - 0.05), 0, 0.05, 0.05,
                    height - 0.04);
        }
      }
      break;
    }
    case 1: {  // bed and headboard
      const double width = random.uniform(1.0, 1.8), height = random.uniform(0.45, 0.6);
      piece.add(0, 0, 0, 2.0, width, height);
      piece.add(1.04, 0, 0, 0.08, width, height + random.uniform(0.3, 0.6));
      break;
    }
    case 2: {  // sofa: seat, back, arms
      const double width = random.uniform(1.4, 2.2), seat = random.uniform(0.40, 0.46);
      piece.add(0, 0, 0, 0.9, width, seat);
      piece.add(0.55, 0, 0, 0.2, width, random.uniform(0.8, 0.9));
      for (const double side : {-1.0, 1.0}) {
        piece.add(0.05, side * (0.5 * width + 0.1), 0, 1.0, 0.2, seat + 0.18);
      }
      break;
    }
    case 3:  // shelf
      piece.add(0, 0, 0, 0.35, random.uniform(0.8, 1.2), random.uniform(1.2, 2.0));
      break;
    case 4:  // chair: seat on a solid base, back
      piece.add(0, 0, 0, 0.45, 0.45, random.uniform(0.43, 0.48));
      piece.add(0.22, 0, 0, 0.05, 0.45, random.uniform(0.85, 0.95));
      break;
    case 5: {  // box
      const double size = random.uniform(0.25, 0.7);
      piece.add(0, 0, 0, size, random.uniform(0.25, 0.7), random.uniform(0.2, 0.7));
      break;
    }
    default:  // a person standing: two legs
      for (const double side : {-0.1, 0.1}) piece.add(0, side, 0, 0.13, 0.12, 0.85);
      break;
  }
}

}  // namespace

SceneParameters sampleNonStairScene(std::uint64_t seed, const PinholeIntrinsics& intrinsics) {
  SceneRanges ranges;
  ranges.probability_descending = 0.0;
  SceneParameters p = sampleScene(seed, intrinsics, ranges);
  SeededRandom random(deriveSeed(seed, 0, 7));
  static const SceneKind kKinds[] = {SceneKind::kFloor,     SceneKind::kRamp, SceneKind::kFurniture,
                                     SceneKind::kFurniture, SceneKind::kWall, SceneKind::kDoorway};
  p.kind = kKinds[seed % 6];
  // No flight: the room alone (its floor lies at the stair frame's floor height).
  StairShape& shape = p.stair;
  shape.step_count = 0;
  CameraPlacement& camera = p.camera;
  camera.distance = random.uniform(0.5, 2.0);
  camera.pitch_deg = random.uniform(-40.0, 0.0);
  camera.yaw_deg = random.uniform(-30.0, 30.0);
  // Distance from the camera to the far wall.
  double wall = random.uniform(3.0, 6.0);
  if (p.kind == SceneKind::kWall) {
    wall = random.uniform(0.6, 1.8);
    camera.pitch_deg = random.uniform(-25.0, 5.0);
  } else if (p.kind == SceneKind::kDoorway) {
    wall = random.uniform(1.0, 3.0);
    camera.pitch_deg = random.uniform(-30.0, 5.0);
  }
  const double wall_x = wall - camera.distance;  // stair frame: the camera is at x = -distance
  const StairLayout layout(shape);
  shape.landing_depth = wall_x - layout.nosingX(0);
  shape.lower_floor_depth = camera.distance + random.uniform(1.5, 3.0);
  const double floor_z = layout.floorHeight();
  const double room_half = 0.5 * shape.width + p.side_clearance;
  camera.lateral = random.uniform(-0.3, 0.3) * room_half;

  Distractors& extra = p.distractors;
  extra.box = false;
  extra.door = p.kind == SceneKind::kDoorway || (p.kind == SceneKind::kWall && random.chance(0.3));
  extra.door_width = std::min(extra.door_width, 2.0 * room_half - 0.3);
  extra.door_offset = std::clamp(camera.lateral + random.uniform(-0.5, 0.5),
                                 -room_half + 0.6 * extra.door_width + 0.1,
                                 room_half - 0.6 * extra.door_width - 0.1);
  if (extra.door) {
    // The doorway's jambs stand proud of the wall.
    for (const double side : {-1.0, 1.0}) {
      extra.furniture.push_back(
          {{wall_x - 0.06, extra.door_offset + side * (0.5 * extra.door_width + 0.05), floor_z},
           {0.12, 0.1, extra.door_height + 0.05},
           0.0});
    }
  }
  if (p.kind == SceneKind::kRamp) {
    extra.ramp_deg = random.uniform(5.0, 15.0);
    extra.ramp_start = -camera.distance + random.uniform(0.6, 2.0);
    extra.ramp_length = random.uniform(1.5, 3.0);
  }
  if (p.kind == SceneKind::kFloor && random.chance(0.6)) {
    // A rug: a thin box on the floor.
    extra.furniture.push_back(
        {{-camera.distance + random.uniform(0.8, 2.5), random.uniform(-0.5, 0.5), floor_z},
         {random.uniform(0.8, 2.0), random.uniform(0.6, 1.5), random.uniform(0.008, 0.02)},
         random.uniform(0.0, 90.0)});
  }
  if (p.kind == SceneKind::kFurniture) {
    const int pieces = random.integer(1, 3);
    for (int i = 0; i < pieces; ++i) {
      const double x = -camera.distance + random.uniform(1.0, std::max(1.2, wall - 0.8));
      const double y = random.uniform(-0.6, 0.6) * room_half;
      addFurniture(random,
                   {Eigen::Vector3d(x, y, floor_z), random.uniform(-0.4, 0.4), &extra.furniture});
    }
  }
  return p;
}

SceneParameters sampleSingleStepScene(std::uint64_t seed, const PinholeIntrinsics& intrinsics) {
  return sampleScene(seed, intrinsics, singleStepRanges());
}

SceneRanges singleStepRanges() {
  SceneRanges ranges;
  ranges.min_steps = 1;
  ranges.max_steps = 1;
  ranges.min_rise = 0.08;
  ranges.max_rise = 0.22;
  ranges.max_distance = 3.0;
  ranges.probability_descending = 0.0;
  return ranges;
}

}  // namespace synth
}  // namespace stairnet
