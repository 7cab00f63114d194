<!-- pose_estimation_node: the 3D active pose estimation from the search's latched
     search/belief (SPEC §5); publishes pose/estimate and pose/estimate_cells.

     roslaunch active_pose_estimation pose_estimation.launch -->
<launch>
  <arg name="n_sim" default="200" doc="POMCP simulations per step"/>
  <arg name="particles" default="200" doc="particles of the belief"/>
  <arg name="seed" default="1" doc="planner seed"/>
  <arg name="max_steps" default="0" doc="step budget; 0: 50"/>
  <arg name="placement" default="any" doc="3D pose hypotheses: any | flat | upright"/>

  <node pkg="active_pose_estimation" type="pose_estimation_node" name="pose_estimation_node"
        output="screen" required="true">
    <rosparam command="load" file="$(find active_pose_estimation)/config/pose_estimation_node.yaml"/>
    <param name="n_sim" value="$(arg n_sim)"/>
    <param name="particles" value="$(arg particles)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="max_steps" value="$(arg max_steps)"/>
    <param name="placement" value="$(arg placement)"/>
  </node>
</launch>
