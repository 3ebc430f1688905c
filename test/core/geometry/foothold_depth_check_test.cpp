#include "stairnet/geometry/foothold_depth_check.hpp"
#include "stairnet/geometry/edge_uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace stairnet {
namespace {

// A hand-made scene in a frame with x ahead, y left, z up: the floor (z = 0), step 1's riser at
// x = 1.5 up to its tread at z = 0.17, the next riser at x = 1.78 up to a tread at z = 0.34;
// the flight spans |y| <= 0.5 with open sides (the floor beside it), optionally a wall at
// y = 0.5 and a thin plate standing in front of the tread. The camera is 1 m above the floor
// at the origin, looking ahead 30 degrees down, 400 px focal length, 320 x 240 pixels.
constexpr double kNosingX = 1.5, kBackX = 1.78, kRise = 0.17, kHalfWidth = 0.5;

struct Scene {
  bool wall = false;
  bool plate = false;  // x = 1.3, |y| <= 0.1, z up to 0.6: hides part of tread 1
  // A ledge beside the flight at tread 1's height, 0.75 <= -y <= 1 (the floor between it and
  // the flight's right side at y = -0.5).
  bool ledge = false;
};

struct Box {
  Eigen::Vector3d min, max;
};

// The ray parameter where origin + t dir enters the axis-aligned box; infinity when it misses.
double hit(const Box& box, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) {
  double near = 0.0, far = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(dir[a]) < 1e-12) {
      if (origin[a] < box.min[a] || origin[a] > box.max[a]) return far;
      continue;
    }
    double t0 = (box.min[a] - origin[a]) / dir[a], t1 = (box.max[a] - origin[a]) / dir[a];
    if (t0 > t1) std::swap(t0, t1);
    near = std::max(near, t0);
    far = std::min(far, t1);
  }
  return near <= far ? near : std::numeric_limits<double>::infinity();
}

struct Camera {
  PinholeIntrinsics intrinsics;
  Eigen::Isometry3d frame_from_camera = Eigen::Isometry3d::Identity();
};

Camera camera() {
  Camera c;
  c.intrinsics.fx = c.intrinsics.fy = 400.0;
  c.intrinsics.cx = 160.0;
  c.intrinsics.cy = 120.0;
  c.intrinsics.width = 320;
  c.intrinsics.height = 240;
  const double pitch = 30.0 * M_PI / 180.0;
  const Eigen::Vector3d forward(std::cos(pitch), 0.0, -std::sin(pitch));
  const Eigen::Vector3d right(0.0, -1.0, 0.0);
  Eigen::Matrix3d rotation;
  rotation << right, forward.cross(right), forward;
  c.frame_from_camera.linear() = rotation;
  c.frame_from_camera.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  return c;
}

// camera() turned round: looking along -x, 30 degrees down.
Camera cameraLookingBack() {
  Camera c = camera();
  const double pitch = 30.0 * M_PI / 180.0;
  const Eigen::Vector3d forward(-std::cos(pitch), 0.0, -std::sin(pitch));
  const Eigen::Vector3d right(0.0, 1.0, 0.0);
  c.frame_from_camera.linear() << right, forward.cross(right), forward;
  return c;
}

// CV_32FC1 metres, exact (no noise), 0 where a ray meets nothing.
cv::Mat render(const Scene& scene, const Camera& c) {
  std::vector<Box> boxes = {
      {{-10.0, -10.0, -1.0}, {10.0, 10.0, 0.0}},                      // floor
      {{kNosingX, -kHalfWidth, 0.0}, {kBackX, kHalfWidth, kRise}},    // step 1
      {{kBackX, -kHalfWidth, 0.0}, {10.0, kHalfWidth, 2.0 * kRise}},  // step 2 and beyond
  };
  if (scene.wall) boxes.push_back({{0.5, kHalfWidth, 0.0}, {10.0, kHalfWidth + 0.1, 2.0}});
  if (scene.plate) boxes.push_back({{1.3, -0.1, 0.0}, {1.31, 0.1, 0.6}});
  if (scene.ledge) boxes.push_back({{kNosingX, -1.0, 0.0}, {kBackX, -0.75, kRise}});
  cv::Mat depth(c.intrinsics.height, c.intrinsics.width, CV_32FC1, cv::Scalar(0.0f));
  const Eigen::Vector3d origin = c.frame_from_camera.translation();
  for (int row = 0; row < depth.rows; ++row) {
    for (int col = 0; col < depth.cols; ++col) {
      const Eigen::Vector3d ray_camera((col - c.intrinsics.cx) / c.intrinsics.fx,
                                       (row - c.intrinsics.cy) / c.intrinsics.fy, 1.0);
      const Eigen::Vector3d dir = c.frame_from_camera.linear() * ray_camera;
      double t = std::numeric_limits<double>::infinity();
      for (const Box& box : boxes) t = std::min(t, hit(box, origin, dir));
      // ray_camera has z = 1: the parameter is the camera depth.
      if (std::isfinite(t)) depth.at<float>(row, col) = static_cast<float>(t);
    }
  }
  return depth;
}

// Step 1 as an estimate in the scene's frame, its nosing at nosing_x and its right side at
// right_y (the true ones: 1.5 and -0.5); its back edge is the true one. Every edge has a
// sigma of 5 mm, so that a region from true edges lies 1 cm inside each margin (a sample's
// pixel can be half a pixel, about 3 mm here, off its point).
constexpr double kSigma = 0.005;
StairEstimate stepEstimate(double nosing_x = kNosingX, double right_y = -kHalfWidth,
                           double height = kRise, double back_x = kBackX) {
  StairEstimate estimate;
  estimate.detected = true;
  estimate.step_count = 1;
  StairStepEstimate step;
  step.nosing_start = Eigen::Vector3d(nosing_x, right_y, height);
  step.nosing_end = Eigen::Vector3d(nosing_x, kHalfWidth, height);
  step.run = back_x - nosing_x;
  // The estimator's own sigmas, which calibrate to kSigma.
  step.nosing_stddev = kSigma / kOwnNosingSigmaScale;
  step.back_stddev = kSigma;
  step.start_side_stddev = step.end_side_stddev = kSigma / kOwnSideSigmaScale;
  step.has_tread = true;
  step.tread_plane.normal = Eigen::Vector3d::UnitZ();
  step.tread_plane.offset = -height;
  estimate.steps.push_back(step);
  return estimate;
}

struct Checked {
  Foothold before, after;
};

Checked check(const StairEstimate& estimate, const cv::Mat& depth, const Camera& c,
              bool tracked = false) {
  std::vector<Foothold> footholds;
  computeFootholds(estimate, FootholdParams(), footholds);
  Checked result;
  result.before = footholds.at(0);
  FootholdDepthView view;
  view.depth = &depth;
  view.intrinsics = c.intrinsics;
  view.frame_from_camera = c.frame_from_camera;
  if (tracked) {
    checkTrackedFootholdsAgainstDepth(estimate, FootholdParams(), view, footholds);
  } else {
    checkFootholdsAgainstDepth(estimate, FootholdParams(), view, footholds);
  }
  result.after = footholds.at(0);
  return result;
}

// Region corners: [0] front right, [1] back right, [2] back left, [3] front left.
double frontX(const Foothold& f) { return f.region[0].x(); }
double rightY(const Foothold& f) { return f.region[0].y(); }
double leftY(const Foothold& f) { return f.region[3].y(); }
double backX(const Foothold& f) { return f.region[1].x(); }

void expectSameRegion(const Foothold& a, const Foothold& b) {
  EXPECT_EQ(a.status, b.status);
  ASSERT_EQ(a.has_region, b.has_region);
  for (int i = 0; i < 4; ++i) EXPECT_LT((a.region[i] - b.region[i]).norm(), 1e-9) << i;
}

const FootholdParams kDefaults;
// A trimmed edge lands at most a scan step plus the threshold's lag (under 3 cm here) inside
// the margin from the true edge.
constexpr double kMaxLag = 0.03;

TEST(FootholdDepthCheck, LeavesARegionOnTheTrueTreadAlone) {
  const Camera c = camera();
  const Checked r = check(stepEstimate(), render(Scene(), c), c);
  ASSERT_TRUE(r.before.usable());
  expectSameRegion(r.before, r.after);
}

TEST(FootholdDepthCheck, TrimsARegionThatOverrunsTheNosing) {
  const Camera c = camera();
  // The nosing placed 6 cm in front of the true one: the region starts 1 cm before the nosing.
  const Checked r = check(stepEstimate(kNosingX - 0.06), render(Scene(), c), c);
  EXPECT_NEAR(frontX(r.before), kNosingX - 0.01, 1e-9);
  ASSERT_TRUE(r.after.has_region);
  EXPECT_EQ(r.after.status, FootholdStatus::kOk);
  // The scan finds the front at the margin behind the true nosing, within its step and lag: 6 cm
  // or more behind the nosing plus the margin. The depth disagrees with the nosing by that much,
  // so the front moves in by it less kFootholdFrontAgreement once more.
  const double safe_front = kNosingX + kDefaults.front_margin;
  const double excess = 0.06 - kFootholdFrontAgreement;
  EXPECT_GE(frontX(r.after), safe_front + excess);
  EXPECT_LE(frontX(r.after), safe_front + excess + 2.0 * kMaxLag);
  EXPECT_NEAR(r.after.depth, r.before.region[1].x() - frontX(r.after), 1e-9);
  // The sides were right: untouched.
  EXPECT_NEAR(rightY(r.after), rightY(r.before), 1e-9);
  EXPECT_NEAR(leftY(r.after), leftY(r.before), 1e-9);
}

// Spills of 6 cm, and of 20 cm, wider than the scan's 6 cm start: the line there already sees
// the floor beside the flight (or the wall), so the side moves in to where the tread begins.
TEST(FootholdDepthCheck, TrimsASideSpillOverAnOpenSide) {
  const Camera c = camera();
  const cv::Mat depth = render(Scene(), c);
  for (const double spill : {0.06, 0.2}) {
    SCOPED_TRACE(spill);
    const Checked r = check(stepEstimate(kNosingX, -kHalfWidth - spill), depth, c);
    EXPECT_NEAR(rightY(r.before), -kHalfWidth - spill + 0.06, 1e-9);
    ASSERT_TRUE(r.after.usable());
    const double safe_right = -kHalfWidth + kDefaults.side_margin;
    EXPECT_GE(rightY(r.after), safe_right);
    EXPECT_LE(rightY(r.after), safe_right + kMaxLag);
    EXPECT_NEAR(frontX(r.after), frontX(r.before), 1e-9);
    EXPECT_NEAR(leftY(r.after), leftY(r.before), 1e-9);
  }
}

TEST(FootholdDepthCheck, TrimsASideSpillIntoAWall) {
  const Camera c = camera();
  Scene scene;
  scene.wall = true;
  const cv::Mat depth = render(scene, c);
  for (const double spill : {0.06, 0.2}) {
    SCOPED_TRACE(spill);
    // The left side this far into the wall at y = 0.5.
    StairEstimate estimate = stepEstimate();
    estimate.steps[0].nosing_end.y() = kHalfWidth + spill;
    const Checked r = check(estimate, depth, c);
    EXPECT_NEAR(leftY(r.before), kHalfWidth + spill - 0.06, 1e-9);
    ASSERT_TRUE(r.after.usable());
    const double safe_left = kHalfWidth - kDefaults.side_margin;
    EXPECT_LE(leftY(r.after), safe_left);
    EXPECT_GE(leftY(r.after), safe_left - kMaxLag);
    EXPECT_NEAR(rightY(r.after), rightY(r.before), 1e-9);
  }
}

// A side spilled 0.45 m, onto a ledge at the tread's height beyond a gap: the lines near the
// region's side lie on the plane (the ledge), but the support from the region's middle ends at
// the flight's side, and the side moves in to there.
TEST(FootholdDepthCheck, TrimsASideSpilledOverAGapOntoALedge) {
  const Camera c = camera();
  Scene scene;
  scene.ledge = true;
  const Checked r = check(stepEstimate(kNosingX, -kHalfWidth - 0.45), render(scene, c), c);
  // The region's right side on the ledge, 6 cm inside the spilled side.
  EXPECT_NEAR(rightY(r.before), -kHalfWidth - 0.45 + 0.06, 1e-9);
  ASSERT_TRUE(r.after.usable());
  const double safe_right = -kHalfWidth + kDefaults.side_margin;
  EXPECT_GE(rightY(r.after), safe_right);
  EXPECT_LE(rightY(r.after), safe_right + kMaxLag);
  EXPECT_NEAR(leftY(r.after), leftY(r.before), 1e-9);
}

// A side spilled 0.66 m, past the ledge: the scan starts on the floor beyond it, and the first
// lines on the plane inward are the ledge's. The support from the region's middle ends at the
// flight's side (the gap reads farther), so the side moves in to there, not onto the ledge.
// The camera 0.45 m to the right sees the floor beyond the ledge; the left side is out of view.
TEST(FootholdDepthCheck, ASideThatStartsOffTheTreadMovesInPastALedgeToTheFlightsSide) {
  Camera c = camera();
  c.frame_from_camera.translation().y() = -0.45;
  Scene scene;
  scene.ledge = true;
  StairEstimate estimate = stepEstimate(kNosingX, -kHalfWidth - 0.66);
  estimate.steps[0].end_side_at_border = true;
  const Checked r = check(estimate, render(scene, c), c);
  ASSERT_TRUE(r.after.usable());
  const double safe_right = -kHalfWidth + kDefaults.side_margin;
  EXPECT_GE(rightY(r.after), safe_right);
  EXPECT_LE(rightY(r.after), safe_right + kMaxLag);
}

// The run 6 cm too long: the region's back lies 2 cm up the next riser. The camera faces the
// riser, whose nearer depth ends the support: the back moves in to the margin before it.
TEST(FootholdDepthCheck, TrimsARegionThatOverrunsTheNextRiser) {
  const Camera c = camera();
  const Checked r =
      check(stepEstimate(kNosingX, -kHalfWidth, kRise, kBackX + 0.06), render(Scene(), c), c);
  EXPECT_NEAR(backX(r.before), kBackX + 0.02, 1e-9);
  ASSERT_TRUE(r.after.usable());
  const double safe_back = kBackX - kDefaults.back_margin;
  EXPECT_LE(backX(r.after), safe_back);
  EXPECT_GE(backX(r.after), safe_back - kMaxLag);
  EXPECT_NEAR(frontX(r.after), frontX(r.before), 1e-9);
  EXPECT_NEAR(rightY(r.after), rightY(r.before), 1e-9);
  EXPECT_NEAR(leftY(r.after), leftY(r.before), 1e-9);
}

// Seen from beyond the next riser (the camera up the flight, looking back down), the riser's
// face turns away and the tread's back lies behind the step above: the back is not checked.
TEST(FootholdDepthCheck, ABackEdgeSeenFromUpTheFlightIsLeftAlone) {
  // 1 m above tread 2 at x = 2.4, looking back (-x) 30 degrees down.
  Camera c = cameraLookingBack();
  c.frame_from_camera.translation() = Eigen::Vector3d(2.4, 0.0, 2.0 * kRise + 1.0);
  const Checked r =
      check(stepEstimate(kNosingX, -kHalfWidth, kRise, kBackX + 0.06), render(Scene(), c), c);
  ASSERT_TRUE(r.after.has_region);
  EXPECT_NEAR(backX(r.after), backX(r.before), 1e-9);
}

// An object in front of the nosing is no evidence against the region, but the front behind it
// is unchecked: the region keeps its geometry and is withheld.
TEST(FootholdDepthCheck, AnOccludedFrontIsNotSeen) {
  const Camera c = camera();
  Scene scene;
  scene.plate = true;
  const cv::Mat depth = render(scene, c);
  // The plate hides part of the region (its pixels read nearer than the tread).
  const Checked r = check(stepEstimate(), depth, c);
  ASSERT_TRUE(r.before.usable());
  EXPECT_EQ(r.after.status, FootholdStatus::kNotSeen);
  ASSERT_TRUE(r.after.has_region);
  for (int i = 0; i < 4; ++i) EXPECT_LT((r.before.region[i] - r.after.region[i]).norm(), 1e-9);
}

// Holes are no evidence against a region, but a region the depth cannot see at all is
// unchecked: it keeps its geometry and is withheld.
TEST(FootholdDepthCheck, ARegionLostInHolesIsNotSeen) {
  const Camera c = camera();
  cv::Mat depth = render(Scene(), c);
  // No depth over the image's middle rows (the tread, the ring in front of it and some floor).
  depth.rowRange(60, 200).setTo(0.0f);
  const Checked r = check(stepEstimate(), depth, c);
  ASSERT_TRUE(r.before.usable());
  EXPECT_EQ(r.after.status, FootholdStatus::kNotSeen);
  EXPECT_FALSE(r.after.usable());
  ASSERT_TRUE(r.after.has_region);
  for (int i = 0; i < 4; ++i) EXPECT_LT((r.before.region[i] - r.after.region[i]).norm(), 1e-9);
  EXPECT_STREQ(footholdStatusName(r.after.status), "tread not seen by the depth");
}

TEST(FootholdDepthCheck, AFrontLostInHolesIsNotSeen) {
  const Camera c = camera();
  const cv::Mat full = render(Scene(), c);
  // The region seen, everything in front of the nosing (the ring the front scan reads) a hole:
  // the overrun cannot be measured, so the region is neither trimmed nor usable.
  const Checked clean = check(stepEstimate(kNosingX - 0.06), full, c);
  cv::Mat depth = full.clone();
  const Eigen::Isometry3d camera_from_frame = c.frame_from_camera.inverse();
  const Eigen::Vector3d nosing_in_camera = camera_from_frame * Eigen::Vector3d(kNosingX, 0, kRise);
  const int nosing_row = static_cast<int>(
      c.intrinsics.fy * nosing_in_camera.y() / nosing_in_camera.z() + c.intrinsics.cy);
  depth.rowRange(nosing_row, depth.rows).setTo(0.0f);
  const Checked r = check(stepEstimate(kNosingX - 0.06), depth, c);
  ASSERT_TRUE(clean.after.usable());
  EXPECT_GT(frontX(clean.after), frontX(clean.before));
  EXPECT_EQ(r.after.status, FootholdStatus::kNotSeen);
  ASSERT_TRUE(r.after.has_region);
  for (int i = 0; i < 4; ++i) EXPECT_LT((r.before.region[i] - r.after.region[i]).norm(), 1e-9);
}

// A camera level with the tread sees none of it (the riser above hides it): unchecked.
TEST(FootholdDepthCheck, ATreadLevelWithTheCameraIsNotSeen) {
  Camera c = camera();
  c.frame_from_camera.translation().z() = kRise + 0.01;
  const Checked r = check(stepEstimate(), render(Scene(), c), c);
  ASSERT_TRUE(r.before.usable());
  EXPECT_EQ(r.after.status, FootholdStatus::kNotSeen);
}

TEST(FootholdDepthCheck, WithholdsARegionThatTheDepthSeesPast) {
  const Camera c = camera();
  // A step put 40 cm in front of the stair, at tread height: its region floats over the floor.
  StairEstimate estimate = stepEstimate(kNosingX - 0.4);
  estimate.steps[0].run = 0.28;
  const Checked r = check(estimate, render(Scene(), c), c);
  ASSERT_TRUE(r.before.usable());
  EXPECT_EQ(r.after.status, FootholdStatus::kNoDepthSupport);
  EXPECT_FALSE(r.after.usable());
  EXPECT_STREQ(footholdStatusName(r.after.status), "no tread in the depth");
}

TEST(FootholdDepthCheck, AnOverrunTooLargeForTheTreadLeavesItTooShallow) {
  const Camera c = camera();
  // Nosing 15 cm early, run to the true back: trimmed to the margin behind the true nosing,
  // the region is at most 0.28 - 0.04 - (0.03 + 2 sigma) = 0.20 deep; min_depth 0.21 flags it.
  FootholdParams params;
  params.min_depth = 0.21;
  const StairEstimate estimate = stepEstimate(kNosingX - 0.15);
  std::vector<Foothold> footholds;
  computeFootholds(estimate, params, footholds);
  ASSERT_TRUE(footholds[0].usable());
  const cv::Mat depth = render(Scene(), c);
  FootholdDepthView view;
  view.depth = &depth;
  view.intrinsics = c.intrinsics;
  view.frame_from_camera = c.frame_from_camera;
  checkFootholdsAgainstDepth(estimate, params, view, footholds);
  EXPECT_EQ(footholds[0].status, FootholdStatus::kTooShallow);
  EXPECT_GE(frontX(footholds[0]), kNosingX + params.front_margin);
}

// The tracked stair's regions: one in view is checked like the frame's.
TEST(FootholdDepthCheck, ATrackedRegionInViewIsTrimmedLikeTheFramesOwn) {
  const Camera c = camera();
  const cv::Mat depth = render(Scene(), c);
  const StairEstimate estimate = stepEstimate(kNosingX - 0.06);
  const Checked frame = check(estimate, depth, c);
  const Checked tracked = check(estimate, depth, c, true);
  ASSERT_TRUE(frame.after.usable());
  EXPECT_GT(frontX(frame.after), frontX(frame.before));
  expectSameRegion(frame.after, tracked.after);
}

// One out of this frame's view (a step behind the robot) keeps what the tracker knows; the
// frame's own check would withhold it as not seen.
TEST(FootholdDepthCheck, ATrackedRegionOutOfViewKeepsItsRegionAndStatus) {
  // Looking the other way (-x), 30 degrees down: the stair is behind the camera.
  Camera c = cameraLookingBack();
  const cv::Mat depth = render(Scene(), c);
  const Checked tracked = check(stepEstimate(kNosingX - 0.06), depth, c, true);
  ASSERT_TRUE(tracked.before.usable());
  expectSameRegion(tracked.before, tracked.after);
  EXPECT_EQ(check(stepEstimate(kNosingX - 0.06), depth, c).after.status, FootholdStatus::kNotSeen);
}

// The tracker marks no side as cut by the image border: a tracked region whose side's ring
// leaves the image counts that side as at the border (the frame's check, told the side is
// measured, finds it unseen).
TEST(FootholdDepthCheck, ATrackedSideOutOfTheImageCountsAsAtTheBorder) {
  Camera c = camera();
  // 0.55 m to the left: the flight's right side (y = -0.5) is out of the image at the tread.
  c.frame_from_camera.translation().y() = 0.55;
  const cv::Mat depth = render(Scene(), c);
  const Checked frame = check(stepEstimate(), depth, c);
  const Checked tracked = check(stepEstimate(), depth, c, true);
  EXPECT_EQ(frame.after.status, FootholdStatus::kNotSeen);
  ASSERT_TRUE(tracked.after.usable());
  EXPECT_NEAR(leftY(tracked.after), leftY(tracked.before), 1e-9);
}

// `depth` with holes (no depth) where its pixels see a point for which in_hole(point) holds.
template <typename InHole>
cv::Mat withHoles(cv::Mat depth, const Camera& c, InHole in_hole) {
  for (int row = 0; row < depth.rows; ++row) {
    for (int col = 0; col < depth.cols; ++col) {
      const float z = depth.at<float>(row, col);
      const Eigen::Vector3d point =
          c.frame_from_camera * Eigen::Vector3d(z * (col - c.intrinsics.cx) / c.intrinsics.fx,
                                                z * (row - c.intrinsics.cy) / c.intrinsics.fy, z);
      if (z > 0.0f && in_hole(point)) depth.at<float>(row, col) = 0.0f;
    }
  }
  return depth;
}

// The estimate puts the right side at the image border, but the image shows the ring beyond
// it, where the depth has holes (and on the tread's outer 2 cm): the side is not at the border
// and the depth does not show it, so the region is withheld as it is without the flag.
TEST(FootholdDepthCheck, ASideSaidToBeAtTheBorderThatTheImageShowsIsChecked) {
  const Camera c = camera();
  const cv::Mat depth = withHoles(render(Scene(), c), c, [](const Eigen::Vector3d& point) {
    return point.y() < -kHalfWidth + 0.02;
  });
  StairEstimate estimate = stepEstimate();
  const Checked unflagged = check(estimate, depth, c);
  estimate.steps[0].start_side_at_border = true;
  const Checked flagged = check(estimate, depth, c);
  ASSERT_TRUE(flagged.before.usable());
  EXPECT_EQ(unflagged.after.status, FootholdStatus::kNotSeen);
  EXPECT_EQ(flagged.after.status, FootholdStatus::kNotSeen);
}

// The camera 0.55 m to the left: the image's border cuts the tread about 0.1 m right of the
// middle, but the estimate's nosing runs on to the flight's right side (at the border, as the
// estimator says). The region stops where the view does, the side margin inside it.
TEST(FootholdDepthCheck, ARegionRunningOutOfTheImageStopsWhereTheViewDoes) {
  Camera c = camera();
  c.frame_from_camera.translation().y() = 0.55;
  StairEstimate estimate = stepEstimate();
  estimate.steps[0].start_side_at_border = true;
  const Checked r = check(estimate, render(Scene(), c), c);
  ASSERT_TRUE(r.after.usable());
  // Where the view begins across the region's middle: the first point on the tread (1 mm
  // apart) that projects into the image.
  const double middle_x = 0.5 * (frontX(r.before) + backX(r.before));
  const Eigen::Isometry3d camera_from_frame = c.frame_from_camera.inverse();
  double view_y = rightY(r.before);
  for (; view_y < 0.5; view_y += 0.001) {
    const Eigen::Vector3d p = camera_from_frame * Eigen::Vector3d(middle_x, view_y, kRise);
    if (c.intrinsics.fx * p.x() / p.z() + c.intrinsics.cx < c.intrinsics.width - 0.5) break;
  }
  ASSERT_GT(view_y, rightY(r.before) + 0.1);
  // Within a scan step (5 mm) of the margin inside it.
  EXPECT_GE(rightY(r.after), view_y + kDefaults.side_margin);
  EXPECT_LE(rightY(r.after), view_y + kDefaults.side_margin + 0.006);
  EXPECT_NEAR(leftY(r.after), leftY(r.before), kMaxLag);
}

// A region 0.18 m wide whose nosing is turned 0.26 rad against the true one (the direction off
// by 15 degrees, no riser to measure it): one stretch would find the nosing at its middle and
// leave the worse end 2.4 cm short; two stretches give the edge's line, trimmed at that end.
// The depth then disagrees with the nosing by 10 cm there, and the excess over
// kFootholdFrontAgreement leaves the region too shallow to use.
TEST(FootholdDepthCheck, ANarrowRegionsTurnedNosingIsTrimmedAtItsWorseEnd) {
  const Camera c = camera();
  StairEstimate estimate = stepEstimate();
  estimate.steps[0].nosing_start = Eigen::Vector3d(kNosingX - 0.10, -0.15, kRise);
  estimate.steps[0].nosing_end = Eigen::Vector3d(kNosingX - 0.02, 0.15, kRise);
  const Checked r = check(estimate, render(Scene(), c), c);
  ASSERT_NEAR(r.before.width, 0.3 * std::hypot(1.0, 0.08 / 0.3) - 0.12, 1e-9);
  EXPECT_FALSE(r.after.usable());
  if (r.after.has_region) {
    const double safe_front = kNosingX + kDefaults.front_margin;
    // At the region's right corner (the side margin inside the end) the nosing is 8.4 cm off.
    EXPECT_GE(r.after.region[0].x(), safe_front + 0.084 - kFootholdFrontAgreement);
    EXPECT_GE(r.after.region[3].x(), safe_front);
  }
}

// A usable region of a nosing `overrun` in front of the true one (a few centimetres, beyond
// kFootholdFrontAgreement) whose scan found the front between the true margin and max_lag
// behind it. The front then moved in by the excess of the scan's front over the nosing plus the
// margin once more: the scan's is half-way from the nosing plus margin plus agreement.
void expectFrontTrimmedWithin(const Checked& r, double overrun, double max_lag) {
  ASSERT_TRUE(r.after.usable());
  const double safe_front = kNosingX + kDefaults.front_margin;
  const double nosing_front = safe_front - overrun;
  const double scan_front = 0.5 * (frontX(r.after) + nosing_front + kFootholdFrontAgreement);
  EXPECT_GE(scan_front, safe_front);
  EXPECT_LE(scan_front, safe_front + max_lag);
}

// The tread plane (and the nosing) fitted 1.5 cm above the true tread, the nosing 6 cm in front
// of the true one: at this view a pixel sees the tread 2.7 cm further along the climb than where
// its ray meets the fitted plane. The scans place each pixel on the surface the depth shows (the
// plane moved by the region's own offset), so the front still ends behind the true margin.
TEST(FootholdDepthCheck, APlaneFittedAboveTheTreadTrimsToTheTrueNosing) {
  const Camera c = camera();
  expectFrontTrimmedWithin(
      check(stepEstimate(kNosingX - 0.06, -kHalfWidth, kRise + 0.015), render(Scene(), c), c), 0.06,
      kMaxLag);
}

// The nosing turned 0.12 rad against the true one (14 cm in front of it at the right end, 2 cm
// at the left): each 0.3 m stretch finds the nosing where its middle crosses it, which at the
// outer stretches' ends lies up to 1.8 cm further in. The line through the stretches' edges
// trims the front to the true margin at both of the region's ends, and the depth's disagreement
// with the nosing then by far more than the tread's depth.
TEST(FootholdDepthCheck, ANosingTurnedAgainstTheTreadIsTrimmedAtItsWorseEnd) {
  const Camera c = camera();
  StairEstimate estimate = stepEstimate();
  estimate.steps[0].nosing_start.x() = kNosingX - 0.14;
  estimate.steps[0].nosing_end.x() = kNosingX - 0.02;
  const Checked r = check(estimate, render(Scene(), c), c);
  // The depth disagrees with the nosing by 14 cm at the worse end: the excess over
  // kFootholdFrontAgreement leaves nothing of the tread.
  EXPECT_FALSE(r.after.has_region);
  EXPECT_EQ(r.after.status, FootholdStatus::kEmpty);
}

// The sensor drops the pixels at a jump: no depth on the floor within 16 cm of the flight's
// right side, which the tread's lines see from 3 cm to 8 cm past the side. The support is
// shown only up to the last line on the tread, so the side is taken where the hole begins,
// not where the floor reads farther beyond it.
TEST(FootholdDepthCheck, ASideBehindADepthHoleIsTakenWhereTheHoleBegins) {
  const Camera c = camera();
  const cv::Mat depth = withHoles(render(Scene(), c), c, [](const Eigen::Vector3d& point) {
    return point.z() < 0.01 && point.y() > -kHalfWidth - 0.16 && point.y() < -kHalfWidth;
  });
  // The right side 3 cm past the true one: the region's side 3 cm inside it.
  const Checked r = check(stepEstimate(kNosingX, -kHalfWidth - 0.03), depth, c);
  ASSERT_TRUE(r.after.usable());
  const double safe_right = -kHalfWidth + kDefaults.side_margin;
  EXPECT_GE(rightY(r.after), safe_right);
  EXPECT_LE(rightY(r.after), safe_right + kMaxLag);
}

// `depth` (metres) as a stereo matcher rounds it: to disparity steps of step_px at 19.2 px m.
cv::Mat roundedToDisparitySteps(cv::Mat depth, double step_px) {
  const double focal_baseline = 19.2;
  for (float& z : cv::Mat_<float>(depth)) {
    if (z > 0.0f)
      z = static_cast<float>(focal_baseline /
                             (std::round(focal_baseline / (z * step_px)) * step_px));
  }
  return depth;
}

// Regions overrunning the nosing by 5-8 cm end between the true margin and max_lag behind it.
void expectFrontsTrimmedWithin(const cv::Mat& depth, const Camera& c, double max_lag) {
  for (const double overrun : {0.05, 0.06, 0.07, 0.08}) {
    SCOPED_TRACE(overrun);
    expectFrontTrimmedWithin(check(stepEstimate(kNosingX - overrun), depth, c), overrun, max_lag);
  }
}

// Depth rounded to the stereo matcher's disparity steps (a tenth of a pixel at 19.2 px m:
// 1.5 cm at 1.7 m) with no noise to dither the rounding: a line across the climb reads one
// rounded depth, off by up to half a step, and the front still ends behind the true margin.
TEST(FootholdDepthCheck, DepthRoundedToDisparityStepsStillTrimsToTheTrueNosing) {
  const Camera c = camera();
  expectFrontsTrimmedWithin(roundedToDisparitySteps(render(Scene(), c), 0.1), c, kMaxLag);
}

// The same rounding (1/8 pixel steps, 1.2 cm at 1.35 m) seen by a camera turned 5 degrees to
// the left: along a 0.3 m stretch across the climb the depth grows by 2.3 cm, about two steps,
// so the line's pixels take the rounding at every phase and its median leans on no one rounded
// value. The front lands within a line step and the threshold's lag (8 mm) of the true margin;
// adding the bias a line at one depth could carry (q / pi, 4 mm) would put it past that.
TEST(FootholdDepthCheck, RoundingAveragedAlongATurnedLineAddsNoBias) {
  Camera c = camera();
  c.frame_from_camera.linear() =
      Eigen::AngleAxisd(5.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      c.frame_from_camera.linear();
  expectFrontsTrimmedWithin(roundedToDisparitySteps(render(Scene(), c), 0.125), c, 0.008);
}

TEST(FootholdDepthCheck, WithoutUsableDepthNothingChanges) {
  const Camera c = camera();
  std::vector<Foothold> footholds;
  const StairEstimate estimate = stepEstimate(kNosingX - 0.06);
  computeFootholds(estimate, FootholdParams(), footholds);
  const Foothold before = footholds[0];
  FootholdDepthView view;  // no image
  view.intrinsics = c.intrinsics;
  checkFootholdsAgainstDepth(estimate, FootholdParams(), view, footholds);
  expectSameRegion(before, footholds[0]);
  const cv::Mat wrong_size(10, 10, CV_32FC1, cv::Scalar(1.0f));
  view.depth = &wrong_size;
  EXPECT_FALSE(view.usable());
  checkFootholdsAgainstDepth(estimate, FootholdParams(), view, footholds);
  expectSameRegion(before, footholds[0]);
}

}  // namespace
}  // namespace stairnet
