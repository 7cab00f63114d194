<!-- search_node: the 2D active visual search. Needs a sim (or anything publishing
     camera/rgb/*, TF table -> camera frame and offering sim/move).

     roslaunch active_pose_estimation search.launch object:=L [observation:=grid]

     The overrides (observation, n_sim, particles, seed, max_steps, placement) are set only
     when given: their defaults are the configuration's (config/ape.yaml). -->
<launch>
  <arg name="object" doc="the target's name in config/objects.yaml"/>
  <arg name="config" default="" doc="the configuration; empty: config/ape.yaml"/>
  <arg name="observation" default="" doc="grid | binary; empty: the configuration's"/>
  <arg name="placement" default="" doc="flat | upright | any; empty: the configuration's"/>
  <arg name="n_sim" default="" doc="POMCP simulations per step; empty: the configuration's"/>
  <arg name="particles" default="" doc="particles of the belief; empty: the configuration's"/>
  <arg name="seed" default="" doc="planner seed; empty: the configuration's"/>
  <arg name="max_steps" default="" doc="step budget; empty: the configuration's"/>
  <arg name="min_step_period_s" default="0.0" doc="> 0: at least this long between moves"/>

  <node pkg="active_pose_estimation" type="search_node" name="search_node" output="screen"
        required="true">
    <rosparam command="load" file="$(find active_pose_estimation)/config/search_node.yaml"/>
    <param name="object" value="$(arg object)"/>
    <param name="config" value="$(arg config)"/>
    <param name="min_step_period_s" value="$(arg min_step_period_s)"/>
    <param if="$(eval observation != '')" name="observation" value="$(arg observation)"/>
    <param if="$(eval placement != '')" name="placement" value="$(arg placement)"/>
    <param if="$(eval n_sim != '')" name="n_sim" value="$(arg n_sim)"/>
    <param if="$(eval particles != '')" name="particles" value="$(arg particles)"/>
    <param if="$(eval seed != '')" name="seed" value="$(arg seed)"/>
    <param if="$(eval max_steps != '')" name="max_steps" value="$(arg max_steps)"/>
  </node>
</launch>
