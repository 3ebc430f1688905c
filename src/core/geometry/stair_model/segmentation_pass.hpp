#pragma once

// Pass 2 of the stair model: the classes' points into fragments (connected, planar pieces).

#include <vector>

#include "stairnet/geometry/stair_model.hpp"
#include "types.hpp"

namespace stairnet {
namespace stair_passes {

// The segmentation's settings for one class: tilt limit tilt_deg, and normals held to up when
// constrain_normals.
SegmentationParams segmentationParams(const StairModelParams& params, const FrameGeometry& frame,
                                      SurfaceClass surface, double tilt_deg,
                                      bool constrain_normals);

// Segments the treads and the risers of `treads` / `risers` (their points loaded) into
// tread_fragments / riser_fragments, cutting along split_lines (depth-image pixels). Without
// gravity (gravity_aligned false) up is first estimated from the treads' normals: frame.up is
// updated.
void segmentSurfaces(const StairModelParams& params, bool gravity_aligned,
                     const std::vector<ImageLine>& split_lines, FrameGeometry& frame,
                     SurfaceLayer& treads, SurfaceLayer& risers,
                     std::vector<SurfaceFragment>& tread_fragments,
                     std::vector<SurfaceFragment>& riser_fragments);

}  // namespace stair_passes
}  // namespace stairnet
