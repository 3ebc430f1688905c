// Domain randomization (domain_randomization.hpp): determinism, the pose presets' promised
// ranges, occluders that hide labels exactly, negatives without labels, the held-out style's
// disjoint sets, sunlight shadows, and the base sampler's output left as it was.

#include <set>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "stairnet/class_mask.hpp"
#include "stairnet/synth/dataset_writer.hpp"
#include "stairnet/synth/domain_randomization.hpp"
#include "stairnet/synth/frame_generator.hpp"
#include "stairnet/synth/scene_sampler.hpp"

namespace stairnet {
namespace synth {
namespace {

const PinholeIntrinsics kSmall = d435iColorIntrinsics({160, 120});

bool sameImage(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

double visibleLineLength(const SyntheticFrame& frame) {
  double total = 0.0;
  for (const GroundTruthLine& line : frame.lines) total += line.length();
  return total;
}

TEST(DomainRandomization, SameSeedGivesTheSameFrame) {
  const DomainRandomization style = styleNamed("train");
  FrameGenerator generator;
  SyntheticFrame a, b, c;
  for (std::uint64_t seed : {3u, 17u, 40u}) {
    generator.generate(sampleRandomizedScene(seed, kSmall, style), deriveSeed(seed, 0, 2), a);
    generator.generate(sampleRandomizedScene(seed, kSmall, style), deriveSeed(seed, 0, 2), b);
    EXPECT_TRUE(sameImage(a.bgr, b.bgr));
    EXPECT_TRUE(sameImage(a.depth_mm, b.depth_mm));
    EXPECT_TRUE(sameImage(a.class_mask, b.class_mask));
    EXPECT_EQ(a.lines.size(), b.lines.size());
    generator.generate(sampleRandomizedScene(seed + 1, kSmall, style), deriveSeed(seed + 1, 0, 2),
                       c);
    EXPECT_FALSE(sameImage(a.bgr, c.bgr));
  }
}

TEST(DomainRandomization, EachPosePresetKeepsItsRanges) {
  const DomainRandomization style;
  const struct {
    PosePreset preset;
    const PoseRange& range;
  } presets[] = {{PosePreset::kLeggedRobot, style.legged_robot},
                 {PosePreset::kPerson, style.person},
                 {PosePreset::kTopDown, style.top_down},
                 {PosePreset::kTopLanding, style.top_landing}};
  std::set<std::string> seen;
  for (std::uint64_t seed = 0; seed < 1500; ++seed) {
    const SceneParameters p = sampleRandomizedScene(seed, kSmall, style);
    seen.insert(p.pose);
    for (const auto& entry : presets) {
      if (p.pose != posePresetName(entry.preset)) continue;
      SCOPED_TRACE(p.pose + " seed " + std::to_string(seed));
      EXPECT_GE(p.camera.height, entry.range.min_height);
      EXPECT_LE(p.camera.height, entry.range.max_height);
      EXPECT_GE(p.camera.pitch_deg, entry.range.min_pitch_deg);
      EXPECT_LE(p.camera.pitch_deg, entry.range.max_pitch_deg);
      EXPECT_GE(p.camera.distance, entry.range.min_distance);
      EXPECT_LE(p.camera.distance, entry.range.max_distance);
      if (entry.preset == PosePreset::kTopLanding) {
        EXPECT_EQ(p.direction, StairDirection::kDescending);
      }
      if (entry.preset == PosePreset::kTopDown) {
        EXPECT_EQ(p.direction, StairDirection::kAscending);
      }
    }
  }
  EXPECT_EQ(seen.size(), 5u);  // every preset, the base one included, is drawn
}

// The same scene with and without its occluders, without sensor effects: the occluders' own
// pixels are background, every other pixel keeps its label, and lines only get shorter.
TEST(DomainRandomization, OccludersHideLabelsAndLinesExactly) {
  const DomainRandomization style;
  FrameGenerator generator;
  generator.sensor_effects = false;
  SyntheticFrame with, without;
  int occluded_scenes = 0;
  for (std::uint64_t seed = 0; seed < 200 && occluded_scenes < 12; ++seed) {
    const SceneParameters scene =
        sampleRandomizedScene(seed, d435iColorIntrinsics({320, 240}), style);
    if (scene.occluders.empty()) continue;
    SCOPED_TRACE("seed " + std::to_string(seed));
    generator.generate(scene, 1, with);
    const cv::Mat faces = generator.faceIndex().clone();
    const std::vector<Face> scene_faces = generator.scene().faces;
    SceneParameters bare = scene;
    bare.occluders.clear();
    generator.generate(bare, 1, without);
    int occluder_pixels = 0, changed_elsewhere = 0, mislabelled = 0;
    for (int v = 0; v < faces.rows; ++v) {
      for (int u = 0; u < faces.cols; ++u) {
        const std::uint16_t id = faces.at<std::uint16_t>(v, u);
        const std::uint8_t slot =
            id == 0 ? std::uint8_t{kWallMaterial} : scene_faces[id - 1].material;
        const bool occluder =
            slot == kPersonMaterial || slot == kShoeMaterial || slot == kRailMaterial;
        if (occluder) {
          ++occluder_pixels;
          if (with.class_mask.at<std::uint8_t>(v, u) != kBackground ||
              with.step_mask.at<std::uint8_t>(v, u) != 0) {
            ++mislabelled;
          }
        } else if (with.class_mask.at<std::uint8_t>(v, u) !=
                   without.class_mask.at<std::uint8_t>(v, u)) {
          ++changed_elsewhere;
        }
      }
    }
    EXPECT_EQ(mislabelled, 0);
    EXPECT_EQ(changed_elsewhere, 0);
    EXPECT_LE(visibleLineLength(with), visibleLineLength(without) + 1e-6);
    if (occluder_pixels > 0) ++occluded_scenes;
  }
  EXPECT_GE(occluded_scenes, 5);
}

TEST(DomainRandomization, NegativesHaveNoStairPixelsAndNoLines) {
  DatasetOptions options;
  options.camera_size = {160, 120};
  options.negatives_fraction = 1.0;
  FrameGenerator generator;
  SyntheticFrame frame;
  for (const bool randomized : {false, true}) {
    if (randomized) options.randomization = styleNamed("train");
    for (long long index = 0; index < 24; ++index) {
      std::uint64_t noise_seed = 0;
      const SceneParameters scene = sampleDatasetScene(options, index, noise_seed);
      EXPECT_NE(scene.kind, SceneKind::kStair);
      generator.generate(scene, noise_seed, frame);
      EXPECT_EQ(cv::countNonZero(frame.class_mask), 0);
      EXPECT_EQ(cv::countNonZero(frame.step_mask), 0);
      EXPECT_TRUE(frame.lines.empty());
    }
  }
}

TEST(DomainRandomization, FractionsSplitTheDatasetBySeed) {
  DatasetOptions options;
  options.negatives_fraction = 0.3;
  options.single_step_fraction = 0.2;
  options.randomization = styleNamed("train");
  int negatives = 0, single_steps = 0;
  const int count = 400;
  for (long long index = 0; index < count; ++index) {
    std::uint64_t noise_seed = 0;
    const SceneParameters scene = sampleDatasetScene(options, index, noise_seed);
    if (scene.kind != SceneKind::kStair) ++negatives;
    if (scene.kind == SceneKind::kStair && scene.stair.step_count == 1) ++single_steps;
  }
  // Binomial: 0.3 * 400 = 120 +- 9, 0.2 * 400 = 80 +- 8 (some of the stairs are single steps
  // only in the single-step share).
  EXPECT_NEAR(negatives, 120, 30);
  EXPECT_NEAR(single_steps, 80, 25);
}

TEST(DomainRandomization, DefaultDatasetScenesAreTheBaseSamplers) {
  const DatasetOptions options;  // no style, no negatives
  for (long long index = 0; index < 20; ++index) {
    std::uint64_t noise_seed = 0;
    const SceneParameters a = sampleDatasetScene(options, index, noise_seed);
    const std::uint64_t seed = datasetSampleSeed(options.seed, index);
    const SceneParameters b = sampleScene(seed, d435iColorIntrinsics(options.camera_size));
    EXPECT_EQ(noise_seed, deriveSeed(seed, 0, 2));
    EXPECT_TRUE(a.style.empty());
    EXPECT_TRUE(a.occluders.empty());
    EXPECT_EQ(a.camera.pitch_deg, b.camera.pitch_deg);
    EXPECT_EQ(a.stair.step_count, b.stair.step_count);
    EXPECT_EQ(a.appearance.stair.seed, b.appearance.stair.seed);
    EXPECT_FALSE(a.appearance.sun_shadows);
    EXPECT_EQ(a.appearance.camera_effects.jpeg_quality, 0);
  }
}

TEST(DomainRandomization, HeldOutStyleSharesNoMaterialOrLightWithTraining) {
  const std::set<MaterialKind> heldout_kinds = {MaterialKind::kMarble, MaterialKind::kBrick};
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    const SceneParameters train = sampleRandomizedScene(seed, kSmall, styleNamed("train"));
    const SceneParameters heldout = sampleRandomizedScene(seed, kSmall, styleNamed("heldout"));
    EXPECT_EQ(heldout_kinds.count(train.appearance.stair.kind), 0u);
    EXPECT_EQ(heldout_kinds.count(train.appearance.floor.kind), 0u);
    EXPECT_NE(train.appearance.lighting, LightingLevel::kHeadlamp);
    EXPECT_EQ(heldout_kinds.count(heldout.appearance.stair.kind), 1u);
    EXPECT_EQ(heldout_kinds.count(heldout.appearance.floor.kind), 1u);
    EXPECT_FALSE(heldout.appearance.sun_shadows);
    if (heldout.appearance.lighting != LightingLevel::kHeadlamp) {
      // Tinted light: a white balance gain outside training's 1 +- max_white_balance.
      const cv::Vec3f gains = heldout.appearance.camera_effects.white_balance;
      EXPECT_TRUE(std::fabs(gains[0] - 1.0f) > 0.2f || std::fabs(gains[2] - 1.0f) > 0.2f);
    }
  }
  EXPECT_THROW(styleNamed("holiday"), std::invalid_argument);
}

// Sunlight: the scene's own faces shadow the diffuse light, so with shadows no pixel gets
// brighter and some get darker; labels are untouched.
TEST(DomainRandomization, SunShadowsOnlyDarken) {
  FrameGenerator generator;
  generator.sensor_effects = false;
  int shadowed_scenes = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    SceneParameters scene = sampleScene(seed, d435iColorIntrinsics({320, 240}));
    scene.appearance.diffuse = 0.9;
    scene.appearance.light_direction = Eigen::Vector3d(-0.6, 0.3, 0.5).normalized();
    SyntheticFrame lit, shadowed;
    generator.generate(scene, 1, lit);
    scene.appearance.sun_shadows = true;
    generator.generate(scene, 1, shadowed);
    cv::Mat darker, brighter;
    cv::subtract(lit.bgr, shadowed.bgr, darker);
    cv::subtract(shadowed.bgr, lit.bgr, brighter);
    EXPECT_EQ(cv::countNonZero(brighter.reshape(1)), 0);
    EXPECT_TRUE(sameImage(lit.class_mask, shadowed.class_mask));
    if (cv::countNonZero(darker.reshape(1)) > 100) ++shadowed_scenes;
  }
  EXPECT_GE(shadowed_scenes, 5);
}

}  // namespace
}  // namespace synth
}  // namespace stairnet
