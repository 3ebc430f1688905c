#include "stairnet_ros/frame_pose_source.hpp"

#include <cmath>
#include <memory>
#include <set>

#include <gtest/gtest.h>
#include <tf2_eigen/tf2_eigen.h>
#include <boost/make_shared.hpp>

#include "geometry_test_stairs.hpp"
#include "stairnet_ros/foothold_markers.hpp"
#include "stairnet_ros/geometry_markers.hpp"
#include "stairnet_ros/stair_model_message.hpp"
#include "stairnet_ros/stair_model_parameters.hpp"
#include "stairnet_ros/stair_model_status.hpp"

namespace stairnet_ros {
namespace {

// A ray-cast stair seen by a camera 1.5 m in front of it; the stair frame is base_link.
struct Scene {
  stairnet::test::TestStair stair;
  Eigen::Isometry3d base_from_camera;
  stairnet::PinholeIntrinsics intrinsics = stairnet::test::testIntrinsics();
  stairnet::test::RenderedStair rendered;
  stairnet::Detection detection;

  Scene() {
    base_from_camera = stairnet::test::cameraLookingAt(Eigen::Vector3d(-1.5, 0.0, 0.83),
                                                       Eigen::Vector3d(0.6, 0.0, 0.0));
    stairnet::test::renderTestStair(stair, base_from_camera, intrinsics, rendered);
    stairnet::test::buildTestClouds(rendered, intrinsics, 1, detection.clouds);
  }
};

// The nodelet's stair chain for a ready detection (no network): the pose from tf or the IMU
// (FramePoseSource), StairPerception, the diagnostics and the messages, as
// StairNetNodelet::processFrame composes them.
class Chain {
 public:
  explicit Chain(std::shared_ptr<tf2_ros::Buffer> tf, StairFrameParams frames = {},
                 stairnet::StairPerceptionParams params = {})
      : poses_(frames, std::move(tf), params.track), perception_(params), status_(frames) {}

  FramePoseSource& poses() { return poses_; }
  stairnet::StairPerception& perception() { return perception_; }
  const StairModelStatus& status() const { return status_; }
  const stairnet::FrameResult& result() const { return *result_; }
  const FrameGeometry& geometry() const { return geometry_; }

  // Fills `model` and, when the tracker ran, `tracked` (returns whether it did); appends the
  // stair markers to `markers` (may be null).
  bool process(const stairnet::Detection& detection, const cv::Mat& depth,
               const stairnet::PinholeIntrinsics& k, const std_msgs::Header& camera,
               StairModel& model, visualization_msgs::MarkerArray* markers = nullptr,
               StairModel* tracked = nullptr) {
    geometry_ = poses_.lookup(camera);
    stairnet::FrameInput input;
    input.depth = depth;
    input.depth_intrinsics = k;
    result_ = &perception_.processDetection(detection, input, geometry_.pose);
    status_.record(camera, geometry_, *result_, perception_);
    std_msgs::Header stair_header = camera, fixed_header = camera;
    stair_header.frame_id = geometry_.frame_id;
    fixed_header.frame_id = poses_.params().fixed_frame;
    fillStairModel(*result_, stair_header, {}, model);
    if (markers) appendGeometryMarkers(result_->stair, stair_header, 0, false, *markers);
    if (result_->tracking != stairnet::TrackingState::kTracked) return false;
    if (tracked) fillTrackedStairModel(*result_, fixed_header, {}, *tracked);
    if (markers) appendGeometryMarkers(result_->tracked_stair, fixed_header, 10, true, *markers);
    return true;
  }

 private:
  FramePoseSource poses_;
  stairnet::StairPerception perception_;
  StairModelStatus status_;
  FrameGeometry geometry_;
  const stairnet::FrameResult* result_ = nullptr;
};

std_msgs::Header cameraHeader(double stamp) {
  std_msgs::Header header;
  header.stamp = ros::Time(stamp);
  header.frame_id = "camera_color_optical_frame";
  return header;
}

geometry_msgs::TransformStamped transform(const Eigen::Isometry3d& parent_from_child,
                                          const std::string& parent, const std::string& child) {
  geometry_msgs::TransformStamped t = tf2::eigenToTransform(parent_from_child);
  t.header.frame_id = parent;
  t.child_frame_id = child;
  return t;
}

// The scene's camera on base_link, base_link at odom's origin.
std::shared_ptr<tf2_ros::Buffer> staticTf(const Scene& scene) {
  auto tf = std::make_shared<tf2_ros::Buffer>();
  tf->setTransform(transform(scene.base_from_camera, "base_link", "camera_color_optical_frame"),
                   "test", true);
  tf->setTransform(transform(Eigen::Isometry3d::Identity(), "odom", "base_link"), "test", true);
  return tf;
}

class FramePoseSourceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { ros::Time::init(); }
};

TEST_F(FramePoseSourceTest, TargetFrameFromTfAndTrackedInOdom) {
  const Scene scene;
  auto tf = std::make_shared<tf2_ros::Buffer>();
  const Eigen::Isometry3d odom_from_base =
      Eigen::Translation3d(1.0, 2.0, 0.0) * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ());
  tf->setTransform(transform(scene.base_from_camera, "base_link", "camera_color_optical_frame"),
                   "test", true);
  tf->setTransform(transform(odom_from_base, "odom", "base_link"), "test", true);
  Chain stage(tf);

  StairModel tracked;
  visualization_msgs::MarkerArray markers;
  for (int frame = 0; frame < 3; ++frame) {
    StairModel model;
    markers.markers.clear();
    const std_msgs::Header header = cameraHeader(100.0 + 0.1 * frame);
    ASSERT_TRUE(stage.process(scene.detection, scene.rendered.depth, scene.intrinsics, header,
                              model, &markers, &tracked));
    EXPECT_EQ(model.header.frame_id, "base_link");
    EXPECT_EQ(model.header.stamp, header.stamp);
    EXPECT_TRUE(model.gravity_aligned);
    ASSERT_TRUE(model.detected);
    EXPECT_EQ(model.step_count, static_cast<std::uint32_t>(scene.stair.steps));
    ASSERT_EQ(model.steps.size(), model.step_count);
    EXPECT_NEAR(model.mean_rise, scene.stair.rise, 0.003);
    EXPECT_NEAR(model.mean_run, scene.stair.run, 0.003);
    EXPECT_EQ(model.direction, StairModel::DIRECTION_ASCENDING);
    // Origin at the first nosing (base_link = stair frame here), tread planes z = height.
    EXPECT_NEAR(model.stair_pose.position.x, 0.0, 0.005);
    EXPECT_NEAR(model.steps[1].tread_plane[2], 1.0, 1e-6);
    EXPECT_NEAR(model.steps[1].tread_plane[3], -scene.stair.rise, 0.003);
    EXPECT_EQ(tracked.header.frame_id, "odom");
    EXPECT_EQ(tracked.header.stamp, header.stamp);
  }
  // Tracked after min_hits frames, in odom.
  ASSERT_TRUE(tracked.detected);
  EXPECT_NE(tracked.stair_id, 0u);
  EXPECT_NEAR(tracked.mean_rise, scene.stair.rise, 0.003);
  const Eigen::Vector3d first_nosing = odom_from_base * Eigen::Vector3d::Zero();
  EXPECT_NEAR(tracked.stair_pose.position.x, first_nosing.x(), 0.01);
  EXPECT_NEAR(tracked.stair_pose.position.y, first_nosing.y(), 0.01);
  std::set<int> ids;
  for (const auto& marker : markers.markers) {
    EXPECT_EQ(marker.ns, "stair_geometry");
    EXPECT_EQ(marker.action, visualization_msgs::Marker::ADD);
    ids.insert(marker.id);
  }
  EXPECT_EQ(ids, (std::set<int>{0, 1, 2, 10, 11, 12}));
  diagnostic_updater::DiagnosticStatusWrapper status;
  stage.status().diagnose(status);
  EXPECT_EQ(status.level, diagnostic_msgs::DiagnosticStatus::OK) << status.message;
}

TEST_F(FramePoseSourceTest, NoTrackedStairYetMeansNaNGeometryAndAnIdentityPose) {
  const Scene scene;
  Chain stage(staticTf(scene));
  StairModel model, tracked;
  // One detection: not yet a track (track_min_hits 2), but published so subscribers see it.
  ASSERT_TRUE(stage.process(scene.detection, scene.rendered.depth, scene.intrinsics,
                            cameraHeader(100.0), model, nullptr, &tracked));
  ASSERT_TRUE(model.detected);
  EXPECT_FALSE(tracked.detected);
  EXPECT_EQ(tracked.step_count, 0u);
  EXPECT_EQ(tracked.stair_id, 0u);
  for (const float value :
       {tracked.mean_rise, tracked.mean_run, tracked.width, tracked.mean_rise_stddev,
        tracked.mean_run_stddev, tracked.distance_to_first_step}) {
    EXPECT_TRUE(std::isnan(value)) << value;
  }
  const geometry_msgs::Quaternion& q = tracked.stair_pose.orientation;
  EXPECT_EQ(q.x, 0.0);
  EXPECT_EQ(q.y, 0.0);
  EXPECT_EQ(q.z, 0.0);
  EXPECT_EQ(q.w, 1.0);
}

TEST_F(FramePoseSourceTest, AJumpBackInTimeResetsTheTracker) {
  const Scene scene;
  Chain stage(staticTf(scene));
  StairModel model, tracked;
  std::uint32_t first_id = 0;
  for (int frame = 0; frame < 4; ++frame) {
    ASSERT_TRUE(stage.process(scene.detection, scene.rendered.depth, scene.intrinsics,
                              cameraHeader(110.0 + 0.1 * frame), model, nullptr, &tracked));
    if (tracked.detected && first_id == 0) first_id = tracked.stair_id;
  }
  ASSERT_TRUE(tracked.detected);
  EXPECT_EQ(stage.status().timeJumpResets(), 0u);

  // The bag starts over: its first frame is a fresh tracker's first detection (no track yet),
  // the next ones make the same stair with the first id again.
  ASSERT_TRUE(stage.process(scene.detection, scene.rendered.depth, scene.intrinsics,
                            cameraHeader(110.0), model, nullptr, &tracked));
  EXPECT_EQ(stage.status().timeJumpResets(), 1u);
  EXPECT_FALSE(tracked.detected);
  ASSERT_TRUE(stage.process(scene.detection, scene.rendered.depth, scene.intrinsics,
                            cameraHeader(110.1), model, nullptr, &tracked));
  ASSERT_TRUE(tracked.detected);
  EXPECT_EQ(tracked.stair_id, first_id);
  EXPECT_EQ(stage.status().timeJumpResets(), 1u);
  diagnostic_updater::DiagnosticStatusWrapper status;
  stage.status().diagnose(status);
  bool reported = false;
  for (const auto& entry : status.values) {
    reported |= entry.key == "tracker resets (time jumped back)" && entry.value == "1";
  }
  EXPECT_TRUE(reported);
}

// A legged robot's base_link pitches as it walks: gravity comes from odom (level), so the
// treads stay level in the world though base_link is tilted 4 degrees.
TEST_F(FramePoseSourceTest, GravityFromTheGravityFrameNotTheTiltedTargetFrame) {
  const Scene scene;  // rendered in the level frame, which is odom here
  const Eigen::Isometry3d odom_from_base(
      Eigen::AngleAxisd(4.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()));
  auto tf = std::make_shared<tf2_ros::Buffer>();
  tf->setTransform(transform(odom_from_base.inverse() * scene.base_from_camera, "base_link",
                             "camera_color_optical_frame"),
                   "test", true);
  tf->setTransform(transform(odom_from_base, "odom", "base_link"), "test", true);
  const Eigen::Vector3d up_in_base = odom_from_base.linear().transpose() * Eigen::Vector3d::UnitZ();
  for (const bool from_odom : {true, false}) {
    StairFrameParams frames;
    if (!from_odom) frames.gravity_frame.clear();
    stairnet::StairPerceptionParams params;
    params.track = false;
    Chain stage(tf, frames, params);
    StairModel model;
    stage.process(scene.detection, scene.rendered.depth, scene.intrinsics, cameraHeader(100.0),
                  model, nullptr, nullptr);
    EXPECT_EQ(model.header.frame_id, "base_link");
    if (from_odom) {
      ASSERT_TRUE(model.detected);
      EXPECT_EQ(model.step_count, static_cast<std::uint32_t>(scene.stair.steps));
      EXPECT_NEAR(model.mean_rise, scene.stair.rise, 0.003);
      EXPECT_NEAR(model.mean_run, scene.stair.run, 0.003);
      const Eigen::Vector3d normal(model.steps[1].tread_plane[0], model.steps[1].tread_plane[1],
                                   model.steps[1].tread_plane[2]);
      EXPECT_NEAR(normal.dot(up_in_base), 1.0, 1e-6);
    } else if (model.detected) {
      // base_link's -z as gravity: the treads are held 4 degrees off level.
      const Eigen::Vector3d normal(model.steps[0].tread_plane[0], model.steps[0].tread_plane[1],
                                   model.steps[0].tread_plane[2]);
      EXPECT_LT(normal.dot(up_in_base), std::cos(3.0 * M_PI / 180.0));
    }
  }
}

TEST_F(FramePoseSourceTest, TrackedStairKeepsItsIdWhileTheRobotWalksUp) {
  // The stair stands at odom's origin; the robot walks towards it (and a little sideways), its
  // camera fixed on base_link. Each frame is rendered from the camera's pose in odom.
  const stairnet::test::TestStair stair;
  const stairnet::PinholeIntrinsics intrinsics = stairnet::test::testIntrinsics();
  const Eigen::Vector3d look(2.1, 0.0, -0.83);  // camera 0.83 m up, looking ahead and down
  const Eigen::Isometry3d base_from_camera =
      stairnet::test::cameraLookingAt(Eigen::Vector3d(0.0, 0.0, 0.83), look);
  auto tf = std::make_shared<tf2_ros::Buffer>();
  tf->setTransform(transform(base_from_camera, "base_link", "camera_color_optical_frame"), "test",
                   true);
  Chain stage(tf);

  std::set<std::uint32_t> ids;
  int tracked_frames = 0;
  constexpr int kFrames = 8;
  for (int frame = 0; frame < kFrames; ++frame) {
    const Eigen::Vector3d base_in_odom(-1.5 + 0.05 * frame, 0.02 * frame, 0.0);
    const Eigen::Isometry3d odom_from_base = Eigen::Isometry3d(Eigen::Translation3d(base_in_odom));
    const std_msgs::Header header = cameraHeader(200.0 + 0.1 * frame);
    geometry_msgs::TransformStamped odom_tf = transform(odom_from_base, "odom", "base_link");
    odom_tf.header.stamp = header.stamp;
    tf->setTransform(odom_tf, "test", false);

    stairnet::test::RenderedStair rendered;
    stairnet::test::renderTestStair(stair, odom_from_base * base_from_camera, intrinsics, rendered);
    stairnet::Detection detection;
    stairnet::test::buildTestClouds(rendered, intrinsics, 1, detection.clouds);
    StairModel model, tracked;
    ASSERT_TRUE(
        stage.process(detection, rendered.depth, intrinsics, header, model, nullptr, &tracked));
    ASSERT_TRUE(model.detected) << "frame " << frame;
    EXPECT_EQ(model.header.frame_id, "base_link");
    // Per frame in base_link: the first nosing is as far ahead as the robot is from it.
    EXPECT_NEAR(model.distance_to_first_step, -base_in_odom.x(), 0.01) << "frame " << frame;
    EXPECT_EQ(tracked.header.frame_id, "odom");
    EXPECT_EQ(tracked.header.stamp, header.stamp);
    if (!tracked.detected) continue;
    ++tracked_frames;
    ids.insert(tracked.stair_id);
    // Tracked in odom: the stair stays where it is while the robot moves.
    EXPECT_NEAR(tracked.stair_pose.position.x, 0.0, 0.01) << "frame " << frame;
    EXPECT_NEAR(tracked.stair_pose.position.y, 0.0, 0.01) << "frame " << frame;
    EXPECT_NEAR(tracked.mean_rise, stair.rise, 0.003) << "frame " << frame;
    EXPECT_NEAR(tracked.mean_run, stair.run, 0.003) << "frame " << frame;
  }
  // Published from the second detection on (track_min_hits 2), always as the same stair.
  EXPECT_EQ(tracked_frames, kFrames - 1);
  ASSERT_EQ(ids.size(), 1u);
  EXPECT_NE(*ids.begin(), 0u);
}

TEST_F(FramePoseSourceTest, GravityFromTheImuWithoutTf) {
  const Scene scene;
  Chain stage(nullptr);
  // A resting accelerometer reads "up" (against gravity), here in the optical frame.
  auto imu = boost::make_shared<sensor_msgs::Imu>();
  imu->header = cameraHeader(100.0);
  const Eigen::Vector3d up_in_camera =
      scene.base_from_camera.linear().transpose() * Eigen::Vector3d(0.0, 0.0, 9.81);
  imu->linear_acceleration.x = up_in_camera.x();
  imu->linear_acceleration.y = up_in_camera.y();
  imu->linear_acceleration.z = up_in_camera.z();
  stage.poses().imuCallback(imu);
  StairModel model;
  stage.process(scene.detection, scene.rendered.depth, scene.intrinsics, cameraHeader(100.05),
                model, nullptr, nullptr);
  EXPECT_EQ(model.header.frame_id, "camera_color_optical_frame");
  EXPECT_TRUE(model.gravity_aligned);
  ASSERT_TRUE(model.detected);
  EXPECT_NEAR(model.mean_rise, scene.stair.rise, 0.003);
  // The stair frame's z is up, expressed in the camera frame.
  const Eigen::Quaterniond q(model.stair_pose.orientation.w, model.stair_pose.orientation.x,
                             model.stair_pose.orientation.y, model.stair_pose.orientation.z);
  EXPECT_GT((q * Eigen::Vector3d::UnitZ()).dot(up_in_camera.normalized()), std::cos(0.01));
}

TEST_F(FramePoseSourceTest, CameraFrameWithAWarningWithoutGravity) {
  const Scene scene;
  Chain stage(nullptr);
  StairModel model;
  stage.process(scene.detection, scene.rendered.depth, scene.intrinsics, cameraHeader(100.0), model,
                nullptr, nullptr);
  EXPECT_EQ(model.header.frame_id, "camera_color_optical_frame");
  EXPECT_FALSE(model.gravity_aligned);
  diagnostic_updater::DiagnosticStatusWrapper status;
  stage.status().diagnose(status);
  EXPECT_EQ(status.level, diagnostic_msgs::DiagnosticStatus::WARN);
  EXPECT_NE(status.message.find("no gravity"), std::string::npos) << status.message;
}

// The chain on a ray-cast stair: footholds per frame in base_link and tracked in odom, on the
// true treads; margins too large for the treads flag every step and warn naming the parameters;
// an invalid change is refused.
TEST_F(FramePoseSourceTest, FootholdsPerFrameAndTrackedAndBadMargins) {
  const Scene scene;
  const stairnet::test::TestStair& stair = scene.stair;
  const stairnet::PinholeIntrinsics& k = scene.intrinsics;
  const stairnet::Detection& detection = scene.detection;
  const cv::Mat& depth = scene.rendered.depth;
  auto tf = std::make_shared<tf2_ros::Buffer>();
  const Eigen::Isometry3d odom_from_base(Eigen::Translation3d(1.0, 2.0, 0.0));
  tf->setTransform(transform(scene.base_from_camera, "base_link", "camera_color_optical_frame"),
                   "test", true);
  tf->setTransform(transform(odom_from_base, "odom", "base_link"), "test", true);
  Chain stage(tf);

  std_msgs::Header camera = cameraHeader(100.0);
  StairModel model, tracked;
  for (int frame = 0; frame < 3; ++frame) {
    camera.stamp = ros::Time(100.0 + 0.1 * frame);
    ASSERT_TRUE(stage.process(detection, depth, k, camera, model, nullptr, &tracked));
  }
  ASSERT_EQ(model.steps.size(), static_cast<std::size_t>(stair.steps));
  ASSERT_TRUE(tracked.detected);
  ASSERT_FALSE(tracked.steps.empty());
  for (std::size_t i = 0; i + 1 < model.steps.size(); ++i) {
    const StairStep& step = model.steps[i];
    EXPECT_EQ(step.foothold_status, StairStep::FOOTHOLD_OK) << "step " << i;
    ASSERT_EQ(step.foothold.points.size(), 4u);
    for (const geometry_msgs::Point32& p : step.foothold.points) {
      EXPECT_GE(p.x, stair.nosingX(static_cast<int>(i) + 1) + 0.04 - 1e-3);
      EXPECT_LE(p.x, stair.nosingX(static_cast<int>(i) + 2) - 0.03 + 1e-3);
      EXPECT_LE(std::abs(p.y), 0.5 * stair.width - 0.05 + 1e-3);
    }
  }
  // Tracked: the same treads, in odom (shifted by 1, 2 m).
  const StairStep& tracked_first = tracked.steps[0];
  EXPECT_EQ(tracked_first.foothold_status, StairStep::FOOTHOLD_OK);
  ASSERT_EQ(tracked_first.foothold.points.size(), 4u);
  EXPECT_NEAR(tracked_first.foothold.points[0].x, 1.0 + 0.04, 0.02);
  EXPECT_NEAR(tracked_first.foothold.points[0].y, 2.0 - 0.45, 0.02);

  // Invalid margins are refused, naming the parameter; the previous ones stay.
  stairnet::FootholdParams negative;
  negative.side_margin = -0.05;
  EXPECT_EQ(footholdParamsProblem(negative),
            "~foothold_side_margin must be a finite value >= 0 (got -0.05)");
  EXPECT_FALSE(stage.perception().setFootholdParams(negative));
  stairnet::FootholdParams not_a_number;
  not_a_number.sigma_k = std::nan("");
  EXPECT_NE(footholdParamsProblem(not_a_number).find("~foothold_sigma_k"), std::string::npos);
  EXPECT_FALSE(stage.perception().setFootholdParams(not_a_number));
  EXPECT_EQ(stage.perception().params().footholds.side_margin,
            stairnet::FootholdParams().side_margin);

  // Margins deeper than every tread (the 1.2 m landing too): every step flagged, a WARN naming
  // the parameters.
  stairnet::FootholdParams deep;
  deep.front_margin = 0.8;
  deep.back_margin = 0.6;
  EXPECT_EQ(footholdParamsProblem(deep), "");
  EXPECT_TRUE(stage.perception().setFootholdParams(deep));
  camera.stamp = ros::Time(100.3);
  stage.process(detection, depth, k, camera, model, nullptr, &tracked);
  ASSERT_FALSE(model.steps.empty());
  for (const StairStep& step : model.steps) {
    EXPECT_NE(step.foothold_status, StairStep::FOOTHOLD_OK);
    EXPECT_TRUE(step.foothold.points.empty());
  }
  diagnostic_updater::DiagnosticStatusWrapper status;
  stage.status().diagnose(status);
  EXPECT_EQ(status.level, diagnostic_msgs::DiagnosticStatus::WARN);
  EXPECT_NE(status.message.find("~foothold_front_margin"), std::string::npos) << status.message;
  EXPECT_NE(status.message.find("~foothold_back_margin"), std::string::npos) << status.message;
}

}  // namespace
}  // namespace stairnet_ros
