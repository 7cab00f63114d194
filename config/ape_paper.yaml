# The paper's reference planner (Hellwig et al.; Silver & Veness 2010), for both phases:
# uniformly random rollouts, discount 0.95, UCB c 10, R_exploration 1 and no coverage shaping,
# two confirmations, no settle rule (a phase ends by its terminal rule or its budget), and
# ICP fits every target point (no flying-pixel filter: the paper's camera is ideal) with any
# rigid correction.
# config/ape.yaml differs in those keys, and its comments say why; every key not given here
# is config/ape.yaml's.

search:
  rewards:
    exploration: 1.0   # R_exploration, per candidate cell observed
    frontier: 0.0      # no coverage shaping (the paper has none)
  planner:
    discount: 0.95
    exploration_constant: 10.0    # UCB1 c
  rollout_policy: random          # uniformly random legal rollouts
  rollout_greedy_probability: 0.75
  terminal_confirmations: 2       # views in a row that must see a cell as object
  settle_views: 0                 # no settle rule: the paper waits for the terminal rule

pose:
  planner:
    discount: 0.95
    exploration_constant: 10.0
  rollout_policy: random
  rollout_greedy_probability: 0.75
  settle_views: 0

perception:
  icp:
    flying_pixel_max_incidence_deg: 0.0  # off: every target point is fitted
    min_point_height_m: 0.0       # the table's target-coloured points too
    planar: false                 # any rigid correction (6 DoF)
    basin_deg: 0.0                # one ICP start, the narrow gates: the paper's objects lie
    basin_m: 0.0                  # on the grid
