# Letters that are not shipped, for the tests and the accuracy study: taller than three cubes
# when upright, most with overhangs (cubes above empty cells), as a new user might add them.
objects:
  - name: F
    glyph: ["###", "#..", "##.", "#..", "#.."]
  - name: P
    glyph: ["###", "#.#", "###", "#..", "#.."]
  - name: J
    glyph: ["###", ".#.", ".#.", ".#.", "##."]
  - name: Y
    glyph: ["#.#", "###", ".#.", ".#.", ".#."]
  - name: T5
    glyph: ["#####", "..#..", "..#..", "..#..", "..#.."]
