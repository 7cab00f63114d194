# A flat L between two tall distractors: an upright H (three cubes high) along its east side
# and an upright I at its north-west corner. Seen from a view beside it, a tower (0.06 m
# under a camera at 0.20 m) hides up to a cell behind it, parts of the L too. The occlusion
# is real in the Bullet world (ray-cast images); the grid world's 2D view sees every cell.
seed: 21
target: {object: L, placement: flat, x: 9, y: 9, yaw_deg: 0}
distractors:
  - {object: H, placement: upright, x: 11, y: 8, yaw_deg: 90}
  - {object: I, placement: upright, x: 8, y: 12, yaw_deg: 0}
agent_start: [0, 0]
