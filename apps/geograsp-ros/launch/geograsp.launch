<!-- geograsp_node on a camera's cloud. roslaunch geograsp.launch cloud:=/camera/depth/points
     target_frame:=base_link config:=/path/to/config.json
     (installed: share/geograsp/launch; from the source tree: apps/geograsp-ros/launch) -->
<launch>
  <arg name="cloud" default="/camera/depth/points" />
  <arg name="config" default="" />
  <arg name="hand" default="" />
  <arg name="arm" default="" />
  <arg name="target_frame" default="" />
  <arg name="camera_frame" default="" />
  <arg name="node" default="geograsp_node" doc="the node's executable: a path, or its name on PATH" />
  <node name="geograsp" pkg="geograsp" type="$(arg node)" output="screen" required="false">
    <remap from="cloud_in" to="$(arg cloud)" />
    <param name="config" value="$(arg config)" />
    <param name="hand" value="$(arg hand)" />
    <param name="arm" value="$(arg arm)" />
    <param name="target_frame" value="$(arg target_frame)" />
    <param name="camera_frame" value="$(arg camera_frame)" />
    <rosparam param="set">[]</rosparam>
  </node>
</launch>
