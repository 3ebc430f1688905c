#include "stairnet/synth/stair_geometry.hpp"

namespace stairnet {
namespace synth {

Plane transformPlane(const Plane& plane, const Eigen::Isometry3d& b_from_a) {
  Plane out;
  out.normal = b_from_a.linear() * plane.normal;
  // A point of the plane moves with the frame; the offset follows from it.
  const Eigen::Vector3d point_b = b_from_a * (plane.normal * plane.offset);
  out.offset = out.normal.dot(point_b);
  return out;
}

void makeStairGeometry(const StairShape& shape, StairDirection direction,
                       const Eigen::Isometry3d& world_from_stair, StairGeometry& geometry) {
  const StairLayout layout(shape);
  const double half_width = layout.halfWidth();
  geometry.shape = shape;
  geometry.direction = direction;
  geometry.world_from_stair = world_from_stair;
  geometry.steps.resize(static_cast<std::size_t>(shape.step_count));
  for (int k = 1; k <= shape.step_count; ++k) {
    StepGeometry& step = geometry.steps[static_cast<std::size_t>(k - 1)];
    step.index = k;
    step.riser = {-Eigen::Vector3d::UnitX(), -layout.riserX(k)};
    step.tread = {Eigen::Vector3d::UnitZ(), layout.treadHeight(k)};
    step.nosing_face = {-Eigen::Vector3d::UnitX(), -layout.nosingX(k)};
    const double top = layout.treadHeight(k);
    step.nosing = {{layout.nosingX(k), half_width, top}, {layout.nosingX(k), -half_width, top}};
    const double bottom = layout.treadHeight(k - 1);
    step.concave = {{layout.riserX(k), half_width, bottom},
                    {layout.riserX(k), -half_width, bottom}};
    step.open_riser = !layout.hasRiser(k);
    step.riser_bottom = step.open_riser ? top - layout.boardThickness(k) : bottom;
    step.riser_top = step.open_riser ? top : layout.riserTop(k);
    step.tread_depth = layout.treadEndX(k) - layout.nosingX(k);
  }
}

}  // namespace synth
}  // namespace stairnet
