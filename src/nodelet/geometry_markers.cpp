#include "stairnet_ros/geometry_markers.hpp"

#include <cmath>

#include "stairnet_ros/message_conversions.hpp"

namespace stairnet_ros {

void appendGeometryMarkers(const stairnet::StairEstimate& e, const std_msgs::Header& header,
                           int id_base, bool tracked, visualization_msgs::MarkerArray& markers) {
  using visualization_msgs::Marker;
  Marker treads, nosings, axes;
  for (Marker* m : {&treads, &nosings, &axes}) {
    m->header = header;
    m->ns = "stair_geometry";
    m->pose.orientation.w = 1.0;
    m->action = e.detected ? Marker::ADD : Marker::DELETE;
  }
  treads.id = id_base;
  nosings.id = id_base + 1;
  axes.id = id_base + 2;
  treads.type = Marker::TRIANGLE_LIST;
  treads.scale.x = treads.scale.y = treads.scale.z = 1.0;
  treads.color = tracked ? color(0.2f, 0.8f, 0.3f, 0.35f) : color(0.9f, 0.8f, 0.2f, 0.35f);
  nosings.type = Marker::LINE_LIST;
  nosings.scale.x = tracked ? 0.03 : 0.02;
  nosings.color = tracked ? color(0.1f, 0.9f, 0.2f, 1.0f) : color(1.0f, 0.6f, 0.0f, 1.0f);
  axes.type = Marker::LINE_LIST;
  axes.scale.x = 0.015;
  if (e.detected) {
    const Eigen::Vector3d climb = e.climbDirection();
    for (const stairnet::StairStepEstimate& s : e.steps) {
      nosings.points.push_back(toPoint(s.nosing_start));
      nosings.points.push_back(toPoint(s.nosing_end));
      // The tread from its nosing back by its run (or as far as it was seen).
      double depth = std::isfinite(s.run) ? s.run : s.visible_depth;
      if (!std::isfinite(depth) || depth <= 0.0)
        depth = std::isfinite(e.mean_run) ? e.mean_run : 0.25;
      const Eigen::Vector3d a = s.nosing_start, b = s.nosing_end;
      const Eigen::Vector3d c = b + depth * climb, d = a + depth * climb;
      for (const Eigen::Vector3d& p : {a, b, c, a, c, d}) treads.points.push_back(toPoint(p));
    }
    const Eigen::Vector3d origin = e.stair_pose.translation();
    const std_msgs::ColorRGBA axis_colors[3] = {color(1, 0, 0, 1), color(0, 1, 0, 1),
                                                color(0, 0, 1, 1)};
    for (int i = 0; i < 3; ++i) {
      axes.points.push_back(toPoint(origin));
      axes.points.push_back(toPoint(origin + 0.3 * e.stair_pose.linear().col(i)));
      axes.colors.push_back(axis_colors[i]);
      axes.colors.push_back(axis_colors[i]);
    }
    // An empty list marker is invalid in rviz: keep it away when nothing went in.
    if (treads.points.empty()) treads.action = Marker::DELETE;
    if (nosings.points.empty()) nosings.action = Marker::DELETE;
  }
  markers.markers.push_back(treads);
  markers.markers.push_back(nosings);
  markers.markers.push_back(axes);
}

}  // namespace stairnet_ros
