#include "active_pose_estimation/search/pose_space.h"

#include <stdexcept>

namespace ape {

PoseSpace::PoseSpace(const Shape& shape, PlacementSet placement, const GridSpec& grid,
                     const std::vector<Cell2>& blocked_cells) {
  if (grid.numCells() > CellMask::kCapacity)
    throw std::invalid_argument("pose space: the grid has more cells than a CellMask holds");
  std::vector<bool> blocked(grid.numCells(), false);
  for (const Cell2& c : blocked_cells)
    if (grid.contains(c)) blocked[grid.index(c)] = true;
  for (int o : Shape::orientationIndices(placement)) {
    const Orientation& ori = shape.orientation(o);
    if (ori.extent.z > grid.levels) continue;
    for (int y = 0; y + ori.extent.y <= grid.height; ++y) {
      for (int x = 0; x + ori.extent.x <= grid.width; ++x) {
        PoseHypothesis h;
        h.pose = PlacedObject{shape.name(), o, Cell2{x, y}};
        bool ok = true;
        for (const Cell3& c : ori.cells) {
          const int i = grid.index(Cell2{x + c.x, y + c.y});
          if (blocked[i]) ok = false;
          if (!h.footprint.test(i)) h.cells.push_back(i);
          h.footprint.set(i);
        }
        const Cell2 mid{x + (ori.extent.x - 1) / 2, y + (ori.extent.y - 1) / 2};
        h.centre = grid.index(mid);
        if (ok) poses_.push_back(h);
      }
    }
  }
  if (poses_.empty())
    throw std::invalid_argument("pose space: object '" + shape.name() +
                                "' fits nowhere on the grid with this placement");
}

}  // namespace ape
