#include "stairnet/geometry/wall_vote_filter.hpp"

#include <algorithm>
#include <cmath>

namespace stairnet {

int WallVoteFilter::find(int cell) {
  while (parent_[static_cast<std::size_t>(cell)] != cell) {
    int& up = parent_[static_cast<std::size_t>(cell)];
    up = parent_[static_cast<std::size_t>(up)];  // path halving
    cell = up;
  }
  return cell;
}

int WallVoteFilter::apply(cv::Mat& votes, const cv::Mat& points, const cv::Mat& normals,
                          int cell_pixels, double fy, const Eigen::Vector3f& up_camera) {
  const int rows = votes.rows, cols = votes.cols;
  const auto cells = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  parent_.resize(cells);
  for (std::size_t i = 0; i < cells; ++i) parent_[i] = static_cast<int>(i);
  normal_sum_.assign(cells, Eigen::Vector3f::Zero());
  const auto isRiser = [&](int row, int col) { return votes.at<float>(row, col) < 0.0f; };
  const auto point = [&](int row, int col) {
    const cv::Vec3f& p = points.at<cv::Vec3f>(row, col);
    return Eigen::Vector3f(p[0], p[1], p[2]);
  };
  const auto normal = [&](int row, int col) {
    const cv::Vec3f& n = normals.at<cv::Vec3f>(row, col);
    return Eigen::Vector3f(n[0], n[1], n[2]);
  };
  // Forward neighbours up to two cells away (the others link back to these).
  static constexpr int kOffsets[][2] = {{0, 1}, {0, 2},  {1, -2}, {1, -1}, {1, 0}, {1, 1},
                                        {1, 2}, {2, -2}, {2, -1}, {2, 0},  {2, 1}, {2, 2}};
  const float pixel_angle = static_cast<float>(cell_pixels / std::max(fy, 1.0));
  for (int row = 0; row < rows; ++row) {
    for (int col = 0; col < cols; ++col) {
      if (isRiser(row, col))
        normal_sum_[static_cast<std::size_t>(row * cols + col)] = normal(row, col);
    }
  }
  for (int row = 0; row < rows; ++row) {
    for (int col = 0; col < cols; ++col) {
      if (!isRiser(row, col)) continue;
      const Eigen::Vector3f p = point(row, col);
      const Eigen::Vector3f n = normal(row, col);
      const float range = p.norm();
      // The cells' spacing on the surface grows as it turns away from the ray.
      const float facing = std::max(std::abs(n.dot(p)) / std::max(range, 1e-6f), 0.5f);
      const float spacing = pixel_angle * range / facing;
      const float noise = params_.noise_per_m2 * range * range;
      for (const auto& offset : kOffsets) {
        const int r = row + offset[0], c = col + offset[1];
        if (r >= rows || c < 0 || c >= cols || !isRiser(r, c)) continue;
        if (normal(r, c).dot(n) < params_.min_normal_agreement) continue;
        const float cells_apart =
            static_cast<float>(std::max(std::abs(offset[0]), std::abs(offset[1])));
        if ((point(r, c) - p).norm() > 1.5f * cells_apart * spacing + noise) continue;
        // Surfaces merge only where their mean normals agree too: near a corner the chords'
        // normals turn smoothly from one surface to the other (a riser and the flight's open
        // side, its stringer), and pairs alone would chain across it.
        const int a = find(row * cols + col), b = find(r * cols + c);
        if (a == b) continue;
        Eigen::Vector3f& sum_a = normal_sum_[static_cast<std::size_t>(a)];
        Eigen::Vector3f& sum_b = normal_sum_[static_cast<std::size_t>(b)];
        if (sum_a.dot(sum_b) < params_.min_normal_agreement * sum_a.norm() * sum_b.norm()) continue;
        const int keep = std::min(a, b), gone = std::max(a, b);
        parent_[static_cast<std::size_t>(gone)] = keep;
        normal_sum_[static_cast<std::size_t>(keep)] = sum_a + sum_b;
      }
    }
  }
  low_.assign(cells, INFINITY);
  high_.assign(cells, -INFINITY);
  for (int row = 0; row < rows; ++row) {
    for (int col = 0; col < cols; ++col) {
      if (!isRiser(row, col)) continue;
      const auto root = static_cast<std::size_t>(find(row * cols + col));
      const float height = up_camera.dot(point(row, col));
      low_[root] = std::min(low_[root], height);
      high_[root] = std::max(high_[root], height);
    }
  }
  int cleared = 0;
  for (int row = 0; row < rows; ++row) {
    float* vote_row = votes.ptr<float>(row);
    for (int col = 0; col < cols; ++col) {
      if (!(vote_row[col] < 0.0f)) continue;
      const auto root = static_cast<std::size_t>(find(row * cols + col));
      if (high_[root] - low_[root] > params_.max_riser_height) {
        vote_row[col] = 0.0f;
        ++cleared;
      }
    }
  }
  return cleared;
}

}  // namespace stairnet
