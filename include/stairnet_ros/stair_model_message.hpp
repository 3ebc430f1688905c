#pragma once

#include <std_msgs/Header.h>

#include <vector>

#include "stairnet/geometry/footholds.hpp"
#include "stairnet/geometry/stair_estimate.hpp"
#include "stairnet/stair_perception.hpp"
#include "stairnet_ros/StairModel.h"

namespace stairnet_ros {

struct StairModelTimings {
  double inference_ms = 0.0;
  // Everything else the node did for this frame: preprocessing, decoding, linking, mask,
  // clouds, the 3D stair model and building the messages.
  double postprocess_ms = 0.0;
  // Input stamp to publication, in ROS time.
  double latency_ms = 0.0;
  // Process CPU time of the frame outside the forward pass.
  double overhead_cpu_ms = 0.0;
};

// The per-frame ~stair_model of a frame, from scratch: `header` (the frame of the stair and of
// the lines' 3D endpoints, FramePose::target_from_camera's target), the lines with image and
// 3D endpoints (NaN where no valid depth is near an end), detected / confidence, the point
// counts of the published clouds, timings and, when the 3D stair model ran, its geometry and
// footholds. Without it the geometry is "not estimated": NaN, 0, empty.
void fillStairModel(const stairnet::FrameResult& result, const std_msgs::Header& header,
                    const StairModelTimings& timings, StairModel& model);

// The ~tracked_stair_model of a frame whose tracker ran (result.tracking kTracked), from
// scratch, in the fixed frame of `header`: the tracked stair and its footholds, or NaN geometry
// and an identity pose while nothing is tracked. A track merges detections of either source:
// its source is SOURCE_NONE.
void fillTrackedStairModel(const stairnet::FrameResult& result, const std_msgs::Header& header,
                           const StairModelTimings& timings, StairModel& model);

// StairEstimate -> StairModel geometry fields (step_count, means, pose, steps, direction, ...).
void fillGeometryFields(const stairnet::StairEstimate& estimate, StairModel& model);

// The footholds of the estimate that filled model.steps (computeFootholds, same step order)
// into the steps' tread_polygon / foothold* fields; steps without one get an empty polygon and
// FOOTHOLD_NO_TREAD.
void fillFootholdFields(const std::vector<stairnet::Foothold>& footholds, StairModel& model);

}  // namespace stairnet_ros
