#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "stairnet/stair_line.hpp"
#include "stairnet/synth/camera_view.hpp"
#include "stairnet/synth/stair_geometry.hpp"

namespace stairnet {
namespace synth {

// A visible piece of a stair edge in the camera image. Coordinates are continuous pixel
// coordinates (pixel i spans [i, i+1), as in the label files and Letterbox), left end first.
struct GroundTruthLine {
  LabeledLine line;
  int step = 0;  // 1-based step whose nosing (convex) or riser foot (concave) this is
  double length() const;
};

struct LineVisibilitySettings {
  double min_length_px = 10.0;  // shorter visible pieces are dropped
  double sample_step_px = 0.5;  // spacing of the visibility samples along the projected edge
  // A sample is hidden when the z-buffer at it is nearer than the edge by more than
  // abs + rel * z (an occluder), or when none of its 3x3 neighbours shows the edge's own step
  // (its riser or tread): an edge grazing past a silhouette is not visible.
  double depth_tolerance_abs = 0.01;
  double depth_tolerance_rel = 0.02;
};

// The visible parts of every step's convex and concave edge: each edge is clipped at the near
// plane and to the image, sampled along its projection and tested against the z-buffer and the
// step mask (labelPixels); every
// visible run at least min_length_px long becomes one line (an occluder splits an edge into
// several). Order: by step, convex before concave, then along the edge.
void extractVisibleLines(const StairGeometry& geometry, const CameraView& view,
                         const cv::Mat& depth, const cv::Mat& step_mask,
                         const LineVisibilitySettings& settings,
                         std::vector<GroundTruthLine>& lines);

// The lines as a perfect network's line head would report them (confidence 1): the geometry's
// input in evaluations and tests with ground-truth lines.
std::vector<StairLine> asStairLines(const std::vector<GroundTruthLine>& lines);

}  // namespace synth
}  // namespace stairnet
