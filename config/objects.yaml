# The objects of the study: letters made of unit cubes (doc/design.md section 2).
# A glyph is a list of rows of '#' (cube) and '.' (no cube), the first row on top. It must be
# face-connected and at most 5 x 5. Add a letter by adding an entry; nothing is compiled in.
# Placements: flat (glyph in the table plane) or upright (glyph standing in a vertical plane,
# bottom row on the table), each in 4 yaws. Mirror images are different objects.
objects:
  - name: I
    glyph: ["#",
            "#",
            "#"]
  - name: O
    glyph: ["##",
            "##"]
  - name: L
    glyph: ["#.",
            "#.",
            "##"]
  - name: T
    glyph: ["###",
            ".#.",
            ".#."]
  - name: U
    glyph: ["#.#",
            "###"]
  - name: Z
    glyph: ["##.",
            ".#.",
            ".##"]
  - name: H
    glyph: ["#.#",
            "###",
            "#.#"]
