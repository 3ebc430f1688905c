#pragma once

#include <string>

#include <ros/publisher.h>
#include <visualization_msgs/MarkerArray.h>

#include "stairnet_ros/StairModel.h"

namespace stairnet_ros {

// "step 2: rise 172 mm, run 281 mm" ("-" where a value is not measured); the number is
// StairStep.index (0: the first step in walking order).
std::string stepLabelText(const StairStep& step);

// The ~step_labels markers of one frame, all with the input stamp. First a DELETEALL (so the
// labels of steps no longer seen vanish, also when the stair is lost), then one
// TEXT_VIEW_FACING marker per step with a finite nosing, centred on the nosing: the per-frame
// stair's in namespace "step_labels" (frame of `model`, orange like its nosings, just below the
// nosing, over the step's riser), and where `tracked` is given the tracked stair's in
// "tracked_step_labels" (its frame, green, just above the nosing, over the tread's front), so
// the two labels of a step do not overlap. Ids are the step indices.
void buildStepLabelMarkers(const StairModel& model, const StairModel* tracked,
                           visualization_msgs::MarkerArray& markers);

// Builds and publishes them on `publisher` (~step_labels) while it has subscribers.
void publishStepLabels(const ros::Publisher& publisher, const StairModel& model,
                       const StairModel* tracked);

}  // namespace stairnet_ros
