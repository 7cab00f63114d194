grid: {width: 8, height: 6, levels: 3, cell_size_m: 0.02}
seed: 3
target: {object: L, placement: flat, x: 2, y: 1, yaw_deg: 90}
distractors:
  - {object: T, placement: upright, x: 5, y: 3, yaw_deg: 180}
obstacles: [[0, 5], [7, 0]]
agent_start: [1, 1]
