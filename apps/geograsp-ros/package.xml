<?xml version="1.0"?>
<!-- Lets roslaunch and rosrun find geograsp_node without catkin: the build puts this
     file, the launch folder and a link to the node in build/ros/geograsp (installed:
     share/geograsp/ros/geograsp); ROS_PACKAGE_PATH names the folder above it. -->
<package format="2">
  <name>geograsp</name>
  <version>0.1.0</version>
  <description>Grasping points on point clouds of unknown objects (Zapata-Impata et al., IJARS 2019)</description>
  <maintainer email="geograsp@example.org">geograsp developers</maintainer>
  <license>BSD-3-Clause</license>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2_ros</depend>
</package>
