# Parameters of the 2D Active Visual Search (the reference scenario of SPEC §1).
# Every key is optional: a missing key keeps the default shown here; an unknown key or a bad
# value stops the program with a message naming it.

grid:
  width: 20            # cells along the table's x
  height: 20           # cells along the table's y
  levels: 5            # voxel levels for pose estimation
  cell_size_m: 0.02    # cell and cube edge

camera:
  width_px: 64
  height_px: 64
  fov_x_deg: 28.0725   # 2 atan(0.05 / 0.20): a 5 x 5 cell footprint on the table
  height_m: 0.20       # optical centre above the table top, looking straight down

observation:
  kind: grid           # grid (w x h cells classified by colour) | binary ("target seen")
  placement: flat      # pose hypotheses of the belief: flat | upright | any

rewards:               # R_2D = P_action + P_re-observe + R_terminal + R_exploration + R_discovery
  action: -1.0         # P_action, every step
  exploration: 2.0     # R_exploration, per candidate cell observed (SPEC: 1; 2 sweeps the
                       # grid's edges before leaving them: 0.979 -> 0.991 success, seeds 1-3)
  discovery: 5.0       # R_discovery, per object cell observed (on top of exploration)
  reobserve: -2.0      # P_re-observe, when a step observes no new cell
  terminal: 100.0      # R_terminal, on reaching a terminal state
  frontier: 4.0        # coverage shaping, not in the paper (0: off): frontier * (L(s) - L(s')),
                       # L = cell edges between observed and unobserved cells; it charges for
                       # views that leave thin strips and holes the budget later cannot reach.
                       # Grid observation only. Placement any, seeds 1-3, 700 episodes each:
                       # search success 0.973 -> 0.996, upright-or-flat I 0.927 -> 0.990.
                       # Keep it below (exploration * 5 + |reobserve|) / 2 = 6: above, a step
                       # into the unknown (5 new cells, 2 new frontier edges) pays less than
                       # standing still (8 collapses to 0.83).

error:                 # the per-cell error model the belief update assumes
  cell_flip_probability: 0.03   # a cell is reported as another class with this probability
  num_classes: 3                # observable classes: empty, object, other_object

planner:               # POMCP (Silver & Veness 2010)
  num_simulations: 200          # N_sim per step (when time_budget_ms is 0)
  time_budget_ms: 0.0           # > 0: plan for this long instead
  num_particles: 200            # K
  discount: 0.90                # 0.95 in the paper's reference; 0.90 commits to the nearer
                                # of two belief clusters instead of dithering between them
  max_depth: 30
  exploration_constant: 20.0    # UCB1 c (SPEC: 10); with the shaping's larger rewards, 10
                                # explores too little: success 0.992 -> 0.996
  reuse_tree: true              # keep the subtree of the real action and observation
  select_by_visits: false       # real action: highest value (false) or most simulations
  reinvigoration_fraction: 0.5  # share of particles drawn fresh from the map each step: the
                                # map holds every grid observation, so its posterior is sharp
  reinvigoration_log_ratio: -6.9  # rebuild the belief when no particle explains o this well
  seed: 1                       # planner seed (tools derive per-episode seeds from theirs)

search:
  rollout_policy: coverage  # random (the paper's) | greedy_exploration | towards_hypothesis |
                            # coverage: the move observing most new cells; with none, towards
                            # the particle's object (to find or confirm it); then towards the
                            # nearest unobserved view. Binary: towards the object only.
  rollout_greedy_probability: 1.0     # share of rollout moves the non-random policies choose
  terminal_belief_share: 0.9    # stop when one footprint holds this share and is all observed
  terminal_confirmations: 3     # views in a row that must see a cell as object to count it found;
                                # 2 let one flipped cell end a flat H's search on the upright
                                # H's 3-cell bar inside it (placement any): 0.996 -> 0.998
  max_steps: 100                # budget of real steps
