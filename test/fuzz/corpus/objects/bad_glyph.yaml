objects:
  - {name: X, glyph: ["#.#", "...", "#.#"]}
