<!-- The hierarchy without a simulator: search_node, pose_estimation_node and find_object_node,
     which serves the action find_object (active_pose_estimation/FindObject). This is what a
     robot launches next to its own camera, TF and Move service (README "Using it on a robot").

     roslaunch active_pose_estimation estimators.launch [active:=false]

     then send goals to find_object, e.g. with find_object_client (README "ROS"). -->
<launch>
  <arg name="config" default="" doc="the configuration of both phases; empty: config/ape.yaml"/>
  <arg name="objects" default="" doc="the object library; empty: config/objects.yaml"/>
  <arg name="sensor" default="" doc="a sensor profile whose model both estimators assume (config/sensors/); empty: the configuration's"/>
  <arg name="move_service" default="sim/move" doc="the Move service that moves the camera"/>
  <arg name="table_frame" default="table" doc="the frame of the grid"/>
  <arg name="active" default="true" doc="false: passive, the estimators never move the camera"/>
  <arg name="observation" default="" doc="grid | binary; empty: the configuration's"/>
  <arg name="policy" default="" doc="the search's: pomcp | sweep | greedy (oracle is ape_experiment's only); empty: config's"/>
  <arg name="n_sim" default="" doc="POMCP simulations per step (both phases); empty: config's"/>
  <arg name="particles" default="" doc="particles (both phases); empty: the configuration's"/>
  <arg name="seed" default="" doc="planner seed (both phases); empty: the configuration's"/>
  <arg name="min_step_period_s" default="0.0" doc="> 0: slow the moves down to watch them"/>

  <include file="$(find active_pose_estimation)/launch/search.launch">
    <arg name="config" value="$(arg config)"/>
    <arg name="objects" value="$(arg objects)"/>
    <arg name="sensor" value="$(arg sensor)"/>
    <arg name="move_service" value="$(arg move_service)"/>
    <arg name="table_frame" value="$(arg table_frame)"/>
    <arg name="active" value="$(arg active)"/>
    <arg name="observation" value="$(arg observation)"/>
    <arg name="policy" value="$(arg policy)"/>
    <arg name="n_sim" value="$(arg n_sim)"/>
    <arg name="particles" value="$(arg particles)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="min_step_period_s" value="$(arg min_step_period_s)"/>
  </include>
  <include file="$(find active_pose_estimation)/launch/pose_estimation.launch">
    <arg name="config" value="$(arg config)"/>
    <arg name="objects" value="$(arg objects)"/>
    <arg name="sensor" value="$(arg sensor)"/>
    <arg name="move_service" value="$(arg move_service)"/>
    <arg name="table_frame" value="$(arg table_frame)"/>
    <arg name="active" value="$(arg active)"/>
    <arg name="n_sim" value="$(arg n_sim)"/>
    <arg name="particles" value="$(arg particles)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="min_step_period_s" value="$(arg min_step_period_s)"/>
  </include>
  <node pkg="active_pose_estimation" type="find_object_node" name="find_object_node"
        output="screen"/>
</launch>
