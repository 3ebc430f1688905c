#include "stairnet_ros/step_label_markers.hpp"

#include <cmath>

#include <Eigen/Geometry>
#include <boost/make_shared.hpp>

#include "stairnet/debug_overlay.hpp"
#include "stairnet_ros/message_conversions.hpp"

namespace stairnet_ros {
namespace {

using visualization_msgs::Marker;

// Text height (m): a third of a step's rise, so the labels of neighbouring steps stay apart.
constexpr double kTextHeight = 0.06;
// Between a label's edge and the nosing (m).
constexpr double kGap = 0.01;

Eigen::Vector3d toEigen(const geometry_msgs::Point& p) { return Eigen::Vector3d(p.x, p.y, p.z); }

// The stair frame's axis `axis` (x: climbing direction, z: up) in the model's frame.
Eigen::Vector3d stairAxis(const StairModel& model, const Eigen::Vector3d& axis) {
  const geometry_msgs::Quaternion& q = model.stair_pose.orientation;
  const Eigen::Quaterniond rotation(q.w, q.x, q.y, q.z);
  if (!std::isfinite(rotation.norm()) || rotation.norm() < 1e-6) return axis;
  return rotation.normalized() * axis;
}

// Labels centred on each nosing: `above` just over it (over the tread's front), otherwise just
// under it and a little in front (over the riser below it, not hidden by it).
void appendLabels(const StairModel& model, const std::string& ns, bool above,
                  const std_msgs::ColorRGBA& text_color, visualization_msgs::MarkerArray& markers) {
  const Eigen::Vector3d up = stairAxis(model, Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d climb = stairAxis(model, Eigen::Vector3d::UnitX());
  const double lift = 0.5 * kTextHeight + kGap;
  const Eigen::Vector3d offset =
      above ? Eigen::Vector3d(lift * up) : Eigen::Vector3d(-lift * up - kGap * climb);
  for (const StairStep& step : model.steps) {
    const Eigen::Vector3d start = toEigen(step.nosing_start), end = toEigen(step.nosing_end);
    if (!start.allFinite() || !end.allFinite()) continue;
    Marker label;
    label.header = model.header;
    label.ns = ns;
    label.id = static_cast<int>(step.index);
    label.type = Marker::TEXT_VIEW_FACING;
    label.action = Marker::ADD;
    label.text = stepLabelText(step);
    label.scale.z = kTextHeight;
    label.color = text_color;
    label.pose.orientation.w = 1.0;
    label.pose.position = toPoint(0.5 * (start + end) + offset);
    markers.markers.push_back(label);
  }
}

}  // namespace

std::string stepLabelText(const StairStep& step) {
  return "step " + std::to_string(step.index) + ": rise " +
         stairnet::DebugOverlay::millimetresText(step.rise) + ", run " +
         stairnet::DebugOverlay::millimetresText(step.run);
}

void buildStepLabelMarkers(const StairModel& model, const StairModel* tracked,
                           visualization_msgs::MarkerArray& markers) {
  Marker clear;
  clear.header = model.header;
  clear.action = Marker::DELETEALL;
  clear.pose.orientation.w = 1.0;
  markers.markers.push_back(clear);
  appendLabels(model, "step_labels", false, color(1.0f, 0.85f, 0.4f, 1.0f), markers);
  if (tracked)
    appendLabels(*tracked, "tracked_step_labels", true, color(0.75f, 1.0f, 0.75f, 1.0f), markers);
}

void publishStepLabels(const ros::Publisher& publisher, const StairModel& model,
                       const StairModel* tracked) {
  if (publisher.getNumSubscribers() == 0) return;
  // A fresh message: intra-process subscribers keep the published pointer.
  auto labels = boost::make_shared<visualization_msgs::MarkerArray>();
  buildStepLabelMarkers(model, tracked, *labels);
  publisher.publish(labels);
}

}  // namespace stairnet_ros
