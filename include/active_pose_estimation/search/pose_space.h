// The pose hypotheses of one object on a grid: every orientation of an allowed placement at
// every anchor where the object fits and rests on no obstacle (one per set of voxels), with
// the masks the search model needs (the footprint seen from above) and the shape's cubes.
#pragma once

#include <vector>

#include "active_pose_estimation/core/bit_mask.h"
#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/scene.h"

namespace ape {

struct PoseHypothesis {
  PlacedObject pose;
  CellMask footprint;      // 2D cells under the object
  std::vector<int> cells;  // the same cells as linear indices (at most 32: a 5 x 5 glyph)
  int centre = 0;          // linear index of the cell nearest the footprint's centre
};

class PoseSpace {
 public:
  PoseSpace() = default;
  // Throws std::invalid_argument when the grid is larger than a CellMask or nothing fits.
  PoseSpace(const Shape& shape, PlacementSet placement, const GridSpec& grid,
            const std::vector<Cell2>& blocked_cells);

  int size() const { return static_cast<int>(poses_.size()); }
  const PoseHypothesis& operator[](int i) const { return poses_[i]; }
  const std::vector<PoseHypothesis>& poses() const { return poses_; }
  // The grid cells that touch hypothesis i's footprint (a corner counts), not in it: where
  // another object of the target's colour cannot be (ErrorModel::same_colour_distractors).
  // Kept apart from PoseHypothesis, which every belief update reads for each hypothesis.
  const CellMask& halo(int i) const { return halo_[i]; }
  // The cubes of the shape's orientation o, relative to the anchor (Orientation::cells).
  const std::vector<Cell3>& orientationCells(int o) const { return orientation_cells_[o]; }
  // Its footprint cells relative to the anchor, in the order of PoseHypothesis::cells.
  const std::vector<Cell2>& orientationFootprint(int o) const { return orientation_footprint_[o]; }
  // The largest extent of any orientation along x or y, in cells.
  int maxExtent() const { return max_extent_; }

 private:
  std::vector<PoseHypothesis> poses_;
  std::vector<CellMask> halo_;
  std::vector<std::vector<Cell3>> orientation_cells_;
  std::vector<std::vector<Cell2>> orientation_footprint_;
  int max_extent_ = 1;
};

}  // namespace ape
