<!-- search_node: the 2D active visual search, one episode per goal of its action
     search_node/search (active_pose_estimation/SearchObject). Needs a camera publishing
     camera/rgb/*, TF table -> the camera's frame, and (active mode) a Move service.

     roslaunch active_pose_estimation search.launch [active:=false]

     The overrides (observation, policy, n_sim, particles, seed, max_steps, placement) are set only
     when given: their defaults are the configuration's (config/ape.yaml). -->
<launch>
  <arg name="config" default="" doc="the configuration; empty: config/ape.yaml"/>
  <arg name="objects" default="" doc="the object library; empty: config/objects.yaml"/>
  <arg name="sensor" default="" doc="a sensor profile whose model to assume (config/sensors/); empty: the configuration's"/>
  <arg name="move_service" default="sim/move" doc="the Move service that moves the camera"/>
  <arg name="table_frame" default="table" doc="the frame of the grid"/>
  <arg name="active" default="true" doc="false: passive, never move the camera"/>
  <arg name="observation" default="" doc="grid | binary; empty: the configuration's"/>
  <arg name="policy" default="" doc="pomcp | sweep | greedy (oracle is ape_experiment's only); empty: the configuration's"/>
  <arg name="placement" default="" doc="flat | upright | any; empty: the configuration's"/>
  <arg name="n_sim" default="" doc="POMCP simulations per step; empty: the configuration's"/>
  <arg name="particles" default="" doc="particles of the belief; empty: the configuration's"/>
  <arg name="seed" default="" doc="planner seed; empty: the configuration's"/>
  <arg name="max_steps" default="" doc="step budget; empty: the configuration's"/>
  <arg name="min_step_period_s" default="0.0" doc="> 0: at least this long between moves"/>

  <node pkg="active_pose_estimation" type="search_node" name="search_node" output="screen">
    <rosparam command="load" file="$(find active_pose_estimation)/config/estimator_node.yaml"/>
    <param name="config" value="$(arg config)"/>
    <param name="objects" value="$(arg objects)"/>
    <param name="sensor" value="$(arg sensor)"/>
    <param name="move_service" value="$(arg move_service)"/>
    <param name="table_frame" value="$(arg table_frame)"/>
    <param name="active" value="$(arg active)"/>
    <param name="min_step_period_s" value="$(arg min_step_period_s)"/>
    <param if="$(eval observation != '')" name="observation" value="$(arg observation)"/>
    <param if="$(eval policy != '')" name="policy" value="$(arg policy)"/>
    <param if="$(eval placement != '')" name="placement" value="$(arg placement)"/>
    <param if="$(eval n_sim != '')" name="n_sim" value="$(arg n_sim)"/>
    <param if="$(eval particles != '')" name="particles" value="$(arg particles)"/>
    <param if="$(eval seed != '')" name="seed" value="$(arg seed)"/>
    <param if="$(eval max_steps != '')" name="max_steps" value="$(arg max_steps)"/>
  </node>
</launch>
