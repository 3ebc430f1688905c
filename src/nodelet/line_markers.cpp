#include "stairnet_ros/line_markers.hpp"

#include <algorithm>
#include <cmath>

#include "stairnet_ros/message_conversions.hpp"

namespace stairnet_ros {
namespace {

std_msgs::ColorRGBA colorOf(stairnet::LineType type) {
  std_msgs::ColorRGBA color;
  color.a = 1.0f;
  if (type == stairnet::LineType::kConvex) {
    color.b = 1.0f;
  } else {
    color.r = 1.0f;
  }
  return color;
}

}  // namespace

void buildLineMarkers(const std::vector<stairnet::StairLine>& lines,
                      const stairnet::DepthLookup& depth, const std_msgs::Header& header,
                      const LineMarkerParams& params, visualization_msgs::MarkerArray& markers) {
  markers.markers.clear();
  visualization_msgs::Marker clear_all;
  clear_all.header = header;
  clear_all.action = visualization_msgs::Marker::DELETEALL;
  markers.markers.push_back(clear_all);

  const int samples = std::max(params.samples_per_line, 2);
  int ids[stairnet::kLineTypeCount] = {0, 0};
  for (const stairnet::StairLine& line : lines) {
    visualization_msgs::Marker marker;
    marker.header = header;
    marker.ns = stairnet::lineTypeName(line.type);
    marker.type = visualization_msgs::Marker::LINE_LIST;
    marker.action = visualization_msgs::Marker::ADD;
    marker.pose.orientation.w = 1.0;
    marker.scale.x = params.line_width;
    marker.color = colorOf(line.type);

    bool have_previous = false;
    cv::Point3f previous;
    for (int i = 0; i < samples; ++i) {
      const float t = static_cast<float>(i) / (samples - 1);
      const cv::Point2f pixel = line.start + t * (line.end - line.start);
      const float z = depth.medianAround(pixel, params.depth_window_radius);
      if (std::isnan(z)) {
        have_previous = false;
        continue;
      }
      const cv::Point3f point = depth.backProject(pixel, z);
      if (have_previous && std::abs(point.z - previous.z) <= params.max_depth_jump) {
        marker.points.push_back(toPoint(previous));
        marker.points.push_back(toPoint(point));
      }
      previous = point;
      have_previous = true;
    }
    if (marker.points.empty()) {
      continue;
    }
    marker.id = ids[static_cast<int>(line.type)]++;
    markers.markers.push_back(std::move(marker));
  }
}

}  // namespace stairnet_ros
