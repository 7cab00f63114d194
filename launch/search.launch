<!-- search_node: the 2D active visual search (SPEC §5). Needs a sim (or anything publishing
     camera/rgb/*, TF table -> camera frame and offering sim/move).

     roslaunch active_pose_estimation search.launch object:=L [observation:=grid] -->
<launch>
  <arg name="object" doc="the target's name in config/objects.yaml"/>
  <arg name="observation" default="grid" doc="grid | binary"/>
  <arg name="n_sim" default="200" doc="POMCP simulations per step"/>
  <arg name="particles" default="200" doc="particles of the belief"/>
  <arg name="seed" default="1" doc="planner seed"/>
  <arg name="max_steps" default="0" doc="step budget; 0: the search options' budget"/>
  <arg name="min_step_period_s" default="0.0" doc="> 0: at least this long between moves"/>

  <node pkg="active_pose_estimation" type="search_node" name="search_node" output="screen"
        required="true">
    <rosparam command="load" file="$(find active_pose_estimation)/config/search_node.yaml"/>
    <param name="object" value="$(arg object)"/>
    <param name="observation" value="$(arg observation)"/>
    <param name="n_sim" value="$(arg n_sim)"/>
    <param name="particles" value="$(arg particles)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="max_steps" value="$(arg max_steps)"/>
    <param name="min_step_period_s" value="$(arg min_step_period_s)"/>
  </node>
</launch>
