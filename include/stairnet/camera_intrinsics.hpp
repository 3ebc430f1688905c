#pragma once

#include <opencv2/core.hpp>

namespace stairnet {

// Pinhole intrinsics of a (depth or colour) camera, as in sensor_msgs/CameraInfo's K. Pixel
// (u, v) is the integer index of a pixel; the ray through it is K^-1 [u v 1]^T (the ROS
// convention used by depth_image_proc).
struct PinholeIntrinsics {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  int width = 0;
  int height = 0;

  // True when the focal lengths are positive and finite and the size is positive.
  bool valid() const;
  cv::Size size() const { return {width, height}; }
  // The same camera at another resolution (aspect ratio may differ only by rounding).
  PinholeIntrinsics scaledTo(cv::Size new_size) const;
};

}  // namespace stairnet
