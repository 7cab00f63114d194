# The reference planner of SPEC §1 as the paper describes it: uniformly random rollouts,
# discount 0.95, R_exploration 1, UCB c 10 and no coverage shaping. config/search.yaml
# differs in those keys and in terminal_confirmations (see its comments).
# Every other key as config/search.yaml.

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
  exploration: 1.0     # R_exploration, per candidate cell observed
  discovery: 5.0       # R_discovery, per object cell observed (on top of exploration)
  reobserve: -2.0      # P_re-observe, when a step observes no new cell
  terminal: 100.0      # R_terminal, on reaching a terminal state
  frontier: 0.0        # no coverage shaping (the paper has none)

error:                 # the per-cell error model the belief update assumes
  cell_flip_probability: 0.03   # a cell is reported as another class with this probability
  num_classes: 3                # observable classes: empty, object, other_object

planner:               # POMCP (Silver & Veness 2010)
  num_simulations: 200          # N_sim per step (when time_budget_ms is 0)
  time_budget_ms: 0.0           # > 0: plan for this long instead
  num_particles: 200            # K
  discount: 0.95
  max_depth: 30
  exploration_constant: 10.0    # UCB1 c
  reuse_tree: true              # keep the subtree of the real action and observation
  select_by_visits: false       # real action: highest value (false) or most simulations
  reinvigoration_fraction: 0.5  # share of particles drawn fresh from the map each step: the
                                # map holds every grid observation, so its posterior is sharp
  reinvigoration_log_ratio: -6.9  # rebuild the belief when no particle explains o this well
  seed: 1                       # planner seed (tools derive per-episode seeds from theirs)

search:
  rollout_policy: random              # uniformly random legal rollouts
  rollout_greedy_probability: 0.75
  terminal_belief_share: 0.9    # stop when one footprint holds this share and is all observed
  terminal_confirmations: 2     # views in a row that must see a cell as object to count it found
  max_steps: 100                # budget of real steps
