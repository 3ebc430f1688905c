#pragma once

#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>
#include <boost/make_shared.hpp>
#include <boost/shared_ptr.hpp>

#include "stairnet/surface_cloud.hpp"

namespace stairnet_ros {

// A surface cloud as PointCloud2 with fields x, y, z (float32) and, with_color, rgb (float32
// packed as PCL does). The layout equals pcl_conversions' for pcl::PointXYZRGB / PointXYZ
// (16-byte aligned points), but the points are copied once instead of twice.
void toPointCloud2(const stairnet::SurfaceCloud& cloud, bool with_color,
                   const std_msgs::Header& header, sensor_msgs::PointCloud2& message);

// The message in `slot` again when nobody else holds it any more (subscribers and roscpp's
// send queues keep their own references while they use it), else a fresh one, kept in `slot`
// for the next call. Clouds are megabytes: a fresh buffer every frame costs its page faults and
// zeroing again, which is more than filling it.
template <typename Message>
boost::shared_ptr<Message> reusableMessage(boost::shared_ptr<Message>& slot) {
  if (!slot || slot.use_count() != 1) slot = boost::make_shared<Message>();
  return slot;
}

}  // namespace stairnet_ros
