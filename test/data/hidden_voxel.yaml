# An upright T near the table's west edge, beside an upright Z (south of it) and two
# obstacles. The west cube of its bar is reported by one view of the pose phase only: the
# views south of it, which the model expects to show it, do not list it. The terminal rule
# waits for a second report that those views cannot bring, and without the settle rule the
# pose phase spends its budget on the right pose (6 of 10 episodes). Drawn by --occluders 3
# (ape_experiment --seed 4242, episode 171).
seed: 13008640002289029530
target: {object: T, placement: upright, x: 2, y: 4, yaw_deg: 0}
distractors:
  - {object: Z, placement: upright, x: 0, y: 3, yaw_deg: 180}
obstacles: [[3, 6], [1, 5]]
agent_start: [0, 0]
