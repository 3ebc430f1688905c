#pragma once

#include <geometry_msgs/Point.h>
#include <std_msgs/ColorRGBA.h>
#include <Eigen/Core>
#include <opencv2/core/types.hpp>

namespace stairnet_ros {

// The one point conversion of the ROS layer; NaN stays NaN ("not measured").
inline geometry_msgs::Point toPoint(const Eigen::Vector3d& p) {
  geometry_msgs::Point point;
  point.x = p.x();
  point.y = p.y();
  point.z = p.z();
  return point;
}
inline geometry_msgs::Point toPoint(const cv::Point3f& p) {
  return toPoint(Eigen::Vector3d(p.x, p.y, p.z));
}
// An image point (pixels) with z = 0.
inline geometry_msgs::Point toPoint(const cv::Point2f& p) {
  return toPoint(Eigen::Vector3d(p.x, p.y, 0.0));
}

inline std_msgs::ColorRGBA color(float r, float g, float b, float a) {
  std_msgs::ColorRGBA c;
  c.r = r;
  c.g = g;
  c.b = b;
  c.a = a;
  return c;
}

}  // namespace stairnet_ros
