// Scenes: the target object and its pose, distractors, obstacles, the start cell (doc/design.md
// section 2).
//
//   grid: {width: 20, height: 20, levels: 5, cell_size_m: 0.02}   # optional
//   seed: 7
//   target: {object: L, placement: flat, x: 4, y: 9, yaw_deg: 90}  # or {object: L, random: true}
//   distractors:
//     - {object: T, x: 12, y: 3, yaw_deg: 0, placement: flat}      # or {object: T, random: true}
//     - {object: U, cx: 6.3, cy: 14.8, yaw_deg: 27.5}              # off the grid
//     - {object: I, random: true, colour: target}                  # the target's colour
//   obstacles: [[10, 10], [10, 11]]                                # cells, known and blocked
//   agent_start: [0, 0]
//
// `random: true` draws the placement (unless given), the yaw and the anchor from the seed;
// `continuous: true` beside it draws an off-grid pose. `x`, `y` (the anchor) with a yaw of
// 0, 90, 180 or 270 place an object on the grid; `cx`, `cy` (its centre in cells) with any
// yaw place it off the grid (doc/design.md section 2). A distractor's `colour` names one of
// distractorColourNames() or `target`: the target's colour (a same-coloured distractor,
// told apart by its shape; doc/design.md section 2); without it the distractors take the
// names in turn.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "active_pose_estimation/core/grid.h"
#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/rng.h"

namespace ape {

// A pose off the grid: the object rests as its placement says (flat or upright), turned by
// yaw_rad about the vertical through its centre, which lies at (cx, cy) in cells of the table
// frame. The centre is that of its cubes' bounding box at yaw 0.
struct OffGridPose {
  double cx = 0.0;  // cells
  double cy = 0.0;
  double yaw_rad = 0.0;  // about the table's z, counter-clockwise; yaw 0 is orientation 0 (4)
};

// An object at a pose: anchor cell (the minimum corner of its oriented cells) and orientation,
// and, for a truth placed off the grid, its continuous pose. The hypotheses of the models are
// all on the grid.
struct PlacedObject {
  std::string object;
  int orientation = 0;  // Shape::orientation index: 0..3 flat yaws, 4..7 upright yaws
  Cell2 anchor;
  // Set for an object off the grid. Then `orientation` is its placement's at the nearest
  // quarter turn and `anchor` puts that orientation's box nearest the centre (the nearest
  // grid pose, for the logs); the cells below are those it covers.
  std::optional<OffGridPose> off_grid;
  // A distractor's colour: one of distractorColourNames(), kTargetColour, or empty (the
  // scene's i-th distractor takes name i modulo their number). The target's is empty.
  std::string colour;

  // Whether it shows the target's colour (a same-coloured distractor).
  bool targetColoured() const { return colour == kTargetColour; }
  static constexpr const char* kTargetColour = "target";

  // The voxels it occupies: on the grid its cubes; off the grid, of each level, the cells
  // whose area its cubes cover at least half of (the cell truth of the worlds).
  std::vector<Cell3> voxels(const ObjectLibrary& lib) const;
  // Its footprint seen from above: the cells under any of its voxels, sorted by index.
  std::vector<Cell2> footprint(const ObjectLibrary& lib) const;
  // The cells its cubes cover any part of, sorted by index (on the grid: the footprint). Two
  // objects of a scene, or an object and an obstacle, never share one.
  std::vector<Cell2> touchedCells(const ObjectLibrary& lib) const;
  // The object frame in the table frame: glyph column u along x, glyph row v (from the
  // bottom) along y (flat) or z (upright), then the yaw; the origin where the glyph's cell
  // (0, 0) corner lands. In cells, or in metres for a cell size (perception::objectPose).
  Eigen::Isometry3d frame(const ObjectLibrary& lib, double cell_size_m = 1.0) const;
  // The centres of its cubes in the table frame, in cells; every cube is turned by
  // cubeYawRad() about its vertical axis.
  std::vector<Eigen::Vector3d> cubeCentres(const ObjectLibrary& lib) const;
  double cubeYawRad() const { return off_grid ? off_grid->yaw_rad : 0.0; }
  // Whether all its cubes lie within the grid's area and levels (to 1e-9 cell).
  bool withinGrid(const ObjectLibrary& lib, const GridSpec& grid) const;
};

// The object off the grid at `pose` with the placement of `orientation` (its quarter turn is
// replaced by the nearest one of the yaw). Throws std::invalid_argument for a non-finite pose
// or an unknown object.
PlacedObject placeOffGrid(const std::string& object, Placement placement, const OffGridPose& pose,
                          const ObjectLibrary& lib);

// The error of an estimated object frame (metres, table frame) against the truth, on or off
// the grid: the distance between the estimated and the true centroid of the cubes (m) and the
// rotation between the frames (rad), the rotation minimised over the object's symmetric
// frames (a symmetric letter has several object frames for one set of cubes).
struct PoseError {
  double translation_m = 0.0;
  double rotation_rad = 0.0;
};
PoseError poseError(const Eigen::Isometry3d& estimate, const PlacedObject& truth,
                    const ObjectLibrary& lib, double cell_size_m);

// The distractors' colour names, in the order a scene's distractors take them when they name
// none (the sim renders each: sim/scene_world.h).
const std::vector<std::string>& distractorColourNames();

// Whether two shapes are one: some orientation of `a` occupies the cubes of `b`'s first.
bool sameShape(const Shape& a, const Shape& b);

// Whether two sets of cells are apart: no cell of one touches a cell of the other, not even at
// a corner (at least one free cell between them in every direction).
bool cellsApart(const std::vector<Cell2>& a, const std::vector<Cell2>& b);

struct Scene {
  GridSpec grid;
  PlacedObject target;
  std::vector<PlacedObject> distractors;
  std::vector<Cell2> obstacles;
  Cell2 agent_start;
  uint64_t seed = 0;

  // Throws std::invalid_argument naming the field: objects off the grid or overlapping,
  // obstacles under objects or off the grid, unknown letters or colours, start off the grid,
  // a same-coloured distractor of the target's shape or touching another object of the
  // target's colour (touching cubes of one colour look like one object).
  void validate(const ObjectLibrary& lib) const;

  // The true voxel labels as a camera's colours show them: kObject for the target and the
  // same-coloured distractors, kOtherObject for the other distractors, kBlocked for obstacles
  // (every level of the cell), kEmpty elsewhere. Which object is the target is `target`'s.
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
  // Their colours (PlacedObject::colour), one per distractor_objects entry or none (all take
  // the names in turn). A kTargetColour one is drawn apart from every object of that colour.
  std::vector<std::string> distractor_colours;
  int num_obstacles = 0;
  // Tall things next to the target that hide parts of it from some views: each is, at random,
  // an obstacle column (as tall as the voxel levels) or an upright distractor (a random object
  // of the library) within two cells of the target's footprint.
  int num_occluders = 0;
  // Objects off the grid: the target, the distractors and the occluding objects take a
  // centre and a yaw drawn uniformly where they lie wholly within the grid (obstacles stay
  // whole cells).
  bool continuous = false;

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

// Draws a random non-overlapping pose for `object` given the occupied cells (and, when
// `accept` is given, one it accepts), uniformly over enumeratePlacements; false if none. The
// draw sets *out's pose; its colour stays (so in randomOffGridPlacement).
bool randomPlacement(const Shape& shape, PlacementSet placement, const GridSpec& grid,
                     const std::vector<bool>& occupied, Rng& rng, PlacedObject* out,
                     const std::function<bool(const PlacedObject&)>& accept = {});
// The same off the grid: a placement of the set (flat or upright, even odds under kAny), a
// yaw uniform in [0, 2 pi) and a centre uniform over the grid, drawn until the object lies
// within the grid and touches no occupied cell (and, when `accept` is given, it accepts);
// false after `tries` draws.
bool randomOffGridPlacement(const Shape& shape, PlacementSet placement, const GridSpec& grid,
                            const std::vector<bool>& occupied, Rng& rng, const ObjectLibrary& lib,
                            PlacedObject* out, int tries = 2000,
                            const std::function<bool(const PlacedObject&)>& accept = {});

}  // namespace ape
