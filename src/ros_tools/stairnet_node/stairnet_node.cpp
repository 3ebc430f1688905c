// Stand-alone StairNet node for users without a nodelet manager: runs StairNetNodelet in this
// process, with this node's name, remappings and private parameters, e.g.
//   rosrun stairnet_ros stairnet_node rgb/image:=/camera/color/image_raw _model_path:=...
#include <nodelet/loader.h>
#include <ros/ros.h>
#include <boost/function.hpp>
#include <boost/make_shared.hpp>

#include "stairnet_ros/stair_net_nodelet.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "stairnet");
  // Creates the class directly (it is linked in), so no plugin lookup can fail here.
  const boost::function<boost::shared_ptr<nodelet::Nodelet>(const std::string&)> create =
      [](const std::string& /*type*/) -> boost::shared_ptr<nodelet::Nodelet> {
    return boost::make_shared<stairnet_ros::StairNetNodelet>();
  };
  nodelet::Loader loader(create);
  const nodelet::M_string remappings(ros::names::getRemappings());
  const nodelet::V_string nodelet_argv(argv + 1, argv + argc);
  if (!loader.load(ros::this_node::getName(), "stairnet_ros/StairNetNodelet", remappings,
                   nodelet_argv)) {
    ROS_FATAL("stairnet_node: could not start the StairNet nodelet");
    return 1;
  }
  ros::spin();
  return 0;
}
