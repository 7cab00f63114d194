// The agent's actions: one cell NORTH (+y), EAST (+x), SOUTH (-y) or WEST (-x) of the table
// frame, at the fixed camera height, between the cells the camera may be over (CameraCells).
// The one direction table of the package: the models, the worlds, the simulator node and
// Move.srv (checked at compile time in the nodes layer) all use it.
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

// The cells the camera may be over: a rectangle of the table's cell coordinates that holds
// the table's cells and, for a camera that does not look straight down, a margin beyond its
// edges from which the cells along them come into view (cameraCells() in camera.h). A camera
// cell's index runs over the rectangle, (x - x0) + w (y - y0); without a margin it is the
// table cell's linear index.
class CameraCells {
 public:
  static constexpr int kMaxMargin = 32;  // cells beyond an edge, at most
  // Whether `c` is on `grid` or at most kMaxMargin cells beyond its edges: a cell some camera
  // may be over (what a message or a hand-off may name before the camera is known).
  static bool nearGrid(const GridSpec& grid, Cell2 c) {
    return c.x >= -kMaxMargin && c.y >= -kMaxMargin && c.x < grid.width + kMaxMargin &&
           c.y < grid.height + kMaxMargin;
  }
  CameraCells() = default;
  // The table's cells, and `west` .. `north` cells beyond its edges (each >= 0);
  // `view_centre`: the middle of the view relative to the camera's cell ((0, 0) straight down).
  explicit CameraCells(const GridSpec& grid, int west = 0, int east = 0, int south = 0,
                       int north = 0, Cell2 view_centre = {});
  int size() const { return layout_.numCells(); }
  bool contains(Cell2 c) const { return layout_.contains(local(c)); }
  int index(Cell2 c) const { return layout_.index(local(c)); }
  Cell2 cell(int i) const {
    const Cell2 c = layout_.cell2(i);
    return {c.x + x0_, c.y + y0_};
  }
  // The corners of the rectangle: the lowest x and y, the highest.
  Cell2 lowest() const { return {x0_, y0_}; }
  Cell2 highest() const { return {x0_ + layout_.width - 1, y0_ + layout_.height - 1}; }
  // Whether the camera cell `i` lies over the table.
  bool onTable(int i) const { return grid_.contains(cell(i)); }
  const GridMoves& moves() const { return moves_; }
  int towards(int from, int to) const { return moves_.towards(layout_, from, to); }
  // The middle of the view, relative to the camera's cell.
  Cell2 viewCentre() const { return view_centre_; }
  // The camera cell whose view has `table_cell` in its middle, or the nearest camera cell to
  // that: where to go to look at it.
  int toSee(Cell2 table_cell) const;
  // The cell `action` leads to from `from` into *to; false (and *error says why) for an
  // unknown action or a move off these cells. What every world refuses in the same words.
  bool move(Cell2 from, int action, Cell2* to, std::string* error) const;
  bool hasMargin() const { return x0_ != 0 || y0_ != 0 || layout_.width != grid_.width ||
                                  layout_.height != grid_.height; }
  // "x 0..19, y 0..19", the cells' ranges.
  std::string describe() const;
  friend bool operator==(const CameraCells& a, const CameraCells& b) {
    return a.grid_ == b.grid_ && a.layout_ == b.layout_ && a.x0_ == b.x0_ && a.y0_ == b.y0_ &&
           a.view_centre_ == b.view_centre_;
  }

 private:
  Cell2 local(Cell2 c) const { return {c.x - x0_, c.y - y0_}; }
  GridSpec grid_, layout_;
  int x0_ = 0, y0_ = 0;
  Cell2 view_centre_;
  GridMoves moves_;
};

}  // namespace ape
