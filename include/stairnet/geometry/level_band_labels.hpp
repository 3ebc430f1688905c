#pragma once

// Thin treads the depth surface classifier cannot label: looking down a flight from its
// landing, each tread below shows only as a band a few pixels high between the nosing above it
// and its own, too thin for the classifier's chords (4-6 rows either side). Its risers face
// away, so nearly every depth pixel past the landing's edge is a tread's, and a level surface
// puts its points at one height: a peak in the height histogram of the pixels the classifier
// left unlabelled, where a wall or an oblique surface spreads its points over many heights.

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "stairnet/camera_intrinsics.hpp"

namespace stairnet {

struct LevelBandParams {
  int stride = 2;               // pixels tested on every stride-th row and column
  double bin = 0.01;            // metres of height per histogram bin
  double background = 0.10;     // a level's background: the median bin within this (metres)
  double min_prominence = 4.0;  // a level's bin holds this many times its background
  int min_pixels = 400;         // pixels (at stride 1) a level needs, as a surface does
  // A pixel is on a level when its height lies within half a bin plus this many metres per
  // square metre of range (about 1.5 sigma of the D435's depth noise, 0.002 z^2).
  double noise_per_m2 = 0.003;
  double max_range = 4.0;  // metres; farther the noise spreads a level over several bins
};

class LevelBandLabeler {
 public:
  explicit LevelBandLabeler(LevelBandParams params = {}) : params_(params) {}

  // Labels kTread the kBackground pixels of `labels` (CV_8UC1, the depth's size, SurfaceClass
  // values) with depth whose height along `up_camera` (unit, camera frame) lies on a level:
  // a histogram peak of those pixels' heights. Returns the number of levels found.
  int label(const cv::Mat& depth_mm, const PinholeIntrinsics& intrinsics,
            const Eigen::Vector3d& up_camera, cv::Mat& labels);

  // The levels' heights (metres along up, relative to the camera) of the last call.
  const std::vector<double>& levels() const { return levels_; }

 private:
  LevelBandParams params_;
  std::vector<float> heights_;
  std::vector<float> tolerances_;
  std::vector<int> pixels_;  // row * cols + col of each height
  std::vector<int> histogram_;
  std::vector<int> scratch_;
  std::vector<double> levels_;
};

}  // namespace stairnet
