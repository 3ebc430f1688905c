#include "stairnet/stair_perception.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "generated_scene.hpp"
#include "stairnet/class_mask.hpp"
#include "stairnet/synth/visible_steps.hpp"

namespace stairnet {
namespace {

// A generated scene's ground-truth masks as the detection, its noisy depth, the camera's pose
// in the generator's world (z up) as the target frame, which is also the fixed frame.
struct SceneFrame {
  test::GeneratedScene scene;
  Detection detection;
  FrameInput input;
  FramePose pose;

  explicit SceneFrame(int index) : scene(index) {
    detection.clouds = scene.clouds;
    input.image = scene.frame.bgr;
    input.order = ColorOrder::kBGR;
    input.depth = scene.frame.depth_mm;
    input.depth_intrinsics = scene.intrinsics;
    pose.target_from_camera = scene.frame.world_from_camera;
    pose.gravity = -Eigen::Vector3d::UnitZ();
    pose.fixed_from_target = Eigen::Isometry3d::Identity();
  }
  const synth::StairShape& shape() const { return scene.frame.geometry.shape; }
  int visibleSteps() const {
    return static_cast<int>(
        synth::visibleSteps(scene.frame, StairModelParams().min_surface_pixels).size());
  }
  bool ascending() const {
    return scene.frame.geometry.direction == synth::StairDirection::kAscending;
  }
};

// Ascending flights 0.94 m and 0.65 m ahead, a descending one from its landing 0.77 m back.
constexpr int kScenes[] = {27, 30, 6};

TEST(StairPerception, PerFrameStairIsTheGroundTruthsStepsRiseAndRun) {
  for (const int index : kScenes) {
    SCOPED_TRACE(index);
    SceneFrame s(index);
    StairPerception perception{StairPerceptionParams()};
    const FrameResult& r = perception.processDetection(s.detection, s.input, s.pose);
    ASSERT_TRUE(r.has_stair_model);
    ASSERT_TRUE(r.stair.detected);
    EXPECT_TRUE(r.detected);
    EXPECT_TRUE(r.stair.gravity_aligned);
    EXPECT_EQ(r.stair.step_count, s.visibleSteps());
    EXPECT_NEAR(r.stair.mean_rise, s.shape().rise, 0.005);
    EXPECT_NEAR(r.stair.mean_run, s.shape().run, 0.005);
    EXPECT_EQ(r.stair.direction,
              s.ascending() ? StairDirection::kAscending : StairDirection::kDescending);
    // The frame's confidence is at least the stair's (no lines here).
    EXPECT_FLOAT_EQ(r.confidence, static_cast<float>(r.stair.confidence));
    // One foothold per step; the clouds are the masks' (the filter is off by default).
    EXPECT_EQ(r.footholds.size(), r.stair.steps.size());
    EXPECT_FALSE(r.clouds_filtered);
    EXPECT_EQ(&r.clouds(), &r.detection.clouds);
    EXPECT_EQ(r.clouds().tread.size(), s.scene.clouds.tread.size());
    EXPECT_TRUE(r.depth_valid);
  }
}

TEST(StairPerception, TrackedStairAppearsAfterMinHitsFrames) {
  SceneFrame s(27);
  StairPerceptionParams params;
  params.tracker.min_hits = 3;
  StairPerception perception(params);
  for (int frame = 0; frame < 4; ++frame) {
    SCOPED_TRACE(frame);
    s.pose.time = 10.0 + 0.1 * frame;
    const FrameResult& r = perception.processDetection(s.detection, s.input, s.pose);
    ASSERT_EQ(r.tracking, TrackingState::kTracked);
    EXPECT_NE(r.track_id, 0u);
    // Reported from the third detection on.
    ASSERT_EQ(r.has_tracked_stair, frame >= 2);
    if (!r.has_tracked_stair) {
      EXPECT_FALSE(r.tracked_stair.detected);
      EXPECT_TRUE(r.tracked_footholds.empty());
      continue;
    }
    EXPECT_EQ(r.tracked_stair.stair_id, r.track_id);
    EXPECT_NEAR(r.tracked_stair.mean_rise, s.shape().rise, 0.005);
    EXPECT_NEAR(r.tracked_stair.mean_run, s.shape().run, 0.005);
    EXPECT_EQ(r.tracked_footholds.size(), r.tracked_stair.steps.size());
  }
}

TEST(StairPerception, AnEarlierTimeResetsTheTracker) {
  SceneFrame s(27);
  StairPerception perception{StairPerceptionParams()};
  for (const double time : {20.0, 20.1}) {
    s.pose.time = time;
    EXPECT_FALSE(perception.processDetection(s.detection, s.input, s.pose).tracker_reset);
  }
  EXPECT_TRUE(perception.processDetection(s.detection, s.input, s.pose).has_tracked_stair);
  s.pose.time = 5.0;  // the recording starts over
  const FrameResult& r = perception.processDetection(s.detection, s.input, s.pose);
  EXPECT_TRUE(r.tracker_reset);
  EXPECT_FALSE(r.has_tracked_stair);  // a fresh tracker's first detection
  EXPECT_EQ(perception.tracker().trackCount(), 1u);
}

TEST(StairPerception, UnknownGravityGivesNoDepthStairNoTrackAndSaysWhy) {
  SceneFrame s(27);
  s.pose.gravity.reset();
  StairPerceptionParams params;
  params.model.surface_source = SurfaceSource::kDepth;
  StairPerception perception(params);
  const FrameResult& r = perception.processDetection(s.detection, s.input, s.pose);
  ASSERT_TRUE(r.has_stair_model);
  EXPECT_FALSE(r.stair.detected);
  EXPECT_FALSE(r.stair.gravity_aligned);
  EXPECT_NE(r.depth_surface_problem.find("gravity unknown"), std::string::npos)
      << r.depth_surface_problem;
  // The fixed frame is there, but a track needs gravity.
  EXPECT_EQ(r.tracking, TrackingState::kNoFixedFrame);
  EXPECT_FALSE(r.has_tracked_stair);

  // The network's surfaces still give a stair, up from its treads.
  perception.setSurfaceSource(SurfaceSource::kNetwork);
  const FrameResult& network = perception.processDetection(s.detection, s.input, s.pose);
  EXPECT_TRUE(network.stair.detected);
  EXPECT_FALSE(network.stair.gravity_aligned);
  EXPECT_TRUE(network.depth_surface_problem.empty());
}

TEST(StairPerception, FilteredCloudsKeepTheStairsPointsOnTheirSurfaces) {
  SceneFrame s(30);
  StairPerceptionParams params;
  params.filter_clouds = true;
  StairPerception perception(params);
  const FrameResult& r = perception.processDetection(s.detection, s.input, s.pose);
  ASSERT_TRUE(r.stair.detected);
  ASSERT_TRUE(r.clouds_filtered);
  EXPECT_EQ(&r.clouds(), &r.filtered_clouds);
  // The masks' clouds stay as they were; the filter keeps most of their points.
  EXPECT_EQ(r.detection.clouds.tread.size(), s.scene.clouds.tread.size());
  const std::size_t in = s.scene.clouds.tread.size() + s.scene.clouds.riser.size();
  const std::size_t kept = r.clouds().tread.size() + r.clouds().riser.size();
  EXPECT_LE(kept, in);
  EXPECT_GT(kept, in / 2);
  EXPECT_EQ(r.clouds().tread.size(), r.clouds().tread_pixels.size());
}

TEST(StairPerception, LineEndpointsAreBackProjectedIntoTheTargetFrame) {
  // A flat depth 1.5 m ahead; the line from pixel (10, 50) to (150, 50) of a 160x120 image.
  PinholeIntrinsics k;
  k.fx = k.fy = 100.0;
  k.cx = 79.5;
  k.cy = 59.5;
  k.width = 160;
  k.height = 120;
  Detection detection;
  StairLine line;
  line.type = LineType::kConvex;
  line.start = {10.5f, 50.5f};
  line.end = {150.5f, 50.5f};
  line.confidence = 0.7f;
  detection.lines = {line};
  FrameInput input;
  input.image = cv::Mat(120, 160, CV_8UC3, cv::Scalar(0, 0, 0));
  input.depth = cv::Mat(120, 160, CV_32FC1, cv::Scalar(1.5f));
  input.depth_intrinsics = k;
  FramePose pose;
  pose.target_from_camera =
      Eigen::Translation3d(1.0, 2.0, 3.0) * Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitZ());
  StairPerceptionParams params;
  params.stair_model = false;
  StairPerception perception(params);
  const FrameResult& r = perception.processDetection(detection, input, pose);
  EXPECT_FALSE(r.has_stair_model);
  ASSERT_EQ(r.line_endpoints.size(), 1u);
  // Camera point (x, y, 1.5) with x = (10 - 79.5) / 100 * 1.5, y = (50 - 59.5) / 100 * 1.5,
  // turned 90 degrees about z (x' = -y, y' = x) and moved by (1, 2, 3).
  const double x = (10 - 79.5) / 100.0 * 1.5, y = (50 - 59.5) / 100.0 * 1.5;
  EXPECT_NEAR(r.line_endpoints[0].start.x(), 1.0 - y, 1e-6);
  EXPECT_NEAR(r.line_endpoints[0].start.y(), 2.0 + x, 1e-6);
  EXPECT_NEAR(r.line_endpoints[0].start.z(), 3.0 + 1.5, 1e-6);
  EXPECT_NEAR(r.line_endpoints[0].end.y(), 2.0 + (150 - 79.5) / 100.0 * 1.5, 1e-6);
  EXPECT_TRUE(r.detected);
  EXPECT_FLOAT_EQ(r.confidence, 0.7f);

  // Without depth: no 3D endpoints, no stair model.
  input.depth.release();
  const FrameResult& flat = perception.processDetection(detection, input, pose);
  EXPECT_FALSE(flat.depth_valid);
  EXPECT_TRUE(flat.depth.empty());
  EXPECT_TRUE(std::isnan(flat.line_endpoints[0].start.x()));
  EXPECT_TRUE(std::isnan(flat.line_endpoints[0].end.z()));
}

TEST(StairPerception, RunsTheNetworkAndFillsEveryTiming) {
  ModelOptions model;
  model.path = std::string(STAIRNET_TEST_DATA_DIR) + "/tiny_stairnet.onnx";
  SceneFrame s(27);
  StairPerception perception(model, StairPerceptionParams());
  ASSERT_NE(perception.pipeline(), nullptr);
  const FrameResult& r = perception.process(s.input, s.pose);
  EXPECT_EQ(r.detection.class_mask.size(), s.input.image.size());
  EXPECT_EQ(r.line_endpoints.size(), r.detection.lines.size());
  EXPECT_TRUE(r.has_stair_model);
  const PerceptionTimings& t = r.timings;
  EXPECT_GT(t.network.inference_ms, 0.0);
  EXPECT_GT(t.network.total_ms, 0.0);
  EXPECT_GT(t.stair_model_ms, 0.0);
  EXPECT_EQ(t.cloud_filter_ms, 0.0);  // the filter is off
  // Each stage once, inside the whole call.
  EXPECT_GE(t.total_ms, t.network.total_ms + t.line_endpoints_ms + t.stair_model_ms +
                            t.footholds_ms + t.tracking_ms);

  // Without a network, process() refuses; a detection made elsewhere times no network.
  StairPerception without{StairPerceptionParams()};
  EXPECT_EQ(without.pipeline(), nullptr);
  EXPECT_THROW(without.process(s.input, s.pose), std::logic_error);
  const FrameResult& elsewhere = without.processDetection(s.detection, s.input, s.pose);
  EXPECT_EQ(elsewhere.timings.network.total_ms, 0.0);
  EXPECT_GT(elsewhere.timings.stair_model_ms, 0.0);
}

TEST(StairPerception, SurfaceFractionCountsRiserAndTreadPixels) {
  cv::Mat mask(10, 10, CV_8UC1, cv::Scalar(kBackground));
  EXPECT_DOUBLE_EQ(surfaceFraction(mask), 0.0);
  mask(cv::Rect(0, 0, 5, 1)).setTo(kTread);
  mask(cv::Rect(0, 1, 3, 1)).setTo(kRiser);
  EXPECT_DOUBLE_EQ(surfaceFraction(mask), 0.08);
  EXPECT_DOUBLE_EQ(surfaceFraction(cv::Mat()), 0.0);
}

}  // namespace
}  // namespace stairnet
