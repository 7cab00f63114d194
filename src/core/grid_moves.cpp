#include "active_pose_estimation/core/grid_moves.h"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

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

CameraCells::CameraCells(const GridSpec& grid, int west, int east, int south, int north,
                         Cell2 view_centre)
    : grid_(grid), layout_(grid), x0_(-west), y0_(-south), view_centre_(view_centre) {
  for (int m : {west, east, south, north})
    if (m < 0 || m > kMaxMargin)
      throw std::invalid_argument("camera cells: a margin must be 0.." +
                                  std::to_string(kMaxMargin));
  layout_.width = grid.width + west + east;
  layout_.height = grid.height + south + north;
  moves_ = GridMoves(layout_);
}

bool CameraCells::move(Cell2 from, int action, Cell2* to, std::string* error) const {
  if (action < 0 || action >= kNumMoves) {
    if (error) *error = "unknown action " + std::to_string(action);
    return false;
  }
  const Cell2 n = moveCell(from, action);
  if (!contains(n)) {
    if (error)
      *error = std::string(actionName(action)) + " from (" + std::to_string(from.x) + ", " +
               std::to_string(from.y) + ") leaves the grid" +
               (hasMargin() ? " and its margin (" + describe() + ")" : std::string());
    return false;
  }
  *to = n;
  return true;
}

int CameraCells::toSee(Cell2 table_cell) const {
  const Cell2 c{std::clamp(table_cell.x - view_centre_.x, x0_, x0_ + layout_.width - 1),
                std::clamp(table_cell.y - view_centre_.y, y0_, y0_ + layout_.height - 1)};
  return index(c);
}

std::string CameraCells::describe() const {
  return "x " + std::to_string(x0_) + ".." + std::to_string(x0_ + layout_.width - 1) + ", y " +
         std::to_string(y0_) + ".." + std::to_string(y0_ + layout_.height - 1);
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
