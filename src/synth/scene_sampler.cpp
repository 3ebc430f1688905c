#include "stairnet/synth/scene_sampler.hpp"

#include <algorithm>
#include <cmath>

#include "stairnet/synth/randomized_appearance.hpp"
#include "stairnet/synth/seeded_random.hpp"
#include "stairnet/synth/stair_geometry.hpp"

namespace stairnet {
namespace synth {

namespace {

constexpr double kDegrees = 180.0 / M_PI;

cv::Vec3f scaled(const cv::Vec3f& color, double factor) {
  return {static_cast<float>(std::min(1.0, color[0] * factor)),
          static_cast<float>(std::min(1.0, color[1] * factor)),
          static_cast<float>(std::min(1.0, color[2] * factor))};
}

cv::Vec3f jittered(SeededRandom& random, const cv::Vec3f& color, double amount) {
  cv::Vec3f out;
  for (int c = 0; c < 3; ++c) {
    out[c] = static_cast<float>(std::clamp(color[c] + random.uniform(-amount, amount), 0.0, 1.0));
  }
  return out;
}

void sampleAppearance(SeededRandom& random, Appearance& look) {
  static const MaterialKind kStairKinds[] = {MaterialKind::kWood, MaterialKind::kStone,
                                             MaterialKind::kCarpet, MaterialKind::kConcrete,
                                             MaterialKind::kTiles};
  static const MaterialKind kFloorKinds[] = {MaterialKind::kTiles,    MaterialKind::kTiles,
                                             MaterialKind::kConcrete, MaterialKind::kWood,
                                             MaterialKind::kStone,    MaterialKind::kCarpet};
  look.stair = sampleMaterial(random, kStairKinds[random.integer(0, 4)]);
  look.floor = sampleMaterial(random, kFloorKinds[random.integer(0, 5)]);
  look.walls =
      sampleMaterial(random, random.chance(0.75) ? MaterialKind::kPaint : MaterialKind::kConcrete);
  look.door =
      sampleMaterial(random, random.chance(0.6) ? MaterialKind::kWood : MaterialKind::kPaint);
  look.box =
      sampleMaterial(random, random.chance(0.5) ? MaterialKind::kWood : MaterialKind::kPaint);
  const double level = random.uniform01();
  if (level < 0.5) {
    look.lighting = LightingLevel::kAmbient;
    look.ambient = random.uniform(0.4, 0.6);
    look.diffuse = random.uniform(0.35, 0.6);
    look.light_falloff = random.uniform(0.0, 0.01);
    look.rgb_noise_sigma = random.uniform(1.0, 3.0);
  } else if (level < 0.8) {
    look.lighting = LightingLevel::kDim;
    look.ambient = random.uniform(0.2, 0.32);
    look.diffuse = random.uniform(0.2, 0.35);
    look.light_falloff = random.uniform(0.01, 0.03);
    look.rgb_noise_sigma = random.uniform(2.0, 5.0);
  } else {
    look.lighting = LightingLevel::kDark;
    look.ambient = random.uniform(0.07, 0.13);
    look.diffuse = random.uniform(0.08, 0.16);
    look.light_falloff = random.uniform(0.03, 0.08);
    look.rgb_noise_sigma = random.uniform(3.0, 8.0);
  }
  const double azimuth = random.uniform(-M_PI, M_PI);
  const double elevation = random.uniform(30.0, 80.0) / kDegrees;
  look.light_direction = {std::cos(elevation) * std::cos(azimuth),
                          std::cos(elevation) * std::sin(azimuth), std::sin(elevation)};
  look.blur_sigma = random.uniform(0.3, 1.1);
  look.depth_noise_k = random.uniform(1.5, 4.0);
}

}  // namespace

MaterialSpec sampleMaterial(SeededRandom& random, MaterialKind kind) {
  MaterialSpec material;
  material.kind = kind;
  material.seed = random.next();
  switch (kind) {
    case MaterialKind::kWood: {
      const cv::Vec3f base = jittered(random, {0.25f, 0.42f, 0.62f}, 0.08);
      material.color = scaled(base, random.uniform(0.6, 1.25));
      material.secondary = scaled(material.color, random.uniform(0.5, 0.75));
      material.scale = static_cast<float>(random.uniform(0.08, 0.22));
      break;
    }
    case MaterialKind::kStone: {
      const double grey = random.uniform(0.4, 0.75);
      material.color = jittered(random, cv::Vec3f::all(static_cast<float>(grey)), 0.06);
      material.secondary = scaled(material.color, random.uniform(0.6, 1.3));
      break;
    }
    case MaterialKind::kCarpet: {
      static const cv::Vec3f kPalette[] = {{0.15f, 0.15f, 0.5f}, {0.5f, 0.25f, 0.15f},
                                           {0.4f, 0.4f, 0.4f},   {0.2f, 0.4f, 0.25f},
                                           {0.5f, 0.6f, 0.65f},  {0.08f, 0.08f, 0.1f}};
      const cv::Vec3f base = kPalette[random.integer(0, 5)];
      material.color = scaled(jittered(random, base, 0.04), random.uniform(0.7, 1.15));
      material.secondary = scaled(material.color, random.uniform(0.55, 0.8));
      break;
    }
    case MaterialKind::kConcrete: {
      const double grey = random.uniform(0.45, 0.7);
      material.color = jittered(random, cv::Vec3f::all(static_cast<float>(grey)), 0.03);
      material.secondary = scaled(material.color, random.uniform(0.75, 1.2));
      break;
    }
    case MaterialKind::kTiles: {
      static const cv::Vec3f kPalette[] = {{0.85f, 0.85f, 0.85f},
                                           {0.7f, 0.78f, 0.82f},
                                           {0.55f, 0.55f, 0.55f},
                                           {0.25f, 0.35f, 0.6f},
                                           {0.3f, 0.3f, 0.32f}};
      material.color = jittered(random, kPalette[random.integer(0, 4)], 0.05);
      material.secondary = scaled(material.color, random.chance(0.7) ? random.uniform(0.35, 0.6)
                                                                     : random.uniform(1.3, 1.8));
      material.scale = static_cast<float>(random.uniform(0.2, 0.6));
      break;
    }
    case MaterialKind::kPaint: {
      const double light = random.uniform(0.55, 0.92);
      material.color = jittered(random, cv::Vec3f::all(static_cast<float>(light)), 0.08);
      material.secondary = scaled(material.color, random.uniform(0.85, 1.0));
      break;
    }
    default:
      sampleRandomizedMaterial(random, material);
      break;
  }
  return material;
}

SceneParameters sampleScene(std::uint64_t seed, const PinholeIntrinsics& intrinsics,
                            const SceneRanges& ranges) {
  SeededRandom random(deriveSeed(seed, 0, 1));
  SceneParameters p;
  p.seed = seed;
  p.intrinsics = intrinsics;

  StairShape& stair = p.stair;
  stair.step_count = random.integer(ranges.min_steps, ranges.max_steps);
  stair.rise = random.uniform(ranges.min_rise, ranges.max_rise);
  stair.run = random.uniform(ranges.min_run, ranges.max_run);
  stair.width = random.uniform(ranges.min_width, ranges.max_width);
  stair.nosing =
      random.chance(0.4) ? random.uniform(0.5 * ranges.max_nosing, ranges.max_nosing) : 0.0;
  stair.nosing_thickness = random.uniform(0.02, 0.04);
  stair.side_walls = random.chance(0.5);
  p.direction = random.chance(ranges.probability_descending) ? StairDirection::kDescending
                                                             : StairDirection::kAscending;
  const bool ascending = p.direction == StairDirection::kAscending;
  p.side_clearance = stair.side_walls ? 0.0 : random.uniform(0.5, 2.5);
  p.ceiling_height = random.uniform(2.3, 3.2);

  CameraPlacement& camera = p.camera;
  camera.height = random.uniform(ranges.min_camera_height, ranges.max_camera_height);
  camera.distance = random.uniform(
      ranges.min_distance,
      ascending ? ranges.max_distance
                : std::max(ranges.min_distance,
                           std::min(ranges.max_distance, ranges.max_descending_distance)));
  camera.yaw_deg = random.uniform(-ranges.max_yaw_deg, ranges.max_yaw_deg);
  camera.roll_deg = std::clamp(random.normal(0.0, 1.0), -ranges.max_roll_deg, ranges.max_roll_deg);
  stair.landing_depth =
      ascending ? random.uniform(1.0, 3.0) : camera.distance + random.uniform(1.5, 3.0);
  stair.lower_floor_depth =
      ascending ? camera.distance + random.uniform(1.5, 3.0) : random.uniform(1.5, 4.0);

  // Aim: the view axis crosses the first nosing line at `target` across the flight.
  const double half_width = 0.5 * stair.width;
  const double target = random.uniform(-0.35, 0.35) * stair.width;
  const double drift = camera.distance * std::tan(camera.yaw_deg / kDegrees);
  const double room_half = half_width + p.side_clearance;
  // Descending, the camera stands on the landing; ascending, anywhere on the floor.
  const double lateral_limit = std::max(0.0, (ascending ? room_half : half_width) - 0.15);
  camera.lateral =
      std::clamp(ascending ? target - drift : target + drift, -lateral_limit, lateral_limit);

  // Pitch towards a point part-way along the flight, with scatter; sometimes anywhere.
  const StairLayout layout(stair);
  const int top = stair.step_count;
  const double along = random.uniform(0.1, 0.6);
  double aim_pitch;
  if (ascending) {
    const double x = along * layout.nosingX(top), z = along * layout.treadHeight(top);
    aim_pitch = std::atan2(z - (layout.floorHeight() + camera.height), camera.distance + x);
  } else {
    const double x = layout.nosingX(top) - along * layout.nosingX(top);
    const double z = layout.treadHeight(top) - along * layout.treadHeight(top) - stair.rise;
    aim_pitch = std::atan2(z - (layout.treadHeight(top) + camera.height),
                           camera.distance + layout.nosingX(top) - x);
  }
  const double scatter = random.normal(0.0, 7.0);
  const double anywhere = random.uniform(ranges.min_pitch_deg, ranges.max_pitch_deg);
  camera.pitch_deg = random.chance(0.15) ? anywhere
                                         : std::clamp(aim_pitch * kDegrees + scatter,
                                                      ranges.min_pitch_deg, ranges.max_pitch_deg);

  sampleAppearance(random, p.appearance);

  Distractors& extra = p.distractors;
  extra.door = random.chance(0.5);
  extra.door_height = random.uniform(1.9, 2.1);
  extra.door_width = random.uniform(0.8, 1.0);
  // Ascending, the door stands on the landing, so it must fit its width.
  const double door_room = ascending ? half_width : room_half;
  extra.door_width = std::min(extra.door_width, 2.0 * door_room - 0.1);
  const double door_limit = std::max(0.0, door_room - 0.5 * extra.door_width - 0.02);
  extra.door_offset = random.uniform(-door_limit, door_limit);

  extra.box = random.chance(0.4);
  extra.box_size = {random.uniform(0.25, 0.7), random.uniform(0.25, 0.7), random.uniform(0.2, 0.7)};
  extra.box_yaw_deg = random.uniform(0.0, 90.0);
  const double radius = 0.5 * std::hypot(extra.box_size.x(), extra.box_size.y());
  double x_lo, x_hi;
  if (ascending) {
    // Between the camera and the first riser (it may hide parts of the stair lines).
    x_lo = -camera.distance + 0.4 + radius;
    x_hi = -0.05 - radius;
  } else {
    // On the lower floor in front of the flight.
    x_lo = -stair.lower_floor_depth + 0.05 + radius;
    x_hi = -0.05 - radius;
  }
  const double y_limit = room_half - radius - 0.02;
  const double box_x = random.uniform(x_lo, x_hi), box_y = random.uniform(-y_limit, y_limit);
  extra.box_center = {box_x, box_y, layout.floorHeight()};
  if (x_lo > x_hi || y_limit < 0.0) extra.box = false;
  return p;
}

}  // namespace synth
}  // namespace stairnet
