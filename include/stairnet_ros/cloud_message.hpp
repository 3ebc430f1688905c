#pragma once

#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>

#include "stairnet/surface_cloud.hpp"

namespace stairnet_ros {

// A surface cloud as PointCloud2 with fields x, y, z (float32) and, with_color, rgb (float32
// packed as PCL does). The layout equals pcl_conversions' for pcl::PointXYZRGB / PointXYZ
// (16-byte aligned points), but the points are copied once instead of twice.
void toPointCloud2(const stairnet::SurfaceCloud& cloud, bool with_color,
                   const std_msgs::Header& header, sensor_msgs::PointCloud2& message);

}  // namespace stairnet_ros
