<!-- The whole hierarchy on the simulated Panda: sim_node + robot_state_publisher (sim.launch),
     the estimators and find_object_node (estimators.launch), with autostart one find_object
     goal for `object` sent by find_object_client, and optionally rviz with rviz/belief.rviz.

     roslaunch active_pose_estimation demo.launch [scene:=flat_l] [object:=L] [rviz:=true]
     roslaunch active_pose_estimation demo.launch autostart:=false   (then send goals yourself)

     `object` is what the search looks for; it should be the scene's target (flat_l: L,
     upright_t: T, distractors: Z, random: U). -->
<launch>
  <arg name="scene" default="flat_l" doc="scene YAML path, or a name in config/scenes/"/>
  <arg name="object" default="L" doc="the letter the autostarted goal looks for"/>
  <arg name="autostart" default="true" doc="send one find_object goal for object at start-up"/>
  <arg name="goal_seed" default="0" doc="the autostarted goal's seed; 0: the nodes' own"/>
  <arg name="config" default="" doc="the configuration of both phases; empty: config/ape.yaml"/>
  <arg name="active" default="true" doc="false: passive estimators (the camera never moves)"/>
  <arg name="observation" default="" doc="grid | binary; empty: the configuration's"/>
  <arg name="policy" default="" doc="the search's: pomcp | sweep | greedy (oracle is ape_experiment's only); empty: config's"/>
  <arg name="n_sim" default="" doc="POMCP simulations per step (both phases); empty: config's"/>
  <arg name="particles" default="" doc="particles (both phases); empty: the configuration's"/>
  <arg name="seed" default="" doc="planner seed (both phases); empty: the configuration's"/>
  <arg name="sim_seed" default="0" doc="0: the scene's own seed; else redraws it and the noise"/>
  <arg name="rviz" default="false" doc="start rviz with rviz/belief.rviz"/>
  <arg name="min_step_period_s" default="0.0" doc="> 0: slow the search down to watch it"/>
  <arg name="publish_rate_hz" default="2.0" doc="the sim's re-publication rate"/>
  <arg name="image_width_px" default="" doc="the simulated camera's image width; empty: the configuration's"/>
  <arg name="image_height_px" default="" doc="its image height; empty: the configuration's"/>
  <arg name="fov_x_deg" default="" doc="its horizontal field of view, deg; empty: the configuration's"/>
  <arg name="camera_tilt_deg" default="" doc="its tilt towards its image's top, deg (0..45); empty: the configuration's"/>
  <arg name="camera_yaw_deg" default="" doc="its turn about the vertical, deg; empty: the configuration's"/>
  <arg name="sensor" default="ideal" doc="the simulated camera's sensor profile (config/sensors/), which the estimators assume too"/>
  <arg name="arm_error" default="false" doc="the profile's arm errors (hand-eye, repeatability)"/>
  <arg name="sim_respawn" default="false" doc="restart sim_node when it dies"/>

  <include file="$(find active_pose_estimation)/launch/sim.launch">
    <arg name="scene" value="$(arg scene)"/>
    <arg name="seed" value="$(arg sim_seed)"/>
    <arg name="rviz" value="false"/>
    <arg name="publish_rate_hz" value="$(arg publish_rate_hz)"/>
    <arg name="image_width_px" value="$(arg image_width_px)"/>
    <arg name="image_height_px" value="$(arg image_height_px)"/>
    <arg name="fov_x_deg" value="$(arg fov_x_deg)"/>
    <arg name="camera_tilt_deg" value="$(arg camera_tilt_deg)"/>
    <arg name="camera_yaw_deg" value="$(arg camera_yaw_deg)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="sensor" value="$(arg sensor)"/>
    <arg name="arm_error" value="$(arg arm_error)"/>
    <arg name="respawn" value="$(arg sim_respawn)"/>
  </include>
  <include file="$(find active_pose_estimation)/launch/estimators.launch">
    <arg name="config" value="$(arg config)"/>
    <arg name="sensor" value="$(arg sensor)"/>
    <arg name="active" value="$(arg active)"/>
    <arg name="observation" value="$(arg observation)"/>
    <arg name="policy" value="$(arg policy)"/>
    <arg name="n_sim" value="$(arg n_sim)"/>
    <arg name="particles" value="$(arg particles)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="min_step_period_s" value="$(arg min_step_period_s)"/>
  </include>
  <node if="$(arg autostart)" pkg="active_pose_estimation" type="find_object_client"
        name="find_object_client" output="screen"
        args="--object $(arg object) --seed $(arg goal_seed)"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find active_pose_estimation)/rviz/belief.rviz"/>
</launch>
