# An upright T: its stem hides cells beneath the bar that only a side view shows.
seed: 12
target: {object: T, placement: upright, x: 9, y: 14, yaw_deg: 0}
agent_start: [0, 0]
