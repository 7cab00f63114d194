target: {object: L, placement: upright, x: 14, y: 15, yaw_deg: 0}
distractors:
  - {object: O, placement: upright, x: 3, y: 2, yaw_deg: 0, colour: target}
  - {object: T, random: true, colour: target}
  - {object: U, random: true, colour: yellow}
  - {object: I, cx: 9.5, cy: 9.5, yaw_deg: 33, colour: target}
agent_start: [0, 0]
seed: 11
