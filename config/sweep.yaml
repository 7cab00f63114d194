# The study's default sweep (issue 6), run by scripts/sweep.py with ape_experiment.
#
# Every group below expands to the cartesian product of its list-valued keys; each element
# of that product is one *setting* and gets one CSV (<out>/<group>/<setting>.csv).
# Keys of a group (any key left out takes the value under `defaults`):
#   objects      list of object names from config/objects.yaml; [] = every object
#   phase        search | search+pose
#   observation  grid | binary                (list allowed)
#   placement    flat | upright | any
#   distractors  random distractor objects per scene   (list allowed)
#   n_sim        simulations per planning step (N_sim) (list allowed)
#   particles    particles K                             (list allowed)
#   pose_prior   handoff | uniform: the pose phase's prior (search+pose; list allowed;
#                default handoff)
#   policy       pomcp | sweep | greedy | oracle: who chooses the search's moves (list
#                allowed; default pomcp)
#   start        "x,y": the camera's first cell in the random scenes (default: 0,0)
#   continuous   true: the random scenes' objects lie off the grid, at any position and yaw
#                (ape_experiment --continuous; default false)
#   episodes     episodes per object and setting
#   seed         master seed. The same seed in every setting of a group means every
#                setting sees the same scenes (common random numbers), so differences
#                between settings are not differences between scenes.
#   shards       split each setting into this many --shard i/n runs (for parallelism on
#                few, long settings; the shards' CSVs are concatenated)
#   search_config  the planner's YAML, relative to the repository (default: sweep.py's
#                --search-config, config/ape.yaml)
# `world` (grid | bullet) is taken from the command line of sweep.py (default bullet).
#
# Measured wall time of this default sweep in the Bullet world on the 2-core
# development machine: see doc/results.md.

defaults:
  objects: []
  phase: search
  observation: [grid, binary]
  placement: flat
  distractors: 0
  n_sim: 200
  particles: 200
  episodes: 100
  seed: 1
  shards: 1

groups:
  # (a) The paper's panel for the L: steps and success rate against N_sim and K,
  #     grid vs binary observation, search only.  6 x 5 x 2 = 60 settings.
  - name: L_nsim_k
    objects: [L]
    n_sim: [25, 50, 100, 200, 400, 800]
    particles: [25, 50, 100, 200, 400]
    episodes: 50

  # (b) Every letter at N_sim = K = 200, grid vs binary, search only, alone on the table
  #     and with 2 random distractor objects.  2 x 2 = 4 settings x 7 letters.
  - name: letters
    distractors: [0, 2]

  # (c) Every letter, search + pose (the hand-off from the 2D belief to the 3D prior),
  #     any placement (flat or upright, 8 orientations), N_sim = K = 200.
  - name: letters_pose
    phase: search+pose
    placement: any

  # (c') The grid setting of (c) with a uniform 3D prior instead of the hand-off: the same
  #     scenes and searches, so the report pairs it with (c).
  - name: letters_pose_prior
    phase: search+pose
    placement: any
    observation: grid
    pose_prior: uniform

  # (d) The paper's panel (a) again with the paper's own planner (config/ape_paper.yaml:
  #     uniformly random rollouts, discount 0.95, R_exploration 1, c 10, no coverage
  #     shaping), to see its dependence on N_sim and K.  6 x 3 x 2 = 36 settings.
  - name: L_nsim_k_paper
    objects: [L]
    n_sim: [25, 50, 100, 200, 400, 800]
    particles: [25, 100, 400]
    episodes: 50
    search_config: config/ape_paper.yaml

  # (e) Every letter with the paper's planner at N_sim = K = 200, grid vs binary, alone on
  #     the table: the scenes of (b) without distractors, so the report pairs the planners.
  - name: letters_paper
    search_config: config/ape_paper.yaml

  # (f) The search's policies side by side (doc/results.md (vi)): the planner, the sweep, the
  #     greedy walk and the oracle on the same scenes, search + pose, any placement, from the
  #     corner and from the middle of the table.  4 + 4 settings x 7 letters.
  - name: policies
    phase: search+pose
    placement: any
    observation: grid
    policy: [pomcp, sweep, greedy, oracle]
    episodes: 50
    seed: 2024
  - name: policies_mid
    phase: search+pose
    placement: any
    observation: grid
    policy: [pomcp, sweep, greedy, oracle]
    start: "10,10"
    episodes: 50
    seed: 2024

  # (g) Objects off the grid (doc/results.md (xi)): every letter at any position and yaw,
  #     search + pose, any placement, judged by the pose's error (5 mm, 5 deg); the scenes of
  #     (c) with the same seeds are grid-aligned, so the report holds the two side by side.
  - name: letters_continuous
    phase: search+pose
    placement: any
    observation: grid
    continuous: true
    episodes: 50

  # (h) Objects of the target's colour (doc/results.md (xii)): two random distractors per
  #     scene of the target's colour and another shape, under error.same_colour_distractors
  #     (which --distractor-colour sets); group (c) at two distractors, with the same seeds,
  #     is the run with other colours beside it.
  - name: distractors_same_colour
    phase: search+pose
    placement: any
    observation: grid
    distractors: 2
    distractor_colour: same
    episodes: 50
