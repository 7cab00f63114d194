#include "active_pose_estimation/core/grid_moves.h"

#include <cstdlib>

namespace ape {

const char* actionName(int action) {
  switch (action) {
    case kNorth:
      return "NORTH";
    case kEast:
      return "EAST";
    case kSouth:
      return "SOUTH";
    case kWest:
      return "WEST";
  }
  return "NONE";
}

int actionFromName(const std::string& name) {
  for (int a = 0; a < kNumMoves; ++a)
    if (name == actionName(a)) return a;
  return -1;
}

Cell2 moveCell(Cell2 c, int action) {
  switch (action) {
    case kNorth:
      return {c.x, c.y + 1};
    case kEast:
      return {c.x + 1, c.y};
    case kSouth:
      return {c.x, c.y - 1};
    case kWest:
      return {c.x - 1, c.y};
  }
  return c;
}

bool gridMove(const GridSpec& grid, Cell2 from, int action, Cell2* to, std::string* error) {
  if (action < 0 || action >= kNumMoves) {
    if (error) *error = "unknown action " + std::to_string(action);
    return false;
  }
  const Cell2 n = moveCell(from, action);
  if (!grid.contains(n)) {
    if (error)
      *error = std::string(actionName(action)) + " from (" + std::to_string(from.x) + ", " +
               std::to_string(from.y) + ") leaves the grid";
    return false;
  }
  *to = n;
  return true;
}

GridMoves::GridMoves(const GridSpec& grid)
    : next_(static_cast<size_t>(grid.numCells()) * kNumMoves, -1) {
  for (int i = 0; i < grid.numCells(); ++i)
    for (int a = 0; a < kNumMoves; ++a) {
      const Cell2 n = moveCell(grid.cell2(i), a);
      if (grid.contains(n)) next_[i * kNumMoves + a] = grid.index(n);
    }
}

int GridMoves::towards(const GridSpec& grid, int from, int to) const {
  const Cell2 a = grid.cell2(from), t = grid.cell2(to);
  const int dx = t.x - a.x, dy = t.y - a.y;
  int act = -1;
  if (std::abs(dx) >= std::abs(dy) && dx != 0)
    act = dx > 0 ? kEast : kWest;
  else if (dy != 0)
    act = dy > 0 ? kNorth : kSouth;
  return act >= 0 && isLegal(from, act) ? act : -1;
}

}  // namespace ape
