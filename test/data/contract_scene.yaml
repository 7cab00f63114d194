# The stand-in robot's table in test/ros/contract.test: an upright P (not a shipped letter;
# test/data/tall_letters.yaml) that overhangs its stem, a flat J of another colour beside it,
# and a start cell away from (0, 0).
seed: 31
target: {object: P, placement: upright, x: 12, y: 5, yaw_deg: 90}
distractors:
  - {object: J, placement: flat, x: 3, y: 11, yaw_deg: 0}
agent_start: [4, 16]
