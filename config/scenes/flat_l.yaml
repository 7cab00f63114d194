# A flat L in the far half of the table; the arm starts over cell (0, 0).
seed: 11
target: {object: L, placement: flat, x: 13, y: 12, yaw_deg: 90}
agent_start: [0, 0]
