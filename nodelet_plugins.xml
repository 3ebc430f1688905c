<library path="libstairnet_nodelet">
  <class name="stairnet_ros/StairNetNodelet" type="stairnet_ros::StairNetNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      StairNetV3 stair detection: synchronized RGB + aligned depth in; stair lines, riser/tread
      point clouds and a StairModel out.
    </description>
  </class>
</library>
