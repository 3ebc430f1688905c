#include <algorithm>
#include <cmath>

#include "stairnet/synth/scene.hpp"

#include "stairnet/synth/open_riser_flight.hpp"
#include "stairnet/synth/scene_faces.hpp"

namespace stairnet {
namespace synth {

namespace {

// A box standing on z = bottom: four sides and the top (the bottom is never seen).
void addBox(std::vector<Face>& faces, const Eigen::Vector3d& bottom_center,
            const Eigen::Vector3d& size, double yaw_rad, MaterialSlot material) {
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double hx = 0.5 * size.x(), hy = 0.5 * size.y();
  // Base corners counter-clockwise seen from above.
  const std::array<Eigen::Vector3d, 4> base = {
      bottom_center + rotation * Eigen::Vector3d(-hx, -hy, 0),
      bottom_center + rotation * Eigen::Vector3d(hx, -hy, 0),
      bottom_center + rotation * Eigen::Vector3d(hx, hy, 0),
      bottom_center + rotation * Eigen::Vector3d(-hx, hy, 0)};
  const Eigen::Vector3d up(0, 0, size.z());
  for (int i = 0; i < 4; ++i) {
    addRectangle(faces, base[i], base[(i + 1) % 4] - base[i], up, kBackground, 0, material);
  }
  addRectangle(faces, base[0] + up, base[1] - base[0], base[3] - base[0], kBackground, 0, material);
}

// An occluder (a leg, a shoe, a rail) in its material.
void addOccluder(std::vector<Face>& faces, const Occluder& box) {
  const MaterialSlot material = box.kind == OccluderKind::kPerson ? kPersonMaterial
                                : box.kind == OccluderKind::kShoe ? kShoeMaterial
                                                                  : kRailMaterial;
  addOrientedBox(faces, box.center, box.size, box.yaw_deg, box.pitch_deg, material);
}

// Trims the face added last, if one was added since `count` faces.
void setTrim(std::vector<Face>& faces, std::size_t count, double begin, double end) {
  if (faces.size() == count) return;
  faces.back().trim_begin = static_cast<float>(begin);
  faces.back().trim_end = static_cast<float>(end);
}

}  // namespace

void buildScene(const SceneParameters& parameters, const Eigen::Isometry3d& world_from_stair,
                Scene& scene) {
  const StairShape& shape = parameters.stair;
  const StairLayout layout(shape);
  const int steps = shape.step_count;
  const double half_width = layout.halfWidth();
  const double width = shape.width;
  const double floor_z = layout.floorHeight();
  const double thickness = shape.nosing > 0.0 ? shape.nosing_thickness : 0.0;

  makeStairGeometry(shape, parameters.direction, world_from_stair, scene.geometry);
  const Appearance& look = parameters.appearance;
  scene.materials = {look.stair, look.floor,
                     look.walls, look.door,
                     look.box,   look.person,
                     look.shoe,  look.rail,
                     look.trim,  look.separate_ceiling ? look.ceiling : look.walls};

  std::vector<Face>& faces = scene.faces;
  faces.clear();
  const Eigen::Vector3d across(0, -width, 0);  // left (+y) to right, along a step
  for (int k = 1; k <= steps; ++k) {
    if (!layout.hasRiser(k)) {
      addOpenTread(faces, shape, look, k);
      continue;
    }
    const double top = layout.treadHeight(k);
    const double riser_x = layout.riserX(k);
    const double nosing_x = layout.nosingX(k);
    // Riser: normal -x (towards the approaching camera).
    std::size_t count = faces.size();
    addRectangle(faces, {riser_x, half_width, layout.treadHeight(k - 1)}, across,
                 {0, 0, layout.riserTop(k) - layout.treadHeight(k - 1)}, kRiser, k, kStairMaterial);
    if (look.trim_height > 0.0) {
      setTrim(faces, count, layout.riserTop(k) - look.trim_height, layout.riserTop(k) + 1.0);
    }
    // Tread: normal +z.
    count = faces.size();
    addRectangle(faces, {nosing_x, half_width, top}, across, {layout.treadEndX(k) - nosing_x, 0, 0},
                 kTread, k, kStairMaterial);
    if (look.trim_depth > 0.0) setTrim(faces, count, nosing_x - 1.0, nosing_x + look.trim_depth);
    if (thickness > 0.0) {
      // The overhanging board: its front and underside belong to the riser's side of the
      // nosing line, so they are labelled riser (their planes are in StepGeometry).
      count = faces.size();
      addRectangle(faces, {nosing_x, half_width, top - thickness}, across, {0, 0, thickness},
                   kRiser, k, kStairMaterial);
      if (look.trim_height > 0.0) setTrim(faces, count, top - 1.0, top + 1.0);
      addRectangle(faces, {nosing_x, half_width, top - thickness}, {shape.nosing, 0, 0}, across,
                   kRiser, k, kStairMaterial);
    }
    if (!shape.side_walls) {
      // Open sides: the solid under each tread, and the overhanging board's ends.
      for (const double side : {half_width, -half_width}) {
        const bool left = side > 0.0;
        const Eigen::Vector3d corner(riser_x, side, floor_z);
        const Eigen::Vector3d along(layout.treadEndX(k) - riser_x, 0, 0);
        const Eigen::Vector3d up(0, 0, top - floor_z);
        if (left) {
          addRectangle(faces, corner, up, along, kBackground, 0, kStairMaterial);
        } else {
          addRectangle(faces, corner, along, up, kBackground, 0, kStairMaterial);
        }
        if (thickness > 0.0) {
          const Eigen::Vector3d lip_corner(nosing_x, side, top - thickness);
          const Eigen::Vector3d lip_along(shape.nosing, 0, 0), lip_up(0, 0, thickness);
          if (left) {
            addRectangle(faces, lip_corner, lip_up, lip_along, kBackground, 0, kStairMaterial);
          } else {
            addRectangle(faces, lip_corner, lip_along, lip_up, kBackground, 0, kStairMaterial);
          }
        }
      }
    }
  }

  if (shape.open_risers) addOpenFlightSupports(faces, shape);

  // The room: floor, ceiling, side walls and the two end walls.
  const double room_half = half_width + (shape.side_walls ? 0.0 : parameters.side_clearance);
  const double room_width = 2.0 * room_half;
  const double x_min = -shape.lower_floor_depth;
  const double x_max = layout.treadEndX(steps);
  const double length = x_max - x_min;
  const double ceiling_z = layout.treadHeight(steps) + parameters.ceiling_height;
  const double wall_height = ceiling_z - floor_z;
  addRectangle(faces, {x_min, room_half, floor_z}, {0, -room_width, 0}, {length, 0, 0}, kBackground,
               0, kFloorMaterial);
  addRectangle(faces, {x_min, room_half, ceiling_z}, {length, 0, 0}, {0, -room_width, 0},
               kBackground, 0, kCeilingMaterial);
  addRectangle(faces, {x_min, room_half, floor_z}, {length, 0, 0}, {0, 0, wall_height}, kBackground,
               0, kWallMaterial);
  addRectangle(faces, {x_min, -room_half, floor_z}, {0, 0, wall_height}, {length, 0, 0},
               kBackground, 0, kWallMaterial);
  addRectangle(faces, {x_max, room_half, floor_z}, {0, -room_width, 0}, {0, 0, wall_height},
               kBackground, 0, kWallMaterial);
  addRectangle(faces, {x_min, room_half, floor_z}, {0, 0, wall_height}, {0, -room_width, 0},
               kBackground, 0, kWallMaterial);

  const Distractors& extra = parameters.distractors;
  if (extra.door) {
    // On the end wall the camera faces, standing on the floor in front of that wall, 1 cm proud.
    const double left = extra.door_offset + 0.5 * extra.door_width;
    const Eigen::Vector3d size_across(0, -extra.door_width, 0), up(0, 0, extra.door_height);
    if (parameters.direction == StairDirection::kAscending) {
      addRectangle(faces, {x_max - 0.01, left, layout.treadHeight(steps)}, size_across, up,
                   kBackground, 0, kDoorMaterial);
    } else {
      addRectangle(faces, {x_min + 0.01, left, floor_z}, up, size_across, kBackground, 0,
                   kDoorMaterial);
    }
  }
  if (extra.box) {
    addBox(faces, extra.box_center, extra.box_size, extra.box_yaw_deg * M_PI / 180.0, kBoxMaterial);
  }
  for (const BoxSpec& box : extra.furniture) {
    addBox(faces, box.bottom_center, box.size, box.yaw_deg * M_PI / 180.0, kBoxMaterial);
  }
  for (const Occluder& occluder : parameters.occluders) addOccluder(faces, occluder);
  if (extra.ramp_deg > 0.0) {
    // The ramp across the room, then a level top to the far wall (its front face, towards the
    // camera, is where the level top ends above the floor: none, the ramp meets the floor).
    const double slope = std::tan(extra.ramp_deg * M_PI / 180.0);
    const double ramp_end = std::min(x_max, extra.ramp_start + extra.ramp_length);
    const double top_z = floor_z + slope * (ramp_end - extra.ramp_start);
    addRectangle(faces, {extra.ramp_start, room_half, floor_z + 0.001}, {0, -room_width, 0},
                 {ramp_end - extra.ramp_start, 0, top_z - floor_z}, kBackground, 0, kFloorMaterial);
    addRectangle(faces, {ramp_end, room_half, top_z + 0.001}, {0, -room_width, 0},
                 {x_max - ramp_end, 0, 0}, kBackground, 0, kFloorMaterial);
  }
}

}  // namespace synth
}  // namespace stairnet
