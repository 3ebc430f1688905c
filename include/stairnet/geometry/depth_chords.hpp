#pragma once

// The depth's own verdict on a surface's orientation at one pixel, from chords between depth
// points a few pixels apart. Shared by the OrientationRelabeler (which corrects the network's
// classes) and the DepthSurfaceClassifier (which labels the whole depth image).

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "stairnet/camera_intrinsics.hpp"
#include "stairnet/class_mask.hpp"
#include "stairnet/depth_pixel.hpp"
#include "stairnet/geometry/depth_tolerance.hpp"
#include "stairnet/geometry/root_compare.hpp"

namespace stairnet {

// log2 of a grid spacing, rounded down to a power of two (cells by shifts: an integer division
// per point would cost more than the votes).
inline int gridShift(int grid) {
  int shift = 0;
  while ((2 << shift) <= grid) ++shift;
  return shift;
}

// Zeroed vote and decided grids with one cell per 2^shift pixels of an image of `size` (the last
// cells may cover fewer pixels).
inline void resetVoteGrids(const cv::Size& size, int shift, cv::Mat& votes, cv::Mat& decided) {
  const int mask = (1 << shift) - 1;
  const cv::Size cells((size.width + mask) >> shift, (size.height + mask) >> shift);
  votes.create(cells, CV_32FC1);
  votes.setTo(0.0f);
  decided.create(cells, CV_32FC1);
  decided.setTo(0.0f);
}

// Reads one depth image type (CV_16UC1 millimetres, CV_32FC1 metres); false where there is no
// depth.
template <typename DepthT>
struct DepthSampler {
  const cv::Mat& depth;
  float inverse_fx, inverse_fy, cx, cy;
  // Optional: the points (half_width 1) of a grid's cell centres, CV_32FC3 with z NaN where
  // there is none, one cell per 2^cell_shift pixels. point() takes them at those pixels instead
  // of averaging again: the DepthSurfaceClassifier's chords mostly end on other cells' centres.
  const cv::Mat* cell_points = nullptr;
  int cell_shift = 0;

  DepthSampler(const cv::Mat& depth_image, const PinholeIntrinsics& intrinsics)
      : depth(depth_image),
        inverse_fx(static_cast<float>(1.0 / intrinsics.fx)),
        inverse_fy(static_cast<float>(1.0 / intrinsics.fy)),
        cx(static_cast<float>(intrinsics.cx)),
        cy(static_cast<float>(intrinsics.cy)) {}

  // The mean depth of pixel (col, row) and its `half_width` neighbours either side in its row;
  // false without any.
  bool meanDepth(int col, int row, float& z, int half_width = 1) const {
    if (row < 0 || row >= depth.rows || col < half_width || col + half_width >= depth.cols) {
      return false;
    }
    const DepthT* line = depth.ptr<DepthT>(row);
    float sum = 0.0f;
    int count = 0;
    // Without a branch: a pixel without depth adds +0 (the sum, never -0, keeps its value).
    for (int c = col - half_width; c <= col + half_width; ++c) {
      const bool valid = hasDepth(line[c]);
      sum += valid ? depthValueMetres(line[c]) : 0.0f;
      count += valid;
    }
    if (count == 0) return false;
    z = sum / static_cast<float>(count);
    return true;
  }

  // The camera-frame point at (col, row) from the mean depth of its row's 2 half_width + 1
  // pixels.
  bool point(int col, int row, Eigen::Vector3f& out, int half_width = 1) const {
    if (cell_points != nullptr && half_width == 1) {
      const int u = col - (1 << cell_shift) / 2, v = row - (1 << cell_shift) / 2;
      const int cell_col = u >> cell_shift, cell_row = v >> cell_shift;
      if (u >= 0 && v >= 0 && ((u | v) & ((1 << cell_shift) - 1)) == 0 &&
          cell_col < cell_points->cols && cell_row < cell_points->rows) {
        const cv::Vec3f& cached = cell_points->ptr<cv::Vec3f>(cell_row)[cell_col];
        if (std::isnan(cached[2])) return false;
        out = Eigen::Vector3f(cached[0], cached[1], cached[2]);
        return true;
      }
    }
    float z;
    if (!meanDepth(col, row, z, half_width)) return false;
    out = Eigen::Vector3f((static_cast<float>(col) - cx) * inverse_fx * z,
                          (static_cast<float>(row) - cy) * inverse_fy * z, z);
    return true;
  }

  // The chord between the points k pixels either side of pixel along (du, dv) in `out`; false
  // where a neighbour has no depth or an edge lies between them: the centre's point leaves the
  // chord (beyond the depth noise, or bent by more than about 20 degrees and by more than
  // `bend_noise` metres, the noise of a short chord's points), or, at a depth jump, one half of
  // the chord is more than twice the other.
  bool chord(int col, int row, int du, int dv, const Eigen::Vector3f& centre, Eigen::Vector3f& out,
             int half_width = 1, float bend_noise = 0.0f) const {
    Eigen::Vector3f a, b;
    if (!point(col - du, row - dv, a, half_width) || !point(col + du, row + dv, b, half_width)) {
      return false;
    }
    out = a - b;
    const float length_squared = out.squaredNorm();
    if (!(length_squared > 1e-12f)) return false;
    const Eigen::Vector3f offset = centre - b;
    // The lengths below are compared by their squares (root_compare.hpp).
    const float off_line_squared = (offset - offset.dot(out) / length_squared * out).squaredNorm();
    const float tolerance = static_cast<float>(planeTolerance(centre.squaredNorm()));
    if (!rootAtMost(off_line_squared, tolerance)) return false;
    // Within max(18 % of the chord, bend_noise).
    const float bend_squared = 0.0324f * length_squared;
    const bool straight =
        belowBySquares(
            off_line_squared, bend_squared,
            [&] { return std::sqrt(off_line_squared) <= 0.18f * std::sqrt(length_squared); }) ||
        rootAtMost(off_line_squared, bend_noise);
    if (!straight) return false;
    const float near_squared = offset.squaredNorm();
    const float far_squared = (a - centre).squaredNorm();
    const auto halves = [&] {
      const float near_half = std::sqrt(near_squared), far_half = std::sqrt(far_squared);
      return near_half <= 2.0f * far_half && far_half <= 2.0f * near_half;
    };
    return compareBySquares(near_squared, 4.0f * far_squared) < 0 &&
                   compareBySquares(far_squared, 4.0f * near_squared) < 0
               ? true
               : halves();
  }
};

// When a chord votes which way (|cos| of the angle to up, |cos| of the normal to the ray).
struct ChordVoteThresholds {
  float tread_max_vertical = 0.42f;
  float riser_min_vertical = 0.87f;
  float riser_min_facing = 0.5f;
  // Above 0: a horizontal chord votes tread only where the surface's normal (the chord crossed
  // with the one across) lies at least this close to up (|cos|): a wall holds horizontal lines
  // too, and a side wall seen along its length shows them down an image column.
  float tread_min_normal_up = 0.0f;
};

// +1 where the depth at pixel shows a horizontal surface, -1 a vertical one facing the camera,
// 0 where it does not tell (no depth, an edge, an oblique or sideways surface). The chords span
// k pixels either side, their ends the mean of 2 half_width + 1 pixels in a row; `centre` is the
// pixel's point (DepthSampler::point). For a vertical one, `riser_normal` (when given) becomes
// its unit horizontal normal.
template <typename DepthT>
float chordVerdict(const DepthSampler<DepthT>& sampler, const ChordVoteThresholds& thresholds,
                   const Eigen::Vector3f& up_camera, int col, int row, int k,
                   const Eigen::Vector3f& centre, int half_width = 1, float bend_noise = 0.0f,
                   Eigen::Vector3f* riser_normal = nullptr) {
  Eigen::Vector3f down_chord;
  if (!sampler.chord(col, row, 0, k, centre, down_chord, half_width, bend_noise)) return 0.0f;
  // The chord's |cos| to up, |down_chord . up| / |down_chord|, compared by squares.
  const float up_part = std::abs(down_chord.dot(up_camera));
  const float down_squared = down_chord.squaredNorm();
  const auto verticalBelow = [&](float limit, auto exact) {
    return limit >= 0.0f ? belowBySquares(up_part * up_part, limit * limit * down_squared, exact)
                         : exact();
  };
  const float tread_limit = thresholds.tread_max_vertical;
  const float riser_limit = thresholds.riser_min_vertical;
  const bool horizontal =
      verticalBelow(tread_limit, [&] { return up_part / std::sqrt(down_squared) <= tread_limit; });
  if (horizontal && !(thresholds.tread_min_normal_up > 0.0f)) return 1.0f;
  if (!horizontal &&
      verticalBelow(riser_limit, [&] { return up_part / std::sqrt(down_squared) < riser_limit; })) {
    return 0.0f;
  }
  Eigen::Vector3f across_chord;
  if (!sampler.chord(col, row, k, 0, centre, across_chord, 1, bend_noise)) return 0.0f;
  const Eigen::Vector3f normal = down_chord.cross(across_chord);
  if (horizontal) {
    const float normal_norm = normal.norm();
    return normal_norm > 1e-12f &&
                   std::abs(normal.dot(up_camera)) >= thresholds.tread_min_normal_up * normal_norm
               ? 1.0f
               : 0.0f;
  }
  // A riser faces the camera; a vertical surface seen edge-on is a side wall or a stringer.
  const float norm = normal.norm() * centre.norm();
  if (!(norm > 1e-12f) || std::abs(normal.dot(centre)) < thresholds.riser_min_facing * norm) {
    return 0.0f;
  }
  if (riser_normal) {
    const Eigen::Vector3f level = normal - normal.dot(up_camera) * up_camera;
    *riser_normal = level / std::max(level.norm(), 1e-12f);
  }
  return -1.0f;
}

// Pools per-cell votes (CV_32FC1: +1 horizontal, -1 vertical, 0 none) and their "voted" flags
// (1/0) over `window` cells, in place, and gives each cell its class in `verdict` (CV_8UC1):
// kTread (kRiser) where at least min_decided of the window voted and min_vote of those votes
// (net) are horizontal (vertical), else kBackground.
inline void poolChordVotes(cv::Mat& votes, cv::Mat& decided, cv::Size window, float min_decided,
                           float min_vote, cv::Mat& verdict) {
  window = cv::Size(std::max(window.width, 1), std::max(window.height, 1));
  cv::boxFilter(votes, votes, -1, window, cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
  cv::boxFilter(decided, decided, -1, window, cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
  const float min_count = min_decided * static_cast<float>(window.area());
  verdict.create(votes.size(), CV_8UC1);
  for (int row = 0; row < votes.rows; ++row) {
    const float* vote_row = votes.ptr<float>(row);
    const float* count_row = decided.ptr<float>(row);
    std::uint8_t* out = verdict.ptr<std::uint8_t>(row);
    for (int col = 0; col < votes.cols; ++col) {
      const float count = count_row[col];
      const float needed = min_vote * count;
      out[col] = count < min_count || count <= 0.0f ? kBackground
                 : vote_row[col] >= needed          ? kTread
                 : -vote_row[col] >= needed         ? kRiser
                                                    : kBackground;
    }
  }
}

}  // namespace stairnet
