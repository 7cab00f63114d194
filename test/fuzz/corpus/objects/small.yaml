objects:
  - {name: I, glyph: ["#", "#"]}
  - name: L
    glyph: ["#.", "##"]
