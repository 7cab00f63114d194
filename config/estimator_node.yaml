# ROS wiring of search_node and pose_estimation_node (private parameters, ~name), loaded by
# launch/search.launch and launch/pose_estimation.launch. The algorithm's parameters, ICP
# included, are in the configuration (~config, config/ape.yaml); a parameter set here or on the
# command line that is not listed in nodes/estimator_node.h (or the node's own header) stops
# the node with a message naming it. Overrides of the configuration (~n_sim, ~particles,
# ~seed, ~max_steps, ~placement, search_node's ~observation) are logged at start-up; the
# launch files set them only when their arguments are given.
config: ""                 # the configuration; "": the package's config/ape.yaml
objects: ""                # object library; "": the package's config/objects.yaml
sensor: ""                 # a sensor profile (config/sensors/ name or file) whose model the
                           # estimators assume: its error rate and depth range and stereo
                           # baseline (perception.voxels); "": the configuration's values
move_service: sim/move     # any node offering active_pose_estimation/Move
table_frame: table         # frame of the grid (origin at the outer corner of cell (0, 0))
active: true               # false: passive, never move the camera (a bag, or someone else's arm)
tf_timeout_s: 0.5          # wait this long for TF table -> camera at a view's stamp
move_timeout_s: 10.0       # wait this long for the Move service's answer
move_give_up_s: 30.0       # end the episode when moves keep failing this long
move_wait_s: 2.0           # at an episode's start, wait this long for the Move service
resync_timeout_s: 2.0      # believe a view of another cell than the move answered after this
view_timeout_s: 20.0       # end an active episode after this long without a usable view
min_step_period_s: 0.0     # > 0: at least this long between moves, to watch it in rviz
