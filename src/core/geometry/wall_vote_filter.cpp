#include "stairnet/geometry/wall_vote_filter.hpp"
#include "stairnet/geometry/root_compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace stairnet {
namespace {

// Forward neighbours up to kReach cells away (the others link back to these), with their
// distance in cells.
constexpr int kReach = 2;
struct Neighbour {
  int rows, cols;
  float cells_apart;
};
constexpr Neighbour kNeighbours[] = {{0, 1, 1.0f},  {0, 2, 2.0f}, {1, -2, 2.0f}, {1, -1, 1.0f},
                                     {1, 0, 1.0f},  {1, 1, 1.0f}, {1, 2, 2.0f},  {2, -2, 2.0f},
                                     {2, -1, 2.0f}, {2, 0, 2.0f}, {2, 1, 2.0f},  {2, 2, 2.0f}};

Eigen::Vector3f vectorAt(const cv::Vec3f* row, int col) {
  const cv::Vec3f& v = row[col];
  return Eigen::Vector3f(v[0], v[1], v[2]);
}

}  // namespace

int WallVoteFilter::find(int riser) {
  while (parent_[static_cast<std::size_t>(riser)] != riser) {
    int& up = parent_[static_cast<std::size_t>(riser)];
    up = parent_[static_cast<std::size_t>(up)];  // path halving
    riser = up;
  }
  return riser;
}

void WallVoteFilter::gatherRisers(const cv::Mat& votes, const cv::Mat& points,
                                  const cv::Mat& normals) {
  risers_.clear();
  const int padded_cols = votes.cols + 2 * kReach;
  riser_of_cell_.assign(static_cast<std::size_t>(votes.rows + kReach) * padded_cols, -1);
  for (int row = 0; row < votes.rows; ++row) {
    const float* vote_row = votes.ptr<float>(row);
    const cv::Vec3f* point_row = points.ptr<cv::Vec3f>(row);
    const cv::Vec3f* normal_row = normals.ptr<cv::Vec3f>(row);
    int* index_row = riser_of_cell_.data() + static_cast<std::size_t>(row) * padded_cols + kReach;
    for (int col = 0; col < votes.cols; ++col) {
      if (!(vote_row[col] < 0.0f)) continue;
      index_row[col] = static_cast<int>(risers_.size());
      risers_.push_back({row, col, vectorAt(point_row, col), vectorAt(normal_row, col)});
    }
  }
}

int WallVoteFilter::apply(cv::Mat& votes, const cv::Mat& points, const cv::Mat& normals,
                          int cell_pixels, double fy, const Eigen::Vector3f& up_camera) {
  gatherRisers(votes, points, normals);
  const int padded_cols = votes.cols + 2 * kReach;
  const std::size_t count = risers_.size();
  parent_.resize(count);
  normal_sum_.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    parent_[i] = static_cast<int>(i);
    normal_sum_[i] = risers_[i].normal;
  }
  const float pixel_angle = static_cast<float>(cell_pixels / std::max(fy, 1.0));
  // The neighbours' offsets in riser_of_cell_, once per frame.
  constexpr std::size_t kNeighbourCount = sizeof(kNeighbours) / sizeof(kNeighbours[0]);
  int neighbour_offsets[kNeighbourCount];
  for (std::size_t j = 0; j < kNeighbourCount; ++j) {
    neighbour_offsets[j] = kNeighbours[j].rows * padded_cols + kNeighbours[j].cols;
  }
  int* const parent = parent_.data();
  for (std::size_t i = 0; i < count; ++i) {
    const RiserCell& cell = risers_[i];
    const Eigen::Vector3f& p = cell.point;
    const Eigen::Vector3f& n = cell.normal;
    // The distance limits only where a neighbour needs testing: most neighbours already lie on
    // this cell's surface.
    float spacing = 0.0f, noise = 0.0f;
    bool have_limits = false;
    const auto computeLimits = [&] {
      const float range = p.norm();
      // The cells' spacing on the surface grows as it turns away from the ray.
      const float facing = std::max(std::abs(n.dot(p)) / std::max(range, 1e-6f), 0.5f);
      spacing = pixel_angle * range / facing;
      noise = params_.noise_per_m2 * range * range;
      have_limits = true;
    };
    // This cell's root: only this loop's merges move it.
    int a = find(static_cast<int>(i));
    const int* index = riser_of_cell_.data() + static_cast<std::size_t>(cell.row) * padded_cols +
                       kReach + cell.col;
    // The neighbours to visit, found without a branch: a riser there (none in the padding)
    // that `a`, the root, does not parent directly. Cells of one surface need no test (the tests
    // only gate a merge), and a cell `a` parents stays on this cell's surface through the
    // merges below, which only grow it.
    std::uint32_t pending = 0;
    for (std::size_t j = 0; j < kNeighbourCount; ++j) {
      const int other = index[neighbour_offsets[j]];
      const bool visit = other >= 0 && parent[other >= 0 ? other : a] != a;
      pending |= static_cast<std::uint32_t>(visit) << j;
    }
    while (pending != 0) {
      const auto j = static_cast<std::size_t>(__builtin_ctz(pending));
      pending &= pending - 1;
      const Neighbour& offset = kNeighbours[j];
      const int other = index[neighbour_offsets[j]];
      const int b = find(other);
      if (a == b) continue;
      const RiserCell& neighbour = risers_[static_cast<std::size_t>(other)];
      if (neighbour.normal.dot(n) < params_.min_normal_agreement) continue;
      if (!have_limits) computeLimits();
      if (!rootAtMost((neighbour.point - p).squaredNorm(),
                      1.5f * offset.cells_apart * spacing + noise)) {
        continue;
      }
      // Surfaces merge only where their mean normals agree too: near a corner the chords'
      // normals turn smoothly from one surface to the other (a riser and the flight's open
      // side, its stringer), and pairs alone would chain across it.
      Eigen::Vector3f& sum_a = normal_sum_[static_cast<std::size_t>(a)];
      Eigen::Vector3f& sum_b = normal_sum_[static_cast<std::size_t>(b)];
      if (sum_a.dot(sum_b) < params_.min_normal_agreement * sum_a.norm() * sum_b.norm()) continue;
      const int keep = std::min(a, b), gone = std::max(a, b);
      parent_[static_cast<std::size_t>(gone)] = keep;
      normal_sum_[static_cast<std::size_t>(keep)] = sum_a + sum_b;
      a = keep;
    }
  }
  low_.assign(count, INFINITY);
  high_.assign(count, -INFINITY);
  for (std::size_t i = 0; i < count; ++i) {
    const auto root = static_cast<std::size_t>(find(static_cast<int>(i)));
    const float height = up_camera.dot(risers_[i].point);
    low_[root] = std::min(low_[root], height);
    high_[root] = std::max(high_[root], height);
  }
  int cleared = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const auto root = static_cast<std::size_t>(find(static_cast<int>(i)));
    if (high_[root] - low_[root] > params_.max_riser_height) {
      votes.at<float>(risers_[i].row, risers_[i].col) = 0.0f;
      ++cleared;
    }
  }
  return cleared;
}

}  // namespace stairnet
