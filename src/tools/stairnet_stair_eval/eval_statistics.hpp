#pragma once

#include <string>
#include <vector>

namespace stairnet {
namespace eval {

// Distance bins of the report (horizontal distance from the camera to the first nosing).
struct DistanceBin {
  double low = 0.0;
  double high = 0.0;
  std::string label() const;
  bool contains(double distance) const { return distance >= low && distance < high; }
};
const std::vector<DistanceBin>& reportBins();

// Steps whose nosing lies within this distance of the camera (metres) make the near count.
constexpr double kNearRange = 3.0;

// One evaluated frame.
struct FrameResult {
  unsigned long long seed = 0;
  double distance = 0.0;
  bool gt_ascending = true;
  int gt_visible_steps = 0;
  bool detected = false;
  int steps = 0;
  // The same counts for the steps whose nosing is within kNearRange of the camera (the range a
  // footstep planner plans in, where the D435i resolves a riser).
  int gt_near_steps = 0;
  int near_steps = 0;
  bool direction_right = false;
  // Absolute errors in metres; NaN when the estimate has no value.
  double rise_error = 0.0;
  double run_error = 0.0;
  double width_error = 0.0;
  double nosing_error = 0.0;
  double yaw_error_deg = 0.0;
  double geometry_ms = 0.0;
};

// Median, 95th percentile and count of the finite values.
struct Summary {
  int count = 0;
  double median = 0.0;
  double p95 = 0.0;
};
Summary summarise(std::vector<double> values);

// The report's row for the frames in one distance range.
struct Row {
  std::string label;
  int frames = 0;
  int with_steps = 0;        // frames with at least one visible step
  int detected = 0;          // ... of which the stair was detected
  int multi_step = 0;        // frames with >= 2 visible steps (a stair, not a lone surface)
  int detected_multi = 0;    // ... of which the stair was detected
  int count_exact = 0;       // ... with the exact step count
  int near_multi = 0;        // frames with >= 2 visible steps within kNearRange
  int near_count_exact = 0;  // ... with the exact count of steps within kNearRange
  int direction_right = 0;   // detected frames with the right direction
  Summary rise, run, width, nosing, yaw;
  double mean_geometry_ms = 0.0;
};
Row makeRow(const std::string& label, const std::vector<FrameResult>& frames, double low,
            double high);

}  // namespace eval
}  // namespace stairnet
