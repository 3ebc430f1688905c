#include "stairnet/synth/open_riser_flight.hpp"

#include <cmath>

#include "stairnet/synth/scene_faces.hpp"

namespace stairnet {
namespace synth {

namespace {

// Two stringers under the boards of steps first..last (a straight part of the flight): their top
// edge runs through each board's back lower corner, from the floor (or the mid-flight landing's
// back end) to under the last board's back end.
void addStringerPair(std::vector<Face>& faces, const StairShape& shape, int first, int last) {
  if (first > last) return;
  const StairLayout layout(shape);
  const double slope = shape.rise / shape.run;
  const double end_x = layout.nosingX(last) + shape.run;
  const double end_z = layout.treadHeight(last) - layout.boardThickness(last);
  const double start_x =
      first == 1 ? end_x - (end_z - layout.floorHeight()) / slope : layout.nosingX(first);
  const double start_z = end_z - (end_x - start_x) * slope;
  const double angle = std::atan(slope);
  // The beam's own up axis after pitching it by -angle about y.
  const Eigen::Vector3d up(-std::sin(angle), 0.0, std::cos(angle));
  const double length = std::hypot(end_x - start_x, end_z - start_z);
  const double offset = layout.halfWidth() - shape.stringer_inset - 0.5 * shape.stringer_width;
  for (const double side : {1.0, -1.0}) {
    const Eigen::Vector3d top_middle(0.5 * (start_x + end_x), side * offset,
                                     0.5 * (start_z + end_z));
    addOrientedBox(faces, top_middle - 0.5 * shape.stringer_depth * up,
                   {length, shape.stringer_width, shape.stringer_depth}, 0.0, -angle * 180.0 / M_PI,
                   kStairMaterial);
  }
}

}  // namespace

void addOpenTread(std::vector<Face>& faces, const StairShape& shape, const Appearance& look,
                  int step) {
  const StairLayout layout(shape);
  const double half_width = layout.halfWidth();
  const double front = layout.nosingX(step), back = layout.treadEndX(step);
  const double top = layout.treadHeight(step), bottom = top - layout.boardThickness(step);
  const Eigen::Vector3d across(0, -shape.width, 0), along(back - front, 0, 0);
  const Eigen::Vector3d thickness(0, 0, top - bottom);
  addRectangle(faces, {front, half_width, top}, across, along, kTread, step, kStairMaterial);
  if (look.trim_depth > 0.0) {
    faces.back().trim_begin = static_cast<float>(front - 1.0);
    faces.back().trim_end = static_cast<float>(front + look.trim_depth);
  }
  addRectangle(faces, {front, half_width, bottom}, across, thickness, kRiser, step, kStairMaterial);
  if (look.trim_height > 0.0) {
    faces.back().trim_begin = static_cast<float>(top - 1.0);
    faces.back().trim_end = static_cast<float>(top + 1.0);
  }
  addRectangle(faces, {front, half_width, bottom}, along, across, kBackground, 0, kStairMaterial);
  addRectangle(faces, {back, half_width, bottom}, thickness, across, kBackground, 0,
               kStairMaterial);
  if (shape.side_walls) return;  // the ends are in the walls
  addRectangle(faces, {front, half_width, bottom}, thickness, along, kBackground, 0,
               kStairMaterial);
  addRectangle(faces, {front, -half_width, bottom}, along, thickness, kBackground, 0,
               kStairMaterial);
}

void addOpenFlightSupports(std::vector<Face>& faces, const StairShape& shape) {
  const int top = shape.step_count;
  if (top < 2) return;
  const int landing = shape.mid_landing_step;
  if (landing > 0 && landing < top) {
    addStringerPair(faces, shape, 1, landing);
    addStringerPair(faces, shape, landing + 1, top - 1);
  } else {
    addStringerPair(faces, shape, 1, top - 1);
  }
  const StairLayout layout(shape);
  const double floor = layout.floorHeight();
  addRectangle(faces, {layout.riserX(top), layout.halfWidth(), floor}, {0, -shape.width, 0},
               {0, 0, layout.treadHeight(top - 1) - floor}, kBackground, 0, kWallMaterial);
}

}  // namespace synth
}  // namespace stairnet
