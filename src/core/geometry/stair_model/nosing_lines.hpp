#pragma once

// The stair lines' part in the stair model: the convex lines cut surfaces in the segmentation
// (pass 2) and refine the nosings of the steps they lie on (pass 6).

#include <vector>

#include <Eigen/Core>

#include "stairnet/geometry/stair_model.hpp"
#include "types.hpp"

namespace stairnet {
namespace stair_passes {

// A line's point (continuous coordinates of the line image) as depth pixel indices (pixel
// centres at integers).
Eigen::Vector2d depthPixelOf(const StairObservation& observation, const cv::Point2f& point);

// The observation's convex lines in depth-image pixels into `out` (cleared first); none unless
// params.use_split_lines.
void convexSplitLines(const StairModelParams& params, const StairObservation& observation,
                      std::vector<ImageLine>& out);

// Convex stair lines lie on their tread's front edge: their rays meet each step's tread plane,
// and the nearest step whose nosing they match (params.line_match_distance) takes the line's
// position into its nosing. Nothing unless params.use_lines.
void refineNosingsWithLines(const StairModelParams& params, const StairObservation& observation,
                            const FrameGeometry& frame, const Axes& axes,
                            const MeasuredSurfaces& surfaces, std::vector<StepBuild>& steps);

}  // namespace stair_passes
}  // namespace stairnet
