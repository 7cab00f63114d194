# Parameters of pose_estimation_node (private, ~name), loaded by launch/pose_estimation.launch.
# Every key is optional; a wrong type or value stops the node with one message naming it.
search_config: ""          # grid, camera, error model, planner defaults; "": config/search.yaml
perception_config: ""      # "": the package's config/perception.yaml
objects: ""                # "": the package's config/objects.yaml
placement: any             # 3D pose hypotheses: any | flat | upright
n_sim: 200                 # N_sim per step
particles: 200             # K
seed: 1                    # planner seed (>= 0)
max_steps: 0               # real-step budget; 0: 50 (SPEC §1)
icp_max_iterations: 50     # ICP refinement of the final discrete pose (PCL, point-to-point)
icp_max_correspondence_m: 0.01
icp_max_correction_m: 0.01 # a larger ICP correction is discarded (the discrete pose is kept)
move_service: sim/move
table_frame: table
tf_timeout_s: 0.5
