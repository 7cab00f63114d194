<!-- pose_estimation_node: the 3D active pose estimation from the search's latched
     search/belief; publishes pose/estimate and pose/estimate_cells.

     roslaunch active_pose_estimation pose_estimation.launch

     The overrides (n_sim, particles, seed, max_steps, placement) are set only when given:
     their defaults are the configuration's (config/ape.yaml). -->
<launch>
  <arg name="config" default="" doc="the configuration; empty: config/ape.yaml"/>
  <arg name="placement" default="" doc="3D pose hypotheses; empty: the configuration's"/>
  <arg name="n_sim" default="" doc="POMCP simulations per step; empty: the configuration's"/>
  <arg name="particles" default="" doc="particles of the belief; empty: the configuration's"/>
  <arg name="seed" default="" doc="planner seed; empty: the configuration's"/>
  <arg name="max_steps" default="" doc="step budget; empty: the configuration's"/>

  <node pkg="active_pose_estimation" type="pose_estimation_node" name="pose_estimation_node"
        output="screen" required="true">
    <rosparam command="load" file="$(find active_pose_estimation)/config/pose_estimation_node.yaml"/>
    <param name="config" value="$(arg config)"/>
    <param if="$(eval placement != '')" name="placement" value="$(arg placement)"/>
    <param if="$(eval n_sim != '')" name="n_sim" value="$(arg n_sim)"/>
    <param if="$(eval particles != '')" name="particles" value="$(arg particles)"/>
    <param if="$(eval seed != '')" name="seed" value="$(arg seed)"/>
    <param if="$(eval max_steps != '')" name="max_steps" value="$(arg max_steps)"/>
  </node>
</launch>
