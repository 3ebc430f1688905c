// DepthSurfaceClassifier on generated D435i-like frames (the generator's noisy, speckled depth
// with holes): per-class agreement with the generator's ground-truth classes, and the bad
// inputs (no depth, unknown gravity, another resolution, extra holes); a hand-made floor and wall.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "generated_scene.hpp"
#include "geometry_test_stairs.hpp"
#include "stairnet/class_mask.hpp"
#include "stairnet/geometry/depth_surface_classifier.hpp"

namespace stairnet {
namespace {

// Up in the generated frame's optical frame (the generator's world frame has z up).
Eigen::Vector3d upInCamera(const synth::SyntheticFrame& frame) {
  return frame.world_from_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
}

// Pixel tallies of labels against the ground truth, over pixels with depth.
struct Agreement {
  long long tread = 0, riser = 0;                    // true tread / riser pixels
  long long tread_as_tread = 0, riser_as_riser = 0;  // labelled right
  long long tread_as_riser = 0, riser_as_tread = 0;  // labelled the other stair class

  void add(const cv::Mat& labels, const cv::Mat& truth, const cv::Mat& depth) {
    for (int row = 0; row < truth.rows; ++row) {
      for (int col = 0; col < truth.cols; ++col) {
        if (depth.at<std::uint16_t>(row, col) == 0) continue;
        const std::uint8_t t = truth.at<std::uint8_t>(row, col);
        const std::uint8_t l = labels.at<std::uint8_t>(row, col);
        if (t == kTread) {
          ++tread;
          tread_as_tread += l == kTread;
          tread_as_riser += l == kRiser;
        } else if (t == kRiser) {
          ++riser;
          riser_as_riser += l == kRiser;
          riser_as_tread += l == kTread;
        }
      }
    }
  }
  static double share(long long part, long long whole) {
    return whole > 0 ? static_cast<double>(part) / static_cast<double>(whole) : 0.0;
  }
  double treadRecall() const { return share(tread_as_tread, tread); }
  double riserRecall() const { return share(riser_as_riser, riser); }
  double treadAsRiser() const { return share(tread_as_riser, tread); }
  double riserAsTread() const { return share(riser_as_tread, riser); }
};

Agreement classifyScenes(int first, int count) {
  Agreement agreement;
  DepthSurfaceClassifier classifier;
  cv::Mat labels;
  for (int index = first; index < first + count; ++index) {
    const test::GeneratedScene scene(index);
    EXPECT_TRUE(classifier.classify(scene.frame.depth_mm, scene.intrinsics, upInCamera(scene.frame),
                                    labels))
        << classifier.failureReason();
    agreement.add(labels, scene.frame.class_mask, scene.frame.depth_mm);
  }
  std::printf("tread %.3f (as riser %.3f), riser %.3f (as tread %.3f) of %lld / %lld pixels\n",
              agreement.treadRecall(), agreement.treadAsRiser(), agreement.riserRecall(),
              agreement.riserAsTread(), agreement.tread, agreement.riser);
  return agreement;
}

TEST(DepthSurfaceClassifier, AgreesWithTheGroundTruthOnGeneratedScenes) {
  // 40 scenes of the evaluator's set at 0.5-4 m, ascending and descending, D435i-like depth.
  // Measured: tread 0.89, riser 0.79 (risers lose their edge bands and far, small risers),
  // tread labelled riser 0.000, riser labelled tread 0.009.
  const Agreement agreement = classifyScenes(0, 40);
  EXPECT_GT(agreement.treadRecall(), 0.85);
  EXPECT_GT(agreement.riserRecall(), 0.72);
  EXPECT_LT(agreement.treadAsRiser(), 0.005);
  EXPECT_LT(agreement.riserAsTread(), 0.025);
}

TEST(DepthSurfaceClassifier, FloatDepthInMetresGivesTheSameLabels) {
  const test::GeneratedScene scene(31);
  cv::Mat metres;
  scene.frame.depth_mm.convertTo(metres, CV_32FC1, 0.001);
  DepthSurfaceClassifier classifier;
  cv::Mat from_mm, from_m;
  ASSERT_TRUE(classifier.classify(scene.frame.depth_mm, scene.intrinsics, upInCamera(scene.frame),
                                  from_mm));
  ASSERT_TRUE(classifier.classify(metres, scene.intrinsics, upInCamera(scene.frame), from_m));
  EXPECT_EQ(cv::countNonZero(from_mm != from_m), 0);
  EXPECT_GT(classifier.treadPixels(), 0);
  EXPECT_GT(classifier.riserPixels(), 0);
}

TEST(DepthSurfaceClassifier, HolesAreOtherAndTheRestKeepsItsLabels) {
  const test::GeneratedScene scene(2);
  DepthSurfaceClassifier classifier;
  const Eigen::Vector3d up = upInCamera(scene.frame);
  cv::Mat whole, holed_labels;
  ASSERT_TRUE(classifier.classify(scene.frame.depth_mm, scene.intrinsics, up, whole));
  // A 100 x 80 hole in the middle of the image and every 7th pixel of every row dropped
  // (speckle): pixels without depth are "other", the others far from the hole keep their class.
  cv::Mat holed = scene.frame.depth_mm.clone();
  const cv::Rect hole(270, 200, 100, 80);
  holed(hole).setTo(0);
  for (int row = 0; row < holed.rows; ++row) {
    for (int col = row % 7; col < holed.cols; col += 7) holed.at<std::uint16_t>(row, col) = 0;
  }
  ASSERT_TRUE(classifier.classify(holed, scene.intrinsics, up, holed_labels));
  EXPECT_EQ(cv::countNonZero(holed_labels(hole)), 0);
  cv::Mat far_from_hole(holed.size(), CV_8UC1, cv::Scalar(255));
  far_from_hole(cv::Rect(hole.x - 40, hole.y - 40, hole.width + 80, hole.height + 80)).setTo(0);
  far_from_hole.setTo(0, holed == 0);
  const int compared = cv::countNonZero(far_from_hole);
  const cv::Mat changed = (whole != holed_labels) & far_from_hole;
  EXPECT_LT(cv::countNonZero(changed), 0.05 * compared);
  Agreement agreement, whole_agreement;
  agreement.add(holed_labels, scene.frame.class_mask, holed);
  whole_agreement.add(whole, scene.frame.class_mask, scene.frame.depth_mm);
  std::printf("holes: tread %.3f riser %.3f; without: tread %.3f riser %.3f\n",
              agreement.treadRecall(), agreement.riserRecall(), whole_agreement.treadRecall(),
              whole_agreement.riserRecall());
  EXPECT_GT(agreement.treadRecall(), 0.9 * whole_agreement.treadRecall());
  EXPECT_GE(agreement.riserRecall(), 0.8 * whole_agreement.riserRecall());
  EXPECT_GT(whole_agreement.treadRecall(), 0.8);
}

TEST(DepthSurfaceClassifier, ExtraNoiseGrowingWithRangeMakesFewCrossLabels) {
  // Twice the generator's noise again (Gaussian, sigma 0.003 z^2): fewer pixels decided, but
  // hardly any tread called riser or riser called tread.
  Agreement agreement;
  DepthSurfaceClassifier classifier;
  cv::RNG rng(7);
  cv::Mat labels;
  for (int index = 0; index < 20; ++index) {
    const test::GeneratedScene scene(index);
    cv::Mat noisy = scene.frame.depth_mm.clone();
    for (int row = 0; row < noisy.rows; ++row) {
      for (int col = 0; col < noisy.cols; ++col) {
        std::uint16_t& mm = noisy.at<std::uint16_t>(row, col);
        if (mm == 0) continue;
        const double z = 0.001 * mm;
        mm = cv::saturate_cast<std::uint16_t>(mm + 1000.0 * rng.gaussian(0.003 * z * z));
      }
    }
    ASSERT_TRUE(classifier.classify(noisy, scene.intrinsics, upInCamera(scene.frame), labels));
    agreement.add(labels, scene.frame.class_mask, noisy);
  }
  std::printf("noisy: tread %.3f (as riser %.3f), riser %.3f (as tread %.3f)\n",
              agreement.treadRecall(), agreement.treadAsRiser(), agreement.riserRecall(),
              agreement.riserAsTread());
  EXPECT_GT(agreement.treadRecall(), 0.6);
  EXPECT_LT(agreement.treadAsRiser(), 0.01);
  EXPECT_LT(agreement.riserAsTread(), 0.04);
}

TEST(DepthSurfaceClassifier, DepthAtHalfTheResolutionIsClassifiedAtItsOwnSize) {
  const test::GeneratedScene scene(2);
  cv::Mat half_depth, half_truth;
  cv::resize(scene.frame.depth_mm, half_depth, cv::Size(320, 240), 0, 0, cv::INTER_NEAREST);
  cv::resize(scene.frame.class_mask, half_truth, cv::Size(320, 240), 0, 0, cv::INTER_NEAREST);
  const PinholeIntrinsics half = scene.intrinsics.scaledTo(cv::Size(320, 240));
  DepthSurfaceClassifier classifier;
  cv::Mat labels;
  ASSERT_TRUE(classifier.classify(half_depth, half, upInCamera(scene.frame), labels));
  EXPECT_EQ(labels.size(), half_depth.size());
  Agreement agreement, full;
  agreement.add(labels, half_truth, half_depth);
  cv::Mat full_labels;
  ASSERT_TRUE(classifier.classify(scene.frame.depth_mm, scene.intrinsics, upInCamera(scene.frame),
                                  full_labels));
  full.add(full_labels, scene.frame.class_mask, scene.frame.depth_mm);
  std::printf("half resolution: tread %.3f riser %.3f; full: tread %.3f riser %.3f\n",
              agreement.treadRecall(), agreement.riserRecall(), full.treadRecall(),
              full.riserRecall());
  EXPECT_GT(agreement.treadRecall(), 0.8 * full.treadRecall());
  EXPECT_LT(agreement.treadAsRiser(), 0.01);
}

// A level camera 0.6 m above a floor that ends at a wall 2.5 m ahead (depth in exact mm): the
// floor's rows hold z = 0.6 m * fy / (row - cy), the wall's z = 2.5 m. The floor is tread; the
// wall, about 1.6 m tall in view, is vertical but far taller than a step: neither riser nor
// tread.
TEST(DepthSurfaceClassifier, AHandMadeFloorIsTreadAndTheWallBeyondItNeither) {
  const PinholeIntrinsics intrinsics = test::testIntrinsics();  // 640 x 480, f 615 px
  constexpr double kHeight = 0.6, kWall = 2.5;
  cv::Mat depth(480, 640, CV_16UC1);
  for (int row = 0; row < depth.rows; ++row) {
    const double below = row - intrinsics.cy;
    const double floor_z = below > 0.0 ? kHeight * intrinsics.fy / below : kWall;
    depth.row(row).setTo(std::lround(1000.0 * std::min(floor_z, kWall)));
  }
  // The wall's foot: floor_z = 2.5 m at row 387.
  const int foot = static_cast<int>(intrinsics.cy + kHeight * intrinsics.fy / kWall);
  DepthSurfaceClassifier classifier;
  cv::Mat labels;
  ASSERT_TRUE(classifier.classify(depth, intrinsics, Eigen::Vector3d(0.0, -1.0, 0.0), labels));
  const cv::Rect floor(40, foot + 24, 560, 480 - foot - 40);
  const cv::Rect wall(40, 16, 560, foot - 40);
  const cv::Mat floor_labels = labels(floor), wall_labels = labels(wall);
  EXPECT_EQ(cv::countNonZero(floor_labels == kTread), floor.area());
  EXPECT_EQ(cv::countNonZero(wall_labels == kTread), 0);
  EXPECT_EQ(cv::countNonZero(wall_labels == kRiser), 0);
  EXPECT_EQ(classifier.riserPixels(), 0);
  EXPECT_GE(classifier.treadPixels(), floor.area());
}

TEST(DepthSurfaceClassifier, NoDepthOrNoGravityLabelsNothingAndSaysWhy) {
  const test::GeneratedScene scene(31);
  DepthSurfaceClassifier classifier;
  cv::Mat labels;
  const cv::Mat no_depth = cv::Mat::zeros(480, 640, CV_16UC1);
  EXPECT_FALSE(classifier.classify(no_depth, scene.intrinsics, upInCamera(scene.frame), labels));
  EXPECT_EQ(classifier.failureReason(), "depth has no valid pixels");
  EXPECT_EQ(labels.size(), no_depth.size());
  EXPECT_EQ(cv::countNonZero(labels), 0);

  EXPECT_FALSE(
      classifier.classify(scene.frame.depth_mm, scene.intrinsics, Eigen::Vector3d::Zero(), labels));
  EXPECT_NE(classifier.failureReason().find("gravity unknown"), std::string::npos);
  EXPECT_EQ(cv::countNonZero(labels), 0);

  EXPECT_FALSE(classifier.classify(cv::Mat(), scene.intrinsics, upInCamera(scene.frame), labels));
  EXPECT_EQ(classifier.failureReason(), "depth image is empty");
  const cv::Mat wrong_type(480, 640, CV_8UC1, cv::Scalar(10));
  EXPECT_FALSE(classifier.classify(wrong_type, scene.intrinsics, upInCamera(scene.frame), labels));
  EXPECT_NE(classifier.failureReason().find("16UC1"), std::string::npos);

  ASSERT_TRUE(
      classifier.classify(scene.frame.depth_mm, scene.intrinsics, upInCamera(scene.frame), labels));
  EXPECT_TRUE(classifier.failureReason().empty());
}

}  // namespace
}  // namespace stairnet
