// Domain randomization's flight variants (StairShape::open_risers, mid_landing_step): open risers
// show what is behind the flight between the treads, with no riser and no concave line there;
// a mid-flight landing moves the steps above it and keeps treads, lines and layout consistent.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "stairnet/synth/domain_randomization.hpp"
#include "stairnet/synth/frame_generator.hpp"
#include "stairnet/synth/scene_occluders.hpp"
#include "stairnet/synth/scene_sampler.hpp"

namespace stairnet {
namespace synth {
namespace {

constexpr double kMillimetre = 1e-3;

// Six steps of 16 x 30 cm, 1.4 m wide between side walls, seen from 2 m before the first
// nosing and 1.3 m above the floor (above the upper landing): every tread, riser and line is in
// view and none hides another.
SceneParameters sixSteps(bool open_risers, int mid_landing_step) {
  SceneParameters p;
  p.intrinsics = d435iColorIntrinsics({640, 480});
  StairShape& stair = p.stair;
  stair.step_count = 6;
  stair.rise = 0.16;
  stair.run = 0.30;
  stair.width = 1.4;
  stair.nosing = 0.0;
  stair.nosing_thickness = 0.04;
  stair.side_walls = true;
  stair.landing_depth = 2.0;
  stair.lower_floor_depth = 5.0;
  stair.open_risers = open_risers;
  stair.mid_landing_step = mid_landing_step;
  stair.mid_landing_depth = mid_landing_step > 0 ? 1.2 : 0.0;
  p.side_clearance = 0.0;
  p.camera.height = 1.3;
  p.camera.distance = 2.0;
  p.camera.pitch_deg = -16.0;
  p.camera.yaw_deg = 0.0;
  p.camera.roll_deg = 0.0;
  p.camera.lateral = 0.0;
  return p;
}

SyntheticFrame renderClean(const SceneParameters& parameters) {
  FrameGenerator generator;
  generator.sensor_effects = false;
  SyntheticFrame frame;
  generator.generate(parameters, 1, frame);
  return frame;
}

// Where pixel (u, v)'s ray meets the plane x = plane_x (stair frame), and the exact depth there.
Eigen::Vector3d rayAtX(const SyntheticFrame& frame, int u, int v, double plane_x, double& depth) {
  const Eigen::Vector3d origin = frame.view.stair_from_camera.translation();
  const Eigen::Vector3d direction = frame.view.stair_from_camera.linear() * frame.view.ray(u, v);
  depth = (plane_x - origin.x()) / direction.x();  // the ray's optical z is 1 per unit
  return origin + depth * direction;
}

Eigen::Vector3d backProject(const SyntheticFrame& frame, int u, int v) {
  return frame.view.stair_from_camera * (frame.clean_depth.at<float>(v, u) * frame.view.ray(u, v));
}

TEST(FlightVariants, OpenRisersShowWhatIsBehindTheGapAndHaveNoConcaveLines) {
  const SceneParameters open_scene = sixSteps(true, 0);
  const SyntheticFrame open = renderClean(open_scene);
  const SyntheticFrame closed = renderClean(sixSteps(false, 0));
  const StairShape& shape = open_scene.stair;
  const StairLayout layout(shape);
  const int top = shape.step_count;
  const double board = shape.nosing_thickness;

  int gap_pixels = 0, board_front_pixels = 0;
  for (int v = 0; v < open.class_mask.rows; ++v) {
    for (int u = 0; u < open.class_mask.cols; ++u) {
      const int surface = open.class_mask.at<std::uint8_t>(v, u);
      const int step = open.step_mask.at<std::uint8_t>(v, u);
      if (surface == kRiser && step < top) {
        // An open step's only riser pixels are its tread board's front.
        const Eigen::Vector3d point = backProject(open, u, v);
        ASSERT_NEAR(point.x(), layout.nosingX(step), kMillimetre) << u << "," << v;
        ASSERT_GE(point.z(), layout.treadHeight(step) - board - kMillimetre) << u << "," << v;
        ASSERT_LE(point.z(), layout.treadHeight(step) + kMillimetre) << u << "," << v;
        ++board_front_pixels;
      }
      // Where the closed flight shows riser k of an open step, the open one shows its board
      // front (the same plane) or, in the gap below the board, what lies behind it.
      const int closed_step = closed.step_mask.at<std::uint8_t>(v, u);
      if (closed.class_mask.at<std::uint8_t>(v, u) != kRiser || closed_step >= top) continue;
      double riser_depth = 0.0;
      const Eigen::Vector3d crossing = rayAtX(open, u, v, layout.riserX(closed_step), riser_depth);
      ASSERT_NEAR(closed.clean_depth.at<float>(v, u), riser_depth, kMillimetre);
      const double board_bottom = layout.treadHeight(closed_step) - board;
      if (crossing.z() > board_bottom + 0.005) {
        EXPECT_EQ(surface, kRiser) << u << "," << v;
        EXPECT_EQ(step, closed_step) << u << "," << v;
      } else if (crossing.z() < board_bottom - 0.005) {
        ++gap_pixels;
        ASSERT_EQ(surface, kBackground) << u << "," << v;
        ASSERT_EQ(step, 0) << u << "," << v;
        // Never nearer than the riser was; well behind it away from the gap's ends and bottom
        // (a ray through them meets the side wall, the floor or a stringer just behind).
        const double behind = open.clean_depth.at<float>(v, u) - riser_depth;
        ASSERT_GT(behind, -1e-5) << u << "," << v;
        if (std::fabs(crossing.y()) < layout.halfWidth() - 0.05 &&
            crossing.z() > layout.treadHeight(closed_step - 1) + 0.03) {
          ASSERT_GT(behind, 0.02) << u << "," << v;
        }
      }
    }
  }
  EXPECT_GT(gap_pixels, 5000);
  EXPECT_GT(board_front_pixels, 500);

  // Every nosing is a convex line; the only concave line is the foot of the upper floor's edge.
  std::vector<int> convex(top + 1, 0), concave(top + 1, 0);
  for (const GroundTruthLine& line : open.lines) {
    (line.line.type == LineType::kConvex ? convex : concave)[line.step] += 1;
  }
  for (int k = 1; k <= top; ++k) {
    EXPECT_EQ(convex[k], 1) << "step " << k;
    EXPECT_EQ(concave[k], k == top ? 1 : 0) << "step " << k;
  }
  for (int k = 1; k < top; ++k) EXPECT_TRUE(open.geometry.steps[k - 1].open_riser);
  EXPECT_FALSE(open.geometry.steps[top - 1].open_riser);
}

TEST(FlightVariants, MidFlightLandingMovesTheStepsAboveIt) {
  const int landing = 3;
  const SceneParameters scene = sixSteps(false, landing);
  const SyntheticFrame frame = renderClean(scene);
  const StairLayout layout(scene.stair);
  const int top = scene.stair.step_count;
  // Layout: nosings 0, 0.3, 0.6, then 0.6 + 1.2 = 1.8, 2.1, 2.4.
  EXPECT_NEAR(layout.nosingX(landing), 0.6, 1e-12);
  EXPECT_NEAR(layout.nosingX(landing + 1), 1.8, 1e-12);
  EXPECT_NEAR(layout.nosingX(top), 2.4, 1e-12);
  EXPECT_NEAR(frame.geometry.steps[landing - 1].tread_depth, 1.2, 1e-12);
  EXPECT_NEAR(frame.geometry.steps[landing].tread_depth, 0.3, 1e-12);

  // Tread pixels lie on their own step's tread, within its depth; the landing's reach far back.
  int deep_landing_pixels = 0;
  for (int v = 0; v < frame.class_mask.rows; ++v) {
    for (int u = 0; u < frame.class_mask.cols; ++u) {
      if (frame.class_mask.at<std::uint8_t>(v, u) != kTread) continue;
      const int step = frame.step_mask.at<std::uint8_t>(v, u);
      const Eigen::Vector3d point = backProject(frame, u, v);
      ASSERT_NEAR(point.z(), layout.treadHeight(step), kMillimetre) << u << "," << v;
      ASSERT_GE(point.x(), layout.nosingX(step) - kMillimetre) << u << "," << v;
      ASSERT_LE(point.x(), layout.treadEndX(step) + kMillimetre) << u << "," << v;
      if (step == landing && point.x() > layout.nosingX(landing) + 0.5) ++deep_landing_pixels;
    }
  }
  EXPECT_GT(deep_landing_pixels, 2000);

  // One convex and one concave line per step, each on the projection of its 3D edge.
  std::vector<int> convex(top + 1, 0), concave(top + 1, 0);
  const Eigen::Isometry3d camera_from_stair = frame.view.stair_from_camera.inverse();
  for (const GroundTruthLine& line : frame.lines) {
    const bool is_convex = line.line.type == LineType::kConvex;
    (is_convex ? convex : concave)[line.step] += 1;
    const StepGeometry& step = frame.geometry.steps[line.step - 1];
    const Segment3& edge = is_convex ? step.nosing : step.concave;
    const Eigen::Vector2d a = frame.view.project(camera_from_stair * edge.start);
    const Eigen::Vector2d b = frame.view.project(camera_from_stair * edge.end);
    const Eigen::Vector2d normal = Eigen::Vector2d(a.y() - b.y(), b.x() - a.x()).normalized();
    for (const cv::Point2f& end : {line.line.start, line.line.end}) {
      // Label coordinates are continuous (pixel index + 0.5).
      const Eigen::Vector2d p(end.x - 0.5, end.y - 0.5);
      EXPECT_LT(std::fabs((p - a).dot(normal)), 0.5) << "step " << line.step;
    }
  }
  for (int k = 1; k <= top; ++k) {
    EXPECT_EQ(convex[k], 1) << "step " << k;
    EXPECT_EQ(concave[k], 1) << "step " << k;
  }
}

// Handrails keep their height over the nosing line, which runs level over a mid-flight landing
// (at its height) and rises again with the steps above it.
TEST(FlightVariants, HandrailsRunLevelOverAMidFlightLanding) {
  SceneParameters scene = sixSteps(false, 3);
  const StairShape& shape = scene.stair;
  const StairLayout layout(shape);
  const double slope = shape.rise / shape.run, landing_z = layout.treadHeight(3);
  const auto nosing_line = [&](double x) {
    const double upper = layout.treadHeight(4) + (x - layout.nosingX(4)) * slope;
    return std::min(x * slope, std::max(landing_z, upper));
  };
  SeededRandom random(5);
  addHandrails(random, DomainRandomization(), scene);
  double lowest = 1e9, highest = -1e9;
  int samples = 0;
  for (const Occluder& box : scene.occluders) {
    if (box.kind != OccluderKind::kRail || box.size.x() < 0.3) continue;  // posts, balusters
    const double pitch = box.pitch_deg * M_PI / 180.0;
    const Eigen::Vector3d axis(std::cos(pitch), 0.0, -std::sin(pitch));
    for (int i = 0; i <= 20; ++i) {
      // The middle 90 %: rails overlap a little at their bends.
      const Eigen::Vector3d p = box.center + (0.9 * i / 20.0 - 0.45) * box.size.x() * axis;
      if (p.x() > layout.nosingX(shape.step_count)) continue;  // the top landing's level part
      const double above = p.z() - nosing_line(p.x());
      lowest = std::min(lowest, above);
      highest = std::max(highest, above);
      ++samples;
    }
  }
  EXPECT_GT(samples, 40);
  EXPECT_LT(highest - lowest, 0.002);
  EXPECT_GE(lowest, 0.8);
  EXPECT_LE(highest, 1.0);
}

TEST(FlightVariants, TrainStyleDrawsThemWithinTheirRangesAndTheBaseSamplerNever) {
  const DomainRandomization style = styleNamed("train");
  const PinholeIntrinsics k = d435iColorIntrinsics({160, 120});
  int open = 0, landings = 0, open_eligible = 0, landing_eligible = 0;
  for (std::uint64_t seed = 0; seed < 2000; ++seed) {
    const StairShape base = sampleScene(seed, k).stair;
    ASSERT_FALSE(base.open_risers);
    ASSERT_EQ(base.mid_landing_step, 0);
    const StairShape s = sampleRandomizedScene(seed, k, style).stair;
    open_eligible += s.step_count >= 2;
    landing_eligible += s.step_count >= 4;
    if (s.open_risers) {
      ++open;
      EXPECT_GE(s.step_count, 2);
      EXPECT_EQ(s.nosing, 0.0);
      EXPECT_GE(s.nosing_thickness, style.min_tread_thickness);
      EXPECT_LE(s.nosing_thickness, style.max_tread_thickness);
      EXPECT_GE(s.stringer_inset, 0.0);
      EXPECT_LE(s.stringer_inset + s.stringer_width, 0.5 * s.width);
    }
    if (s.mid_landing_step > 0) {
      ++landings;
      EXPECT_GE(s.step_count, 4);
      EXPECT_GE(s.mid_landing_step, 2);
      EXPECT_LE(s.mid_landing_step, s.step_count - 2);
      EXPECT_GE(s.mid_landing_depth, style.min_mid_landing_depth);
      EXPECT_LE(s.mid_landing_depth, style.max_mid_landing_depth);
    }
  }
  // Binomial, p = 0.15 of the flights long enough (about 2000 and 1700): sigma about 16.
  EXPECT_NEAR(open, 0.15 * open_eligible, 65);
  EXPECT_NEAR(landings, 0.15 * landing_eligible, 65);
}

// The variants draw from a stream of their own: switched off, a train-style scene is the one
// drawn before they existed, apart from them.
TEST(FlightVariants, SwitchedOffTheRestOfTheSceneIsUnchanged) {
  DomainRandomization without = styleNamed("train");
  without.open_risers = 0.0;
  without.mid_landing = 0.0;
  const DomainRandomization with = styleNamed("train");
  const PinholeIntrinsics k = d435iColorIntrinsics({160, 120});
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const SceneParameters a = sampleRandomizedScene(seed, k, with);
    const SceneParameters b = sampleRandomizedScene(seed, k, without);
    EXPECT_FALSE(b.stair.open_risers);
    EXPECT_EQ(b.stair.mid_landing_step, 0);
    EXPECT_EQ(a.camera.pitch_deg, b.camera.pitch_deg);
    EXPECT_EQ(a.stair.step_count, b.stair.step_count);
    EXPECT_EQ(a.appearance.stair.seed, b.appearance.stair.seed);
    EXPECT_EQ(a.appearance.lighting, b.appearance.lighting);
    // The variants move feet and rails; without them the occluders are the same boxes.
    if (!a.stair.open_risers && a.stair.mid_landing_step == 0) {
      ASSERT_EQ(a.occluders.size(), b.occluders.size()) << "seed " << seed;
      for (std::size_t i = 0; i < a.occluders.size(); ++i) {
        EXPECT_EQ(a.occluders[i].center, b.occluders[i].center) << "seed " << seed;
      }
    }
  }
}

// FNV-1a over the class and step masks and the lines' endpoints (to 1/100 px).
std::uint64_t labelHash(const SyntheticFrame& frame) {
  std::uint64_t hash = 1469598103934665603ull;
  const auto add = [&hash](std::uint64_t byte) { hash = (hash ^ byte) * 1099511628211ull; };
  for (const cv::Mat* mask : {&frame.class_mask, &frame.step_mask}) {
    for (int v = 0; v < mask->rows; ++v) {
      for (int u = 0; u < mask->cols; ++u) add(mask->at<std::uint8_t>(v, u));
    }
  }
  for (const GroundTruthLine& line : frame.lines) {
    for (const float value :
         {line.line.start.x, line.line.start.y, line.line.end.x, line.line.end.y}) {
      add(static_cast<std::uint64_t>(std::lround(value * 100.0f)));
    }
  }
  return hash;
}

// The base sampler's frames (make eval, default datasets, sequences) are those rendered before
// the flight variants existed: labels pinned by hash. A deliberate change to the base scenes
// updates these numbers (and says so in its commit).
TEST(FlightVariants, BaseSamplerFramesAreUnchanged) {
  FrameGenerator generator;
  SyntheticFrame frame;
  // From the generator before the variants (identical `stairnet_synth frame` files).
  const std::uint64_t expected[] = {6674729441268489102ull, 1062768747870403802ull,
                                    15060781372559753347ull, 1225978043227067811ull};
  for (std::uint64_t seed = 0; seed < 4; ++seed) {
    generator.generate(seed, d435iColorIntrinsics({320, 240}), frame);
    EXPECT_EQ(labelHash(frame), expected[seed]) << "seed " << seed;
  }
}

}  // namespace
}  // namespace synth
}  // namespace stairnet
