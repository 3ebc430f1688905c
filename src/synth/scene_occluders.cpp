#include "stairnet/synth/scene_occluders.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "stairnet/synth/camera_view.hpp"
#include "stairnet/synth/stair_geometry.hpp"

namespace stairnet {
namespace synth {

namespace {

constexpr double kDegrees = 180.0 / M_PI;
constexpr double kShoeLength = 0.27, kShoeWidth = 0.10, kShoeHeight = 0.08;

void addBox(SceneParameters& scene, OccluderKind kind, const Eigen::Vector3d& center,
            const Eigen::Vector3d& size, double yaw_deg = 0.0, double pitch_deg = 0.0) {
  scene.occluders.push_back({kind, center, size, yaw_deg, pitch_deg});
}

// A shoe standing on z = floor at (x, y), and the shin above its heel up to `hip` (z).
void addFootAndLeg(SceneParameters& scene, double x, double y, double floor, double hip,
                   double yaw_deg, double shin) {
  const Eigen::Vector2d along(std::cos(yaw_deg / kDegrees), std::sin(yaw_deg / kDegrees));
  addBox(scene, OccluderKind::kShoe, {x, y, floor + 0.5 * kShoeHeight},
         {kShoeLength, kShoeWidth, kShoeHeight}, yaw_deg);
  const double bottom = floor + kShoeHeight - 0.01;
  if (hip <= bottom + 0.05) return;
  const Eigen::Vector2d heel = Eigen::Vector2d(x, y) - 0.07 * along;
  addBox(scene, OccluderKind::kPerson, {heel.x(), heel.y(), 0.5 * (bottom + hip)},
         {shin, shin * 0.95, hip - bottom}, yaw_deg);
}

// Height of the line through the nosings at x (stair frame): level over a mid-flight landing.
double nosingLineZ(const StairShape& shape, double x) {
  const double slope = shape.rise / shape.run;
  const int landing = shape.mid_landing_step;
  if (landing <= 0) return x * slope;
  const StairLayout layout(shape);
  const double level_start = layout.nosingX(landing);
  const double level_end = layout.nosingX(landing + 1) - shape.run;
  if (x <= level_start) return x * slope;
  if (x <= level_end) return layout.treadHeight(landing);
  return layout.treadHeight(landing) + (x - level_end) * slope;
}

}  // namespace

void addPersonOnFlight(SeededRandom& random, SceneParameters& scene) {
  const StairShape& shape = scene.stair;
  if (shape.step_count < 1 || shape.width < 0.6) return;
  const StairLayout layout(shape);
  const bool up = random.chance(0.5);  // walking up or down the flight
  const double yaw = (up ? 0.0 : 180.0) + random.uniform(-15.0, 15.0);
  const int first = random.integer(1, shape.step_count);
  const int second = std::min(shape.step_count, first + random.integer(0, 1));
  const double y = random.uniform(-1.0, 1.0) * (layout.halfWidth() - 0.25);
  const double lower = layout.treadHeight(first);
  const double hip = lower + random.uniform(0.8, 0.95);
  const double shin = random.uniform(0.11, 0.15);
  for (int foot = 0; foot < 2; ++foot) {
    const int step = foot == 0 ? first : second;
    const double depth = layout.treadEndX(step) - layout.nosingX(step);
    // The whole shoe on the tread when it fits, toes over the nosing when it does not.
    const double slack = std::max(0.0, std::min(depth, 0.5) - kShoeLength - 0.02);
    const double x = layout.nosingX(step) + 0.01 + 0.5 * kShoeLength + random.uniform(0.0, slack);
    addFootAndLeg(scene, x, y + (foot == 0 ? 0.1 : -0.1), layout.treadHeight(step), hip, yaw, shin);
  }
  // Hips and the start of the body, over the two legs.
  const double x_mid = 0.5 * (scene.occluders[scene.occluders.size() - 1].center.x() +
                              scene.occluders[scene.occluders.size() - 3].center.x());
  addBox(scene, OccluderKind::kPerson, {x_mid, y, hip + 0.25}, {0.25, 0.38, 0.5}, yaw);
}

void addHandrails(SeededRandom& random, const DomainRandomization& style, SceneParameters& scene) {
  const StairShape& shape = scene.stair;
  if (shape.step_count < 2) return;
  const StairLayout layout(shape);
  const int top = shape.step_count;
  const double height = random.uniform(0.8, 1.0);  // over the nosing line
  const double thickness = random.uniform(0.035, 0.06);
  const double slope = shape.rise / shape.run;
  const bool on_balusters = !shape.side_walls && random.chance(style.balusters);
  const double inset = on_balusters ? random.uniform(0.03, 0.06) : random.uniform(0.05, 0.09);
  const int sides = random.integer(0, 2);  // 0 left, 1 right, 2 both
  const double baluster = random.uniform(0.02, 0.045);
  for (const double side : {1.0, -1.0}) {
    if ((sides == 0 && side < 0.0) || (sides == 1 && side > 0.0)) continue;
    const double y = side * (layout.halfWidth() - inset);
    // Along the nosing line from just before step 1 to the top nosing (level over a mid-flight
    // landing), then level on the landing.
    const double x0 = -0.15, x1 = layout.nosingX(top);
    const double z0 = x0 * slope + height, z1 = layout.treadHeight(top) + height;
    std::vector<double> bends = {x0, x1};
    if (shape.mid_landing_step > 0) {
      const int landing = shape.mid_landing_step;
      bends = {x0, layout.nosingX(landing), layout.nosingX(landing + 1) - shape.run, x1};
    }
    for (std::size_t i = 0; i + 1 < bends.size(); ++i) {
      const double xa = bends[i], xb = bends[i + 1];
      const double za = i == 0 ? z0 : nosingLineZ(shape, xa) + height;
      const double zb = i + 2 == bends.size() ? z1 : nosingLineZ(shape, xb) + height;
      const bool level_part = i % 2 == 1;  // the part over the mid-flight landing
      addBox(scene, OccluderKind::kRail, {0.5 * (xa + xb), y, 0.5 * (za + zb)},
             {std::hypot(xb - xa, zb - za) + 0.5 * thickness, thickness, thickness}, 0.0,
             level_part ? 0.0 : -std::atan(slope) * kDegrees);
    }
    const double level = std::min(1.0, shape.landing_depth - 0.1);
    if (level > 0.1) {
      addBox(scene, OccluderKind::kRail, {x1 + 0.5 * level, y, z1}, {level, thickness, thickness});
    }
    if (!on_balusters) continue;
    for (int k = 1; k < top; ++k) {
      const double x = layout.nosingX(k) + 0.5 * shape.run;
      const double bottom = layout.treadHeight(k);
      const double rail = nosingLineZ(shape, x) + height - 0.5 * thickness;
      addBox(scene, OccluderKind::kRail, {x, y, 0.5 * (bottom + rail)},
             {baluster, baluster, rail - bottom});
    }
    // Newel posts at both ends.
    const double post = random.uniform(0.06, 0.1);
    addBox(scene, OccluderKind::kRail,
           {x0 + 0.5 * post, y, layout.floorHeight() + 0.5 * (z0 + 0.05 - layout.floorHeight())},
           {post, post, z0 + 0.05 - layout.floorHeight()});
    if (level > 0.1) {
      addBox(scene, OccluderKind::kRail, {x1 + level, y, z1 - 0.5 * height + 0.025},
             {post, post, height + 0.05});
    }
  }
}

void addOwnFeet(SeededRandom& random, SceneParameters& scene) {
  const StairShape& shape = scene.stair;
  const StairLayout layout(shape);
  const Eigen::Isometry3d stair_from_base = stairFromBase(scene);
  const bool descending = scene.direction == StairDirection::kDescending && shape.step_count > 0;
  const double ground = descending ? layout.treadHeight(shape.step_count) : layout.floorHeight();
  const double hip = ground + random.uniform(0.8, 0.95);
  const double shin = random.uniform(0.11, 0.15);
  const double yaw =
      std::atan2(stair_from_base.linear()(1, 0), stair_from_base.linear()(0, 0)) * kDegrees +
      random.uniform(-10.0, 10.0);
  const double ahead = random.uniform(0.05, 0.3);
  for (const double side : {0.1, -0.1}) {
    const double forward = ahead + (side > 0.0 ? random.uniform(-0.05, 0.25) : 0.0);
    Eigen::Vector3d foot = stair_from_base * Eigen::Vector3d(forward, side, 0.0);
    double floor = ground;
    if (!descending && shape.step_count > 0 && foot.x() + 0.5 * kShoeLength > layout.riserX(1)) {
      // It reaches the first riser: the foot stands on the first tread.
      foot.x() = std::max(foot.x(), layout.nosingX(1) + 0.5 * kShoeLength + 0.01);
      if (foot.x() + 0.5 * kShoeLength > layout.treadEndX(1)) continue;
      floor = layout.treadHeight(1);
    }
    if (descending && foot.x() - 0.5 * kShoeLength < layout.nosingX(shape.step_count)) {
      foot.x() = layout.nosingX(shape.step_count) + 0.5 * kShoeLength + 0.01;
    }
    addFootAndLeg(scene, foot.x(), foot.y(), floor, hip, yaw, shin);
  }
}

void keepCameraClear(SceneParameters& scene, double clearance) {
  const Eigen::Vector3d camera = cameraViewOf(scene).stair_from_camera.translation();
  std::vector<Occluder>& boxes = scene.occluders;
  boxes.erase(
      std::remove_if(boxes.begin(), boxes.end(),
                     [&](const Occluder& box) {
                       const Eigen::Matrix3d rotation =
                           (Eigen::AngleAxisd(box.yaw_deg / kDegrees, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(box.pitch_deg / kDegrees, Eigen::Vector3d::UnitY()))
                               .toRotationMatrix();
                       const Eigen::Vector3d local = rotation.transpose() * (camera - box.center);
                       return (local.cwiseAbs() - 0.5 * box.size).maxCoeff() < clearance;
                     }),
      boxes.end());
}

}  // namespace synth
}  // namespace stairnet
