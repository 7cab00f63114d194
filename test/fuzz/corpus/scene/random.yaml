seed: 11
target: {object: Z, random: true}
distractors:
  - {object: O, random: true, placement: upright}
