# ROS wiring of pose_estimation_node (private parameters, ~name), loaded by
# launch/pose_estimation.launch. The algorithm's parameters, ICP included, are in the
# configuration (~config, config/ape.yaml); a parameter not listed in nodes/estimator_node.h
# stops the node with a message naming it. Overrides (~n_sim, ~particles, ~seed, ~max_steps,
# ~placement) are logged at start-up.
config: ""                 # the configuration; "": the package's config/ape.yaml
objects: ""                # object library; "": the package's config/objects.yaml
move_service: sim/move
table_frame: table
tf_timeout_s: 0.5
min_step_period_s: 0.0
