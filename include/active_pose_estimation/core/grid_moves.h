// The agent's actions on the table grid: one cell NORTH (+y), EAST (+x), SOUTH (-y) or WEST
// (-x) of the table frame, at the fixed camera height. The one direction table of the package:
// the models, the worlds, the simulator node and Move.srv (checked at compile time in the
// nodes layer) all use it.
#pragma once

#include <string>
#include <vector>

#include "active_pose_estimation/core/grid.h"

namespace ape {

enum Action : int { kNorth = 0, kEast = 1, kSouth = 2, kWest = 3 };
inline constexpr int kNumMoves = 4;

// "NORTH" .. "WEST"; "NONE" for anything else (e.g. -1, an observation without a move).
const char* actionName(int action);
// The inverse of actionName(); -1 if unknown.
int actionFromName(const std::string& name);
// The cell one step from `c` in direction `action`; `c` itself for an unknown action.
Cell2 moveCell(Cell2 c, int action);

// The cell `action` leads to from `from` on `grid` into *to; false (and *error says why) for
// an unknown action or a move off the grid. What every world refuses in the same words.
bool gridMove(const GridSpec& grid, Cell2 from, int action, Cell2* to, std::string* error);

// The legal moves of a grid: per linear cell index and action, the cell reached, or -1 when
// the move would leave the grid.
class GridMoves {
 public:
  GridMoves() = default;
  explicit GridMoves(const GridSpec& grid);

  int next(int cell, int action) const { return next_[cell * kNumMoves + action]; }
  bool isLegal(int cell, int action) const { return next(cell, action) >= 0; }
  // The legal actions from `cell` into out[0..n); returns n.
  int legalActions(int cell, int* out) const {
    int n = 0;
    for (int a = 0; a < kNumMoves; ++a)
      if (isLegal(cell, a)) out[n++] = a;
    return n;
  }
  // A move that brings `from` one step closer to `to` along the axis with the larger
  // distance (x first on ties); -1 when from == to or the move is not legal.
  int towards(const GridSpec& grid, int from, int to) const;

 private:
  std::vector<int> next_;
};

}  // namespace ape
