#include "active_pose_estimation/search/pose_space.h"

#include <algorithm>
#include <stdexcept>

namespace ape {

PoseSpace::PoseSpace(const Shape& shape, PlacementSet placement, const GridSpec& grid,
                     const std::vector<Cell2>& blocked_cells) {
  if (grid.numCells() > CellMask::kCapacity)
    throw std::invalid_argument("pose space: the grid has more cells than a CellMask holds");
  for (int o = 0; o < Shape::kNumOrientations; ++o) {
    const Orientation& ori = shape.orientation(o);
    orientation_cells_.push_back(ori.cells);
    std::vector<Cell2> fp;
    for (const Cell3& c : ori.cells)
      if (std::find(fp.begin(), fp.end(), Cell2{c.x, c.y}) == fp.end())
        fp.push_back(Cell2{c.x, c.y});
    if (fp.size() > 32)
      throw std::invalid_argument("pose space: object '" + shape.name() +
                                  "' has more than 32 footprint cells");
    orientation_footprint_.push_back(std::move(fp));
    max_extent_ = std::max({max_extent_, ori.extent.x, ori.extent.y});
  }
  for (const PlacedObject& p : enumeratePlacements(shape, placement, grid, blocked_cells)) {
    const Orientation& ori = shape.orientation(p.orientation);
    PoseHypothesis h;
    h.pose = p;
    for (const Cell3& c : ori.cells) {
      const int i = grid.index(Cell2{p.anchor.x + c.x, p.anchor.y + c.y});
      if (!h.footprint.test(i)) h.cells.push_back(i);
      h.footprint.set(i);
    }
    CellMask halo;
    for (int i : h.cells) {
      const Cell2 c = grid.cell2(i);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Cell2 n{c.x + dx, c.y + dy};
          if (grid.contains(n) && !h.footprint.test(grid.index(n))) halo.set(grid.index(n));
        }
    }
    halo_.push_back(halo);
    h.centre =
        grid.index(Cell2{p.anchor.x + (ori.extent.x - 1) / 2, p.anchor.y + (ori.extent.y - 1) / 2});
    poses_.push_back(std::move(h));
  }
  if (poses_.empty())
    throw std::invalid_argument("pose space: object '" + shape.name() +
                                "' fits nowhere on the grid with this placement");
}

}  // namespace ape
