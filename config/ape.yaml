# The configuration of active_pose_estimation: every parameter of the 2D search, the 3D pose
# estimation and perception, read by ape_experiment (--config) and by search_node and
# pose_estimation_node (~config) alike. The values here are also the compiled-in defaults.
# Every key is optional: a missing key keeps the default shown here; an unknown key or a bad
# value stops the program with a message naming it. doc/design.md explains the sections.

grid:                  # the discretised work area on the table (shared by both phases)
  width: 20            # cells along the table's x
  height: 20           # cells along the table's y
  levels: 5            # voxel levels for pose estimation
  cell_size_m: 0.02    # cell and cube edge

camera:                # the camera the models assume when no camera_info says otherwise
  width_px: 64
  height_px: 64
  fov_x_deg: 28.0725   # 2 atan(0.05 / 0.20): a 5 x 5 cell footprint on the table
  height_m: 0.20       # optical centre above the table top, over the cell's centre
  tilt_deg: 0.0        # pitch about the camera's x axis towards its image's top, 0..45; 0 and
  yaw_deg: 0.0         # no turn about the vertical: straight down (doc/design.md section 14)

error:                 # the per-cell (per-voxel) error model the belief updates assume
  cell_flip_probability: 0.03   # a cell is reported as another class with this probability
  num_classes: 3                # observable classes: empty, object, other_object
  same_colour_distractors: false  # other objects may show the target's colour (of another
                                # shape, a free cell apart): the target is told apart by its
                                # shape. An unexplained target report beside a hypothesis is
                                # a flip; those farther away cost one flip a view at most
                                # (doc/design.md section 2). ape_experiment
                                # --distractor-colour same|mixed sets it

search:                # the 2D Active Visual Search (Hellwig et al. IV-A)
  observation: grid    # grid (w x h cells classified by colour) | binary ("target seen")
  policy: pomcp        # who chooses the moves: pomcp (the planner below, the paper's) | sweep
                       # | greedy: baselines on the same belief and stop rules that plan
                       # nothing | oracle: walks to the true pose (ape_experiment only)
                       # (search/baseline_policies.h; doc/results.md compares them)
  placement: any       # pose hypotheses of the belief: flat | upright | any (ape_experiment:
                       # also the placements of its random targets)
  rewards:             # R_2D = P_action + P_re-observe + R_terminal + R_exploration + R_discovery
    action: -1.0       # P_action, every step
    exploration: 2.0   # R_exploration, per candidate cell observed (the paper's reference: 1;
                       # 2 sweeps the grid's edges before leaving them: 0.979 -> 0.991
                       # success, seeds 1-3)
    discovery: 5.0     # R_discovery, per object cell observed (on top of exploration)
    reobserve: -2.0    # P_re-observe, when a step observes no new cell
    terminal: 100.0    # R_terminal, on reaching a terminal state
    frontier: 4.0      # coverage shaping, not in the paper (0: off): frontier * (L(s) - L(s')),
                       # L = cell edges between observed and unobserved cells; it charges for
                       # views that leave thin strips and holes the budget later cannot reach.
                       # Grid observation only. Placement any, seeds 1-3, 700 episodes each:
                       # search success 0.973 -> 0.996, upright-or-flat I 0.927 -> 0.990.
                       # Keep it below (exploration * 5 + |reobserve|) / 2 = 6: above, a step
                       # into the unknown (5 new cells, 2 new frontier edges) pays less than
                       # standing still (8 collapses to 0.83).
  planner:             # POMCP (Silver & Veness 2010)
    num_simulations: 200          # N_sim per step (when time_budget_ms is 0)
    time_budget_ms: 0.0           # > 0: plan for this long instead
    num_particles: 200            # K
    discount: 0.90                # 0.95 in the paper's reference; 0.90 commits to the nearer
                                  # of two belief clusters instead of dithering between them
    max_depth: 30
    exploration_constant: 20.0    # UCB1 c (reference: 10); with the shaping's larger rewards,
                                  # 10 explores too little: success 0.992 -> 0.996
    reuse_tree: true              # keep the subtree of the real action and observation
    select_by_visits: false       # real action: highest value (false) or most simulations
    reinvigoration_fraction: 0.5  # share of particles drawn fresh from the map each step: the
                                  # map holds every grid observation, so its posterior is sharp
    reinvigoration_log_ratio: -6.9  # rebuild the belief when no particle explains o this well
                                    # (log 1e-3: two error-model mismatches of 25 cells)
    seed: 1                       # planner seed; ape_experiment's default master seed (it
                                  # derives one seed per episode and phase from it)
  rollout_policy: coverage  # random (the paper's) | greedy_exploration | towards_hypothesis |
                            # coverage: the move observing most new cells; with none, towards
                            # the particle's object (to find or confirm it); then towards the
                            # nearest unobserved view. Binary: towards the object only.
  rollout_greedy_probability: 1.0  # share of rollout moves the non-random policies choose
  terminal_belief_share: 0.9    # stop when one footprint holds this share and is all observed
  terminal_confirmations: 3     # views in a row that must see a cell as object to count it found;
                                # 2 let one flipped cell end a flat H's search on the upright
                                # H's 3-cell bar inside it (placement any): 0.996 -> 0.998
  settle_views: 6               # also stop (settled) after this many views in a row that left
                                # one footprint holding the share, decided no new cell and
                                # contradicted none of its unconfirmed cells: repeating views
                                # cannot bring a confirmation that something hides; 0: off.
                                # Grid observations only (a binary view decides no cell)
  share_margin: 0.0             # a cell whose predicted object share is within this of
                                # perception.grid.min_cell_share is no evidence either way
                                # (a real camera's sub-pixel registration error moves it
                                # across); 0: every cell decides. 0.05 cures the systematic
                                # misreports a tilted D405 gave, without a measurable gain at
                                # 50 episodes per letter (doc/results.md (ix))
  max_steps: 100                # budget of real steps

pose:                  # the 3D Active Pose Estimation (Hellwig et al. IV-B), after the search
  placement: any       # 3D pose hypotheses: flat | upright | any
  rewards:             # R_3D = P_action + P_re-observe + R_terminal + R_refinement
    action: -1.0       # P_action, every step
    reobserve: -2.0    # P_re-observe, when a step sees no voxel it had not seen
    terminal: 100.0    # R_terminal
    refinement: 2.0    # R_refinement, per voxel the map holds as object that is seen empty
  planner:             # POMCP, as the search's except for the rebuild threshold
    num_simulations: 200
    time_budget_ms: 0.0
    num_particles: 200
    discount: 0.90
    max_depth: 30
    exploration_constant: 20.0
    reuse_tree: true
    select_by_visits: false
    reinvigoration_fraction: 0.5
    reinvigoration_log_ratio: -20.7  # a 3D view holds ~100 voxels: at 3 % flips about three
                                     # disagree with the true pose, so the belief is rebuilt
                                     # only beyond six mismatches (three times the search's)
    seed: 1
  rollout_policy: towards_hypothesis  # random | towards_hypothesis: towards the particle's
                                      # nearest unseen voxel while it is over 2 cells away
  rollout_greedy_probability: 1.0
  terminal_belief_share: 0.9    # stop when one voxel set holds this share and is all confirmed
  terminal_confirmations: 2     # views in a row that must see a voxel as object; 3 kept a voxel
                                # on an edge that one Bullet view in three misreads from ever
                                # confirming (pose phases of 50 steps)
  settle_views: 6               # the search's settle rule, on voxels; 0: off
  max_steps: 50                 # budget of real steps after the search

perception:            # RGB image -> grid observation or the binary bit; point cloud -> voxel
                       # observation with core cells; ICP refinement of the final pose
  colours:                        # HSV classes (OpenCV: hue in degrees, saturation, value in [0, 1])
    target_hue_deg: 0.0           # the target's hue (red)
    target_hue_tolerance_deg: 20.0  # saturated pixels within this hue distance are the target
    min_saturation: 0.45          # below: unsaturated (the light grey table, or dark grey)
    max_table_value_drop: 0.5     # unsaturated and darker than this share of white: an obstacle
                                  # (other_object); lighter: the table
    normalise_illumination: true  # divide the colours by the view's reference white (the mean
                                  # of its brightest tenth of unsaturated pixels: the lit table)
                                  # first: light level, exposure and white balance cancel
    min_reference_value: 0.5      # a darker reference (no lit table in view): colours as they are
  grid:                           # grid observation: the table cells of the camera footprint
    min_cell_share: 0.3           # a cell is object / other_object when that class has the most
                                  # pixels and at least this share of the cell's pixels, else empty
    min_pixels_per_cell: 4        # cells with fewer pixels (rays meeting the table plane in the
                                  # cell) are not reported
  binary:                         # the paper's binary baseline: "target seen in this image"
    min_target_pixels: 12         # fires at this many target pixels inside the footprint
  voxels:                         # 3D observation: core cells (soft equality)
    min_points_per_quadrant: 1    # a face quadrant counts as covered at this many points
    min_points_per_voxel: 3       # fewer points (stray edge points, noise): the voxel has no points
    edge_margin_m: 0.003          # a point this near (along its ray) to two face planes is on an
                                  # edge: with the depth noise (1 mm) either face could have given
                                  # it, so it is dropped (no stray points beyond edges)
    min_face_area_px: 16.0        # a face seen edge-on gives no usable points; the pose model
                                  # uses the same visibility rule
    min_face_width_px: 2.0        # nor one narrower than this across (a sliver at a grazing
                                  # angle has too few pixel columns for points in both halves)
    min_border_px: 1.0            # a face quadrant's centre must land this far inside the image
                                  # (at the border it has no pixel, and no point, of its own)
    min_depth_m: 0.0              # the depth sensor's range along the optical axis: nearer or
    max_depth_m: 0.0              # farther points return nothing (0: no limit); ape_experiment
                                  # --sensor and the estimators' ~sensor take the profile's
    stereo_baseline_m: 0.0        # an active stereo camera: its second imager this far along the
                                  # optical +x axis must see a face too (its stereo shadow; 0: none)
  icp:                            # point-to-point ICP (PCL) of the final estimate's model cloud
    max_iterations: 100           # point-to-point ICP converges slowly along flat faces
    max_correspondence_m: 0.01    # observed/model pairs farther apart are ignored
    downsample_leaf_m: 0.002      # observed target points thinned to one per 2 mm cube (0: off)
    model_samples_per_edge: 20    # model cloud: 20 x 20 points on each outer face of each cube
                                  # (1 mm apart; sparser models let point-to-point ICP stick)
    max_correction_m: 0.01        # a correction that moves the object's centroid farther, or
    max_correction_deg: 10.0      # turns it more, is discarded (the discrete pose is kept)
    inlier_distance_m: 0.003      # the fit's inliers (the estimate's confidence): observed
                                  # points this near the model at the final pose
    basin_deg: 180.0              # a real object lies off the grid, between the hypotheses:
    basin_m: 0.014                # ICP starts from the estimate turned by every start_step_deg
    start_step_deg: 15.0          # all round, keeps the best fit, and may correct it by up to
                                  # max_correction_m + basin_m (half a cell's diagonal more) and
                                  # any turn (0: one start and the narrow gates)
    planar: true                  # the correction shifts the object along the table and turns
                                  # it about the vertical only (x, y, yaw), its height, roll and
                                  # pitch the hypothesis's: it rests on the table (false: 6 DoF)
    flying_pixel_max_incidence_deg: 80.0  # the fitted points leave out those whose depth step to a
                                  # neighbour pixel is steeper than a surface seen at 80 deg:
                                  # a stereo camera's mixed depths at edges (0: off)
    min_point_height_m: 0.003     # and those lower above the table: the table's (beside a tall
                                  # letter's outline the colour's registration offset gives
                                  # table pixels its colour; 0: off)

