#pragma once

#include <string>

#include <ros/node_handle.h>

#include "stairnet/geometry/footholds.hpp"
#include "stairnet/stair_perception.hpp"
#include "stairnet_ros/frame_pose_source.hpp"

namespace stairnet_ros {

// Empty when the foothold parameters are valid; otherwise the problem, naming the ROS parameter
// ("~foothold_back_margin must be a finite value >= 0 (got -0.01)").
std::string footholdParamsProblem(const stairnet::FootholdParams& params);

// The 3D stair model's parameters (flat names, config/stairnet.yaml) from private_nh: the
// switches, step limits, surface source, footholds, tracker and cloud filter into
// `perception`, the frames and the IMU fallback into `frames`. Invalid values are logged and
// the defaults kept.
void readStairModelParams(const ros::NodeHandle& private_nh,
                          stairnet::StairPerceptionParams& perception, StairFrameParams& frames);

}  // namespace stairnet_ros
