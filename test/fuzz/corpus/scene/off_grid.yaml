seed: 4
target: {object: L, cx: 6.4, cy: 9.1, yaw_deg: 33.3}
distractors:
  - {object: T, placement: upright, cx: 14.5, cy: 4.2, yaw_deg: 190}
  - {object: O, random: true, continuous: true}
obstacles: [[2, 2]]
