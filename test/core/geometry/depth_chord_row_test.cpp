// DepthChordRow (a row of cells' chord tests in one loop) against chordVerdict cell by cell: the
// same verdicts and riser normals, bit for bit, on a generated frame, for chords of several
// lengths and widths and for thresholds that take every branch of chordVerdict.

#include <cstdint>

#include <gtest/gtest.h>

#include "generated_scene.hpp"
#include "stairnet/geometry/depth_chord_row.hpp"
#include "stairnet/geometry/depth_chords.hpp"

namespace stairnet {
namespace {

constexpr int kCell = 4;

struct Counts {
  int treads = 0, risers = 0, cells = 0;
};

// Every cell centre of the frame through both, with chords k pixels long and `half_width` wide.
// (void: ASSERT_* returns from it at the first difference.)
void compareRows(const test::GeneratedScene& scene, const ChordVoteThresholds& thresholds, int k,
                 int half_width, float bend_noise, Counts& counts) {
  const cv::Mat& depth = scene.frame.depth_mm;
  const DepthSampler<std::uint16_t> sampler(depth, scene.intrinsics);
  const Eigen::Vector3f up =
      (scene.frame.world_from_camera.linear().transpose() * Eigen::Vector3d::UnitZ()).cast<float>();
  const int cells = depth.cols / kCell;
  DepthChordRow row_votes;
  for (int row = kCell / 2; row < depth.rows; row += kCell) {
    row_votes.reset(cells);
    for (int cell = 0; cell < cells; ++cell) {
      const int col = cell * kCell + kCell / 2;
      Eigen::Vector3f centre, above = Eigen::Vector3f::Zero(), below = above;
      if (!sampler.point(col, row, centre)) continue;
      const bool down_ok = sampler.point(col, row - k, above, half_width) &&
                           sampler.point(col, row + k, below, half_width);
      row_votes.setDown(cell, centre, down_ok, above, below, bend_noise);
    }
    row_votes.decideDown(thresholds, up);
    for (int cell = 0; cell < cells; ++cell) {
      if (!row_votes.needsAcross(cell)) continue;
      const int col = cell * kCell + kCell / 2;
      Eigen::Vector3f left = Eigen::Vector3f::Zero(), right = left;
      const bool across_ok =
          sampler.point(col - k, row, left, 1) && sampler.point(col + k, row, right, 1);
      row_votes.setAcross(cell, across_ok, left, right);
    }
    row_votes.decide(thresholds, up);
    for (int cell = 0; cell < cells; ++cell) {
      const int col = cell * kCell + kCell / 2;
      Eigen::Vector3f centre;
      Eigen::Vector3f normal = Eigen::Vector3f::Zero();
      const float expected = sampler.point(col, row, centre)
                                 ? chordVerdict(sampler, thresholds, up, col, row, k, centre,
                                                half_width, bend_noise, &normal)
                                 : 0.0f;
      ASSERT_EQ(row_votes.verdict(cell), expected) << col << "," << row << " k " << k;
      if (expected < 0.0f) {
        ASSERT_EQ(row_votes.riserNormal(cell), normal) << col << "," << row << " k " << k;
      }
      counts.treads += expected > 0.0f;
      counts.risers += expected < 0.0f;
      ++counts.cells;
    }
  }
}

TEST(DepthChordRow, GivesChordVerdictsBitForBit) {
  const test::GeneratedScene scene(3);
  const ChordVoteThresholds classifier{0.42f, 0.87f, 0.5f, 0.9f};
  for (const int k : {4, 5, 6}) {
    for (const int half_width : {1, 2, 4}) {
      Counts counts;
      compareRows(scene, classifier, k, half_width, 0.01f, counts);
      // Both kinds of vote were compared, not only cells without one.
      EXPECT_GT(counts.treads, 1000) << "k " << k << " half width " << half_width;
      EXPECT_GT(counts.risers, 300) << "k " << k << " half width " << half_width;
    }
  }
}

TEST(DepthChordRow, FollowsEveryThresholdBranch) {
  const test::GeneratedScene scene(5);
  // A tread without the normal test (the relabeler's thresholds), negative limits (compared by
  // the values themselves, not their squares), and no bend allowance.
  for (const ChordVoteThresholds& thresholds : {ChordVoteThresholds{0.42f, 0.87f, 0.5f, 0.0f},
                                                ChordVoteThresholds{-1.0f, -1.0f, 0.5f, 0.9f},
                                                ChordVoteThresholds{0.3f, 0.95f, 0.8f, 0.95f}}) {
    Counts counts;
    compareRows(scene, thresholds, 4, 1, 0.0f, counts);
    EXPECT_GT(counts.cells, 10000);
  }
}

}  // namespace
}  // namespace stairnet
