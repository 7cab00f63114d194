<!-- The simulated Panda with its RGB-D camera over the table, straight down or at the
     configuration's or the arguments' tilt and yaw (doc/design.md sections 1, 10, 14).

     roslaunch active_pose_estimation sim.launch [scene:=flat_l] [seed:=0] [sensor:=ideal]
         [camera_tilt_deg:=20 camera_yaw_deg:=30] [rviz:=false]
     rosservice call /sim/move "direction: 1"        # NORTH=0 EAST=1 SOUTH=2 WEST=3
     rosservice call /sim/reset "{scene: upright_t, seed: 0}"

     TF: sim_node publishes world -> table (identity) and table -> panda_link0 (the base pose of
     doc/design.md section 1) on /tf_static; robot_state_publisher turns sim_node's joint_states and the URDF into
     the arm's links, camera_link and camera_optical_frame. -->
<launch>
  <arg name="scene" default="flat_l" doc="scene YAML path, or a name in config/scenes/"/>
  <arg name="seed" default="0" doc="0: the scene's own seed; else redraws its random fields and the noise"/>
  <arg name="rviz" default="false" doc="start rviz with rviz/sim.rviz"/>
  <arg name="publish_rate_hz" default="2.0" doc="re-publication rate of the latest view"/>
  <arg name="config" default="" doc="the configuration whose camera section the camera is; empty: config/ape.yaml"/>
  <arg name="image_width_px" default="" doc="camera image width; empty: the configuration's"/>
  <arg name="image_height_px" default="" doc="camera image height; empty: the configuration's"/>
  <arg name="fov_x_deg" default="" doc="horizontal field of view, deg; empty: the configuration's"/>
  <arg name="camera_tilt_deg" default="" doc="the camera's tilt towards its image's top, deg (0..45); empty: the configuration's"/>
  <arg name="camera_yaw_deg" default="" doc="the camera's turn about the vertical, deg; empty: the configuration's"/>
  <arg name="sensor" default="ideal" doc="sensor profile: ideal, d405, d435 (config/sensors/) or a file"/>
  <arg name="arm_error" default="false" doc="the profile's arm errors: TF reports the camera off its true pose"/>
  <arg name="respawn" default="false" doc="restart sim_node when it dies (the camera is back at the start cell)"/>

  <param name="robot_description" textfile="$(find active_pose_estimation)/urdf/panda.urdf"/>

  <node pkg="active_pose_estimation" type="sim_node" name="sim_node" output="screen"
        respawn="$(arg respawn)" respawn_delay="1.0">
    <param name="scene" value="$(arg scene)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="objects" value="$(find active_pose_estimation)/config/objects.yaml"/>
    <param name="urdf" value="$(find active_pose_estimation)/urdf/panda.urdf"/>
    <rosparam command="load" file="$(find active_pose_estimation)/config/sim_node.yaml"/>
    <param name="publish_rate_hz" value="$(arg publish_rate_hz)"/>
    <param name="config" value="$(arg config)"/>
    <param if="$(eval image_width_px != '')" name="image_width_px" value="$(arg image_width_px)"/>
    <param if="$(eval image_height_px != '')" name="image_height_px" value="$(arg image_height_px)"/>
    <param if="$(eval fov_x_deg != '')" name="fov_x_deg" value="$(arg fov_x_deg)"/>
    <param if="$(eval camera_tilt_deg != '')" name="camera_tilt_deg" value="$(arg camera_tilt_deg)"/>
    <param if="$(eval camera_yaw_deg != '')" name="camera_yaw_deg" value="$(arg camera_yaw_deg)"/>
    <param name="sensor" value="$(arg sensor)"/>
    <param name="arm_error" value="$(arg arm_error)"/>
  </node>

  <node pkg="robot_state_publisher" type="robot_state_publisher" name="robot_state_publisher">
    <!-- publish TF for every joint state, however close to the previous one: each image
         stamp then has the arm's TF at exactly that time -->
    <param name="ignore_timestamp" value="true"/>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find active_pose_estimation)/rviz/sim.rviz"/>
</launch>
