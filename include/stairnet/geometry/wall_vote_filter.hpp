#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/StdVector>
#include <opencv2/core.hpp>

namespace stairnet {

struct WallVoteFilterParams {
  // A riser is at most a step high: a vertical surface that runs on over more than this height
  // (metres) is a wall, a door or a cabinet's front.
  float max_riser_height = 0.35f;
  // Two riser cells up to two cells apart lie on one surface when their horizontal normals
  // agree within about 30 degrees (|cos|) and their points lie at most 1.5 times the cells'
  // spacing apart (at the surface's slant to the ray) plus this many metres per square metre of
  // range (about three sigma of the depth noise): risers stacked above the camera touch in the
  // image, a run apart in depth.
  float min_normal_agreement = 0.87f;
  float noise_per_m2 = 0.006f;
};

// Among the depth classifier's per-cell chord votes, clears the riser votes (-1 -> 0, still
// decided) of vertical surfaces taller than a step: cells are joined into surfaces (union-find
// over near neighbours, bridging one-cell holes of speckled depth), and a surface whose points
// span more than max_riser_height in height votes for nothing. The network never calls a wall
// riser; from the depth alone a wall facing the camera is as vertical as any riser and would
// set the flight's climbing axis. Buffers are kept between frames.
class WallVoteFilter {
 public:
  explicit WallVoteFilter(WallVoteFilterParams params = {}) : params_(params) {}
  void setParams(const WallVoteFilterParams& params) { params_ = params; }

  // votes: CV_32FC1 per cell (+1 horizontal, -1 vertical, 0 none); points: CV_32FC3 per cell,
  // the camera-frame point of its centre (read for riser cells only); normals: CV_32FC3 per riser
  // cell, its unit horizontal normal; cell_pixels: the cells' spacing in pixels; fy: the focal
  // length in pixels; up_camera: unit up in the camera frame. Returns the cleared votes.
  int apply(cv::Mat& votes, const cv::Mat& points, const cv::Mat& normals, int cell_pixels,
            double fy, const Eigen::Vector3f& up_camera);

 private:
  // One riser cell, its data gathered from the grids (the filter visits only these).
  struct RiserCell {
    int row, col;
    Eigen::Vector3f point, normal;
  };

  void gatherRisers(const cv::Mat& votes, const cv::Mat& points, const cv::Mat& normals);
  int find(int riser);

  WallVoteFilterParams params_;
  // Riser cells in scan order; per grid cell its riser's index, -1 for the other cells and for
  // a padding (two cells left, right and below) that spares the neighbours' bounds checks.
  std::vector<RiserCell> risers_;
  std::vector<int> riser_of_cell_;
  // Union-find over the risers' indices (scan order: the smaller index is the earlier cell).
  std::vector<int> parent_;
  std::vector<float> low_, high_;
  std::vector<Eigen::Vector3f> normal_sum_;
};

}  // namespace stairnet
