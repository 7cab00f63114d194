// Scenes: the target object and its pose, distractors, obstacles, the start cell (doc/design.md section 2).
//
//   grid: {width: 20, height: 20, levels: 5, cell_size_m: 0.02}   # optional
//   seed: 7
//   target: {object: L, placement: flat, x: 4, y: 9, yaw: 1}       # or {object: L, random: true}
//   distractors:
//     - {object: T, x: 12, y: 3, yaw: 0, placement: flat}          # or {object: T, random: true}
//   obstacles: [[10, 10], [10, 11]]                                # cells, known and blocked
//   agent_start: [0, 0]
//
// `random: true` draws the placement (unless given), the yaw and the anchor from the seed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "active_pose_estimation/core/grid.h"
#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/rng.h"

namespace ape {

// An object at a pose: anchor cell (the minimum corner of its oriented cells) and orientation.
struct PlacedObject {
  std::string object;
  int orientation = 0;  // Shape::orientation index: 0..3 flat yaws, 4..7 upright yaws
  Cell2 anchor;

  // The voxels it occupies.
  std::vector<Cell3> voxels(const ObjectLibrary& lib) const;
  // Its footprint seen from above: the cells under any of its voxels, sorted by index.
  std::vector<Cell2> footprint(const ObjectLibrary& lib) const;
};

struct Scene {
  GridSpec grid;
  PlacedObject target;
  std::vector<PlacedObject> distractors;
  std::vector<Cell2> obstacles;
  Cell2 agent_start;
  uint64_t seed = 0;

  // Throws std::invalid_argument naming the field: objects off the grid or overlapping,
  // obstacles under objects or off the grid, unknown letters, start off the grid.
  void validate(const ObjectLibrary& lib) const;

  // The true voxel labels: kObject for the target, kOtherObject for distractors, kBlocked for
  // obstacles (every level of the cell), kEmpty elsewhere.
  Grid3D groundTruth3D(const ObjectLibrary& lib) const;
  // The true map seen from above: the highest voxel label of each column.
  Grid2D groundTruth2D(const ObjectLibrary& lib) const;
};

// Loads and validates a scene; throws std::runtime_error "<file>: <field>: <problem>".
Scene loadSceneFile(const std::string& path, const ObjectLibrary& lib);
Scene loadSceneString(const std::string& yaml, const ObjectLibrary& lib,
                      const std::string& origin = "<string>");

// What a random scene is drawn from.
struct RandomSceneSpec {
  GridSpec grid;
  std::string object;
  PlacementSet placement = PlacementSet::kFlat;
  std::vector<std::string> distractor_objects;  // one distractor each, random pose
  int num_obstacles = 0;
  // Tall things next to the target that hide parts of it from some views: each is, at random,
  // an obstacle column (as tall as the voxel levels) or an upright distractor (a random object
  // of the library) within two cells of the target's footprint.
  int num_occluders = 0;

  Cell2 agent_start;
};

// Draws a valid random scene (no overlaps) from the seed; throws when nothing fits.
Scene randomScene(const RandomSceneSpec& spec, const ObjectLibrary& lib, uint64_t seed);

// Every pose of `shape` with a placement of `placement` that lies on the grid and covers no
// cell marked in `occupied` (one flag per cell, e.g. obstacles), in a fixed order; one pose
// per set of voxels (Shape::distinctOrientations).
std::vector<PlacedObject> enumeratePlacements(const Shape& shape, PlacementSet placement,
                                              const GridSpec& grid,
                                              const std::vector<bool>& occupied);
// The same with the occupied cells as a list (cells off the grid are ignored).
std::vector<PlacedObject> enumeratePlacements(const Shape& shape, PlacementSet placement,
                                              const GridSpec& grid,
                                              const std::vector<Cell2>& occupied_cells);

// Draws a random non-overlapping pose for `object` given the occupied cells; false if none.
bool randomPlacement(const Shape& shape, PlacementSet placement, const GridSpec& grid,
                     const std::vector<bool>& occupied, Rng& rng, PlacedObject* out);

}  // namespace ape
