<?xml version="1.0"?>
<package format="3">
  <name>stairnet_ros</name>
  <version>0.1.0</version>
  <description>
    StairNetV3 stair detection for legged robots: convex/concave stair lines, riser/tread
    segmentation and point clouds from one RGB image plus aligned depth, and a tracked 3D stair
    model in a gravity-aligned frame.
  </description>
  <maintainer email="maintainers@stairnet-ros.invalid">stairnet_ros maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>message_filters</depend>
  <depend>image_transport</depend>
  <depend>cv_bridge</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>rosbag</depend>
  <depend>roslib</depend>
  <depend>libopencv-dev</depend>
  <depend>libpcl-all-dev</depend>
  <depend>eigen</depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <test_depend>rostest</test_depend>
  <!-- test/nodelet/cloud_message_test.cpp compares the cloud layout with PCL's. -->
  <test_depend>pcl_conversions</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-opencv</test_depend>
  <test_depend>python3-numpy</test_depend>
  <test_depend>python3-yaml</test_depend>
  <test_depend>benchmark</test_depend>
  <!-- Training, export and the Python tests that use them also need PyTorch and the onnx
       module, which rosdep cannot install on Ubuntu 20.04: docs/training.md. -->

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
