# A random target and one random distractor, drawn from the seed.
seed: 2024
target: {object: U, random: true, placement: flat}
distractors:
  - {object: H, random: true}
agent_start: [0, 0]
