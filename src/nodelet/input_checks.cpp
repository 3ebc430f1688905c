#include "stairnet_ros/input_checks.hpp"

#include <algorithm>
#include <cmath>

#include <sensor_msgs/image_encodings.h>

namespace stairnet_ros {
namespace {

std::string sizeText(cv::Size size) {
  return std::to_string(size.width) + "x" + std::to_string(size.height);
}

cv::Size sizeOf(const sensor_msgs::Image& image) {
  return {static_cast<int>(image.width), static_cast<int>(image.height)};
}

// The data must hold height rows of step bytes, and a row must hold width pixels.
std::optional<std::string> checkLayout(const sensor_msgs::Image& image, const std::string& topic,
                                       int bytes_per_pixel) {
  if (image.width == 0 || image.height == 0) {
    return topic + ": image is empty (" + sizeText(sizeOf(image)) + ")";
  }
  if (image.step < image.width * static_cast<std::uint32_t>(bytes_per_pixel)) {
    return topic + ": step " + std::to_string(image.step) + " is shorter than width " +
           std::to_string(image.width) + " x " + std::to_string(bytes_per_pixel) + " bytes";
  }
  if (image.data.size() < static_cast<std::size_t>(image.step) * image.height) {
    return topic + ": data has " + std::to_string(image.data.size()) + " bytes, step x height is " +
           std::to_string(static_cast<std::size_t>(image.step) * image.height);
  }
  return std::nullopt;
}

}  // namespace

std::optional<stairnet::ColorOrder> colorOrderOf(const std::string& encoding) {
  namespace enc = sensor_msgs::image_encodings;
  if (encoding == enc::RGB8) return stairnet::ColorOrder::kRGB;
  if (encoding == enc::BGR8) return stairnet::ColorOrder::kBGR;
  if (encoding == enc::MONO8) return stairnet::ColorOrder::kGray;
  return std::nullopt;
}

std::optional<std::string> checkColorImage(const sensor_msgs::Image& image,
                                           const std::string& topic) {
  const auto order = colorOrderOf(image.encoding);
  if (!order) {
    return topic + ": encoding '" + image.encoding + "' is not supported (rgb8, bgr8 or mono8)";
  }
  return checkLayout(image, topic, *order == stairnet::ColorOrder::kGray ? 1 : 3);
}

bool isDepthEncoding(const std::string& encoding) {
  namespace enc = sensor_msgs::image_encodings;
  return encoding == enc::TYPE_16UC1 || encoding == enc::TYPE_32FC1;
}

std::optional<std::string> checkDepthImage(const sensor_msgs::Image& image,
                                           const std::string& topic) {
  if (!isDepthEncoding(image.encoding)) {
    return topic + ": encoding '" + image.encoding +
           "' is not a depth encoding (16UC1 millimetres or 32FC1 metres)";
  }
  return checkLayout(image, topic,
                     image.encoding == sensor_msgs::image_encodings::TYPE_16UC1 ? 2 : 4);
}

bool sameAspectRatio(cv::Size a, cv::Size b) {
  if (a.width <= 0 || a.height <= 0 || b.width <= 0 || b.height <= 0) {
    return false;
  }
  const double scaled_height = static_cast<double>(a.height) * b.width / a.width;
  return std::abs(scaled_height - b.height) <= 1.0;
}

std::optional<std::string> checkAlignment(const sensor_msgs::Image& color,
                                          const std::string& color_topic,
                                          const sensor_msgs::Image& depth,
                                          const std::string& depth_topic) {
  if (color.header.frame_id != depth.header.frame_id) {
    return depth_topic + ": frame_id '" + depth.header.frame_id + "' differs from " + color_topic +
           "'s '" + color.header.frame_id +
           "': depth must be aligned to the colour camera (realsense2_camera: align_depth:=true)";
  }
  if (!sameAspectRatio(sizeOf(color), sizeOf(depth))) {
    return depth_topic + ": size " + sizeText(sizeOf(depth)) + " has another aspect ratio than " +
           color_topic + "'s " + sizeText(sizeOf(color)) + ", so it cannot be aligned to it";
  }
  return std::nullopt;
}

std::optional<std::string> intrinsicsFor(const sensor_msgs::CameraInfo& info,
                                         const std::string& info_topic,
                                         const sensor_msgs::Image& image,
                                         const std::string& image_topic,
                                         stairnet::PinholeIntrinsics& intrinsics) {
  const bool all_zero =
      std::all_of(info.K.begin(), info.K.end(), [](double value) { return value == 0.0; });
  if (all_zero) {
    return info_topic + ": K is all zero (camera not calibrated?)";
  }
  const double fx = info.K[0];
  const double fy = info.K[4];
  const double cx = info.K[2];
  const double cy = info.K[5];
  if (!(std::isfinite(fx) && std::isfinite(fy) && fx > 0.0 && fy > 0.0 && std::isfinite(cx) &&
        std::isfinite(cy))) {
    return info_topic + ": K has fx " + std::to_string(fx) + ", fy " + std::to_string(fy) +
           ", cx " + std::to_string(cx) + ", cy " + std::to_string(cy) +
           " (focal lengths must be positive and finite)";
  }
  const cv::Size image_size = sizeOf(image);
  cv::Size info_size(static_cast<int>(info.width), static_cast<int>(info.height));
  if (info_size.width == 0 && info_size.height == 0) {
    info_size = image_size;
  }
  if (info.header.frame_id != image.header.frame_id) {
    return info_topic + ": frame_id '" + info.header.frame_id + "' differs from " + image_topic +
           "'s '" + image.header.frame_id + "'";
  }
  stairnet::PinholeIntrinsics raw;
  raw.fx = fx;
  raw.fy = fy;
  raw.cx = cx;
  raw.cy = cy;
  raw.width = info_size.width;
  raw.height = info_size.height;
  if (info_size == image_size) {
    intrinsics = raw;
    return std::nullopt;
  }
  if (!sameAspectRatio(info_size, image_size)) {
    return info_topic + ": calibrated size " + sizeText(info_size) +
           " has another aspect ratio than " + image_topic + "'s " + sizeText(image_size);
  }
  intrinsics = raw.scaledTo(image_size);
  return std::nullopt;
}

}  // namespace stairnet_ros
