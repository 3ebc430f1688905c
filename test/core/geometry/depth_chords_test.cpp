// DepthSampler's cell-centre points (what the DepthSurfaceClassifier hands its chords) against
// averaging the depth again: the same chord verdicts and riser normals on a generated frame,
// and the pixels off the centres still read from the depth.

#include <cmath>
#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

#include "generated_scene.hpp"
#include "stairnet/geometry/depth_chords.hpp"

namespace stairnet {
namespace {

constexpr int kShift = 2;  // 4-pixel cells, the classifier's default grid
constexpr int kHalfCell = 2;

cv::Mat cellCentres(const DepthSampler<std::uint16_t>& sampler, cv::Size cells) {
  const float none = std::numeric_limits<float>::quiet_NaN();
  cv::Mat points(cells, CV_32FC3, cv::Scalar::all(none));
  for (int row = 0; row < cells.height; ++row) {
    for (int col = 0; col < cells.width; ++col) {
      Eigen::Vector3f p;
      if (sampler.point((col << kShift) + kHalfCell, (row << kShift) + kHalfCell, p)) {
        points.at<cv::Vec3f>(row, col) = cv::Vec3f(p.x(), p.y(), p.z());
      }
    }
  }
  return points;
}

TEST(DepthChords, CellCentrePointsGiveTheVerdictsOfTheDepthItself) {
  const test::GeneratedScene scene(3);
  const cv::Mat& depth = scene.frame.depth_mm;
  const DepthSampler<std::uint16_t> direct(depth, scene.intrinsics);
  DepthSampler<std::uint16_t> cached(depth, scene.intrinsics);
  const cv::Mat centres = cellCentres(direct, cv::Size(depth.cols >> kShift, depth.rows >> kShift));
  cached.cell_points = &centres;
  cached.cell_shift = kShift;
  const Eigen::Vector3f up =
      (scene.frame.world_from_camera.linear().transpose() * Eigen::Vector3d::UnitZ()).cast<float>();
  const ChordVoteThresholds thresholds{0.42f, 0.87f, 0.5f, 0.9f};
  int votes = 0, cells = 0;
  for (int row = kHalfCell; row < depth.rows; row += 1 << kShift) {
    for (int col = kHalfCell; col < depth.cols; col += 1 << kShift) {
      Eigen::Vector3f centre;
      if (!direct.point(col, row, centre)) continue;
      ++cells;
      // Chords ending on other cells' centres (k 4, half width 1) and off them.
      for (const int k : {4, 5, 6}) {
        for (const int half_width : {1, 2, 4}) {
          Eigen::Vector3f direct_normal = Eigen::Vector3f::Zero();
          Eigen::Vector3f cached_normal = Eigen::Vector3f::Zero();
          const float expected = chordVerdict(direct, thresholds, up, col, row, k, centre,
                                              half_width, 0.01f, &direct_normal);
          const float verdict = chordVerdict(cached, thresholds, up, col, row, k, centre,
                                             half_width, 0.01f, &cached_normal);
          ASSERT_EQ(verdict, expected) << col << "," << row << " k " << k;
          ASSERT_EQ(cached_normal, direct_normal) << col << "," << row << " k " << k;
          votes += expected != 0.0f;
        }
      }
    }
  }
  EXPECT_GT(cells, 10000);
  EXPECT_GT(votes, 20000);  // most cells of the frame vote: the comparison saw both kinds
}

TEST(DepthChords, PixelsOffTheCellCentresReadTheDepth) {
  // A wall 2 m away facing the camera, with a hole at pixel (41, 30); the cell grid is stale
  // (all 5 m) so that only pixels read from it show 5 m.
  cv::Mat depth(64, 64, CV_16UC1, cv::Scalar(2000));
  depth.at<std::uint16_t>(30, 41) = 0;
  PinholeIntrinsics intrinsics;
  intrinsics.fx = intrinsics.fy = 60.0;
  intrinsics.cx = intrinsics.cy = 31.5;
  intrinsics.width = intrinsics.height = 64;
  const cv::Mat stale(16, 16, CV_32FC3, cv::Scalar(0.0f, 0.0f, 5.0f));
  DepthSampler<std::uint16_t> sampler(depth, intrinsics);
  sampler.cell_points = &stale;
  sampler.cell_shift = kShift;
  Eigen::Vector3f p;
  ASSERT_TRUE(sampler.point(6, 10, p));  // cell (1, 2)'s centre
  EXPECT_FLOAT_EQ(p.z(), 5.0f);
  ASSERT_TRUE(sampler.point(6, 10, p, 2));  // wider than the cells' points: the depth
  EXPECT_FLOAT_EQ(p.z(), 2.0f);
  ASSERT_TRUE(sampler.point(7, 10, p));  // off the centres
  EXPECT_FLOAT_EQ(p.z(), 2.0f);
  // Off the centres the hole still counts: the mean of the two pixels either side of it.
  ASSERT_TRUE(sampler.point(41, 30, p));
  EXPECT_FLOAT_EQ(p.z(), 2.0f);
  EXPECT_FLOAT_EQ(p.x(), (41.0f - 31.5f) / 60.0f * 2.0f);
  // A cell without a point (NaN) has no depth, whatever the image holds.
  cv::Mat with_gap = stale.clone();
  with_gap.at<cv::Vec3f>(2, 1) = cv::Vec3f(0.0f, 0.0f, std::numeric_limits<float>::quiet_NaN());
  sampler.cell_points = &with_gap;
  EXPECT_FALSE(sampler.point(6, 10, p));
}

}  // namespace
}  // namespace stairnet
