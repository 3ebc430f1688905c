// WallVoteFilter on hand-built vote grids: a level camera at the origin (optical frame, y down),
// fy = 600 px, 4-pixel cells of a 640 x 480 image; each riser cell holds the camera-frame point
// of its centre's ray on the surface and the surface's horizontal normal.

#include <cmath>

#include <gtest/gtest.h>

#include "stairnet/geometry/wall_vote_filter.hpp"

namespace stairnet {
namespace {

constexpr double kFocal = 600.0;
constexpr int kCell = 4;

struct Grid {
  cv::Mat votes = cv::Mat::zeros(120, 160, CV_32FC1);
  cv::Mat points = cv::Mat::zeros(120, 160, CV_32FC3);
  cv::Mat normals = cv::Mat::zeros(120, 160, CV_32FC3);
  const Eigen::Vector3f up{0.0f, -1.0f, 0.0f};

  // The ray of cell (row, col)'s centre, at depth 1.
  static Eigen::Vector3f ray(int row, int col) {
    return {static_cast<float>((col * kCell + 2 - 320) / kFocal),
            static_cast<float>((row * kCell + 2 - 240) / kFocal), 1.0f};
  }
  void set(int row, int col, const Eigen::Vector3f& point, const Eigen::Vector3f& normal) {
    votes.at<float>(row, col) = -1.0f;
    points.at<cv::Vec3f>(row, col) = cv::Vec3f(point.x(), point.y(), point.z());
    normals.at<cv::Vec3f>(row, col) = cv::Vec3f(normal.x(), normal.y(), normal.z());
  }
  // A surface facing the camera at depth z over rows [row0, row1) and cols [col0, col1).
  void facing(int row0, int row1, int col0, int col1, float z) {
    for (int row = row0; row < row1; ++row) {
      for (int col = col0; col < col1; ++col) set(row, col, z * ray(row, col), {0, 0, -1});
    }
  }
  int cleared(int row0, int row1, int col0, int col1) const {
    int count = 0;
    for (int row = row0; row < row1; ++row) {
      for (int col = col0; col < col1; ++col) count += votes.at<float>(row, col) == 0.0f;
    }
    return count;
  }
  int apply() {
    WallVoteFilter filter;
    return filter.apply(votes, points, normals, kCell, kFocal, up);
  }
};

TEST(WallVoteFilter, AWallTallerThanAStepVotesForNothing) {
  // 2 m away, the whole image height: 1.6 m tall.
  Grid grid;
  grid.facing(0, 120, 40, 80, 2.0f);
  EXPECT_EQ(grid.apply(), 120 * 40);
  EXPECT_EQ(grid.cleared(0, 120, 40, 80), 120 * 40);
}

TEST(WallVoteFilter, RisersStackedInTheImageStayRisers) {
  // Seen from below, two risers touch in the image but lie a run (0.3 m) apart in depth; each
  // is 10 cells = 40 px high, 0.10 and 0.12 m.
  Grid grid;
  grid.facing(60, 70, 20, 140, 1.5f);
  grid.facing(50, 60, 20, 140, 1.8f);
  EXPECT_EQ(grid.apply(), 0);
}

TEST(WallVoteFilter, ARiserMeetingTheFlightsTallOpenSideStaysARiser) {
  // A riser at z = 1.5 m (rows 60-69, 0.1 m high) runs right to where it meets the flight's
  // stringer, the vertical plane x = 0.3 m (normal along x), seen over the whole image height
  // at cols 110-159. Near the corner (cols 104-115) the chords' normals turn smoothly from the
  // riser's to the stringer's, so pairs of cells agree all the way round.
  Grid grid;
  const auto blended = [](int col) {
    const float t = std::clamp((static_cast<float>(col) - 104.0f) / 12.0f, 0.0f, 1.0f);
    return Eigen::Vector3f(-t, 0.0f, -(1.0f - t)).normalized();
  };
  for (int col = 20; col < 160; ++col) {
    for (int row = 0; row < 120; ++row) {
      const Eigen::Vector3f ray = Grid::ray(row, col);
      const float stringer_z = 0.3f / ray.x();
      const bool on_riser = row >= 60 && row < 70 && (col < 110 || stringer_z > 1.5f);
      if (on_riser) {
        grid.set(row, col, 1.5f * ray, blended(col));
      } else if (col >= 110 && stringer_z > 0.0f) {
        grid.set(row, col, stringer_z * ray, blended(col));
      }
    }
  }
  grid.apply();
  EXPECT_EQ(grid.cleared(60, 70, 20, 104), 0);
  // The stringer away from the corner is a wall.
  EXPECT_EQ(grid.cleared(0, 60, 120, 160), 60 * 40);
}

TEST(WallVoteFilter, AHoleOfOneCellDoesNotSplitAWall) {
  // Speckled depth: every other row of cells of a 1.6 m wall has no vote, so no unbroken run is
  // a step high; the surface across the holes still is a wall.
  Grid grid;
  grid.facing(0, 120, 40, 80, 2.0f);
  for (int row = 1; row < 120; row += 2) {
    for (int col = 40; col < 80; ++col) grid.votes.at<float>(row, col) = 0.0f;
  }
  EXPECT_EQ(grid.apply(), 60 * 40);
}

}  // namespace
}  // namespace stairnet
