# A flat Z among two distractor letters of other colours and an obstacle.
seed: 13
target: {object: Z, placement: flat, x: 14, y: 4, yaw_deg: 0}
distractors:
  - {object: T, placement: flat, x: 5, y: 10, yaw_deg: 180}
  - {object: O, placement: flat, x: 12, y: 15, yaw_deg: 0}
obstacles: [[3, 3], [16, 16]]
agent_start: [0, 0]
