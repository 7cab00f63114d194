# Parameters of search_node (private, ~name), loaded by launch/search.launch. Every key is
# optional except `object` (set by the launch file's `object` arg); a wrong type or value
# stops the node with one message naming it.
search_config: ""          # search options YAML; "": the package's config/search.yaml
perception_config: ""      # colour classes etc.; "": the package's config/perception.yaml
objects: ""                # object library; "": the package's config/objects.yaml
observation: grid          # grid (cells classified by colour) | binary ("target seen")
placement: any             # pose hypotheses of the belief: flat | upright | any
n_sim: 200                 # N_sim, POMCP simulations per step
particles: 200             # K, particles of the belief
seed: 1                    # planner seed (>= 0): a run is repeatable from it
max_steps: 0               # real-step budget; 0: search.max_steps of the search options (100)
move_service: sim/move     # any node offering active_pose_estimation/Move
table_frame: table         # frame of the grid (origin at the outer corner of cell (0, 0))
tf_timeout_s: 0.5          # wait this long for TF table -> camera at an image's stamp
min_step_period_s: 0.0     # > 0: at least this long between moves, to watch it in rviz
