#pragma once

#include <optional>
#include <string>

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include "stairnet/camera_intrinsics.hpp"
#include "stairnet/letterbox.hpp"

namespace stairnet_ros {

// Checks of incoming messages. Each returns the problem as a sentence naming the topic, the
// field and the reason (for ROS_ERROR and diagnostics), or nothing when the input is usable.

// rgb8, bgr8 and mono8 are what the network's preprocessing reads without a conversion.
std::optional<stairnet::ColorOrder> colorOrderOf(const std::string& encoding);
std::optional<std::string> checkColorImage(const sensor_msgs::Image& image,
                                           const std::string& topic);

// 16UC1 (millimetres, 0 = invalid) and 32FC1 (metres, NaN = invalid), as depth_image_proc.
bool isDepthEncoding(const std::string& encoding);
std::optional<std::string> checkDepthImage(const sensor_msgs::Image& image,
                                           const std::string& topic);

// The depth image must be registered to the colour image: same frame and the same field of
// view. Another resolution at the same aspect ratio is fine (the class mask is resampled).
std::optional<std::string> checkAlignment(const sensor_msgs::Image& color,
                                          const std::string& color_topic,
                                          const sensor_msgs::Image& depth,
                                          const std::string& depth_topic);

// True when b is a uniform rescaling of a (the heights agree to a pixel).
bool sameAspectRatio(cv::Size a, cv::Size b);

// Intrinsics of `image` from `info` (K). A CameraInfo for another resolution at the same aspect
// ratio is rescaled to the image (e.g. a decimated depth stream); a zero size in the CameraInfo
// means "the image's size". Rejects an all-zero or non-positive K and a different aspect ratio.
std::optional<std::string> intrinsicsFor(const sensor_msgs::CameraInfo& info,
                                         const std::string& info_topic,
                                         const sensor_msgs::Image& image,
                                         const std::string& image_topic,
                                         stairnet::PinholeIntrinsics& intrinsics);

}  // namespace stairnet_ros
