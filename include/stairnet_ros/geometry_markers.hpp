#pragma once

#include <std_msgs/Header.h>
#include <visualization_msgs/MarkerArray.h>

#include "stairnet/geometry/stair_estimate.hpp"

namespace stairnet_ros {

// Markers of a 3D stair (namespace "stair_geometry", frame of `header`): ids id_base + 0 tread
// polygons, + 1 nosing lines, + 2 stair frame axes; DELETE actions when the estimate holds no
// stair. The tracked stair's are greener and thicker.
void appendGeometryMarkers(const stairnet::StairEstimate& estimate, const std_msgs::Header& header,
                           int id_base, bool tracked, visualization_msgs::MarkerArray& markers);

}  // namespace stairnet_ros
