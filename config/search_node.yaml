# ROS wiring of search_node (private parameters, ~name), loaded by launch/search.launch. The
# algorithm's parameters are in the configuration (~config, config/ape.yaml); a parameter set
# here or on the command line that is not listed in nodes/estimator_node.h or
# nodes/search_node.h stops the node with a message naming it. Overrides of the
# configuration (~n_sim, ~particles, ~seed, ~max_steps, ~placement, ~observation) are
# logged at start-up; launch/search.launch sets them only when its arguments are given.
config: ""                 # the configuration; "": the package's config/ape.yaml
objects: ""                # object library; "": the package's config/objects.yaml
move_service: sim/move     # any node offering active_pose_estimation/Move
table_frame: table         # frame of the grid (origin at the outer corner of cell (0, 0))
tf_timeout_s: 0.5          # wait this long for TF table -> camera at an image's stamp
min_step_period_s: 0.0     # > 0: at least this long between moves, to watch it in rviz
