// Objects made of unit cubes, defined by a glyph, and their orientations (doc/design.md section 2).
#pragma once

#include <string>
#include <vector>

#include "active_pose_estimation/core/grid.h"

namespace ape {

enum class Placement {
  kFlat,     // glyph in the table plane, one level high
  kUpright,  // glyph in a vertical plane, one cube thick, bottom row on the table
};

const char* toString(Placement p);
// Parses "flat" or "upright"; throws std::invalid_argument otherwise.
Placement placementFromString(const std::string& s);

// Which placements a pose space admits.
enum class PlacementSet { kFlat, kUpright, kAny };
PlacementSet placementSetFromString(const std::string& s);  // "flat", "upright", "any"
const char* toString(PlacementSet p);

// One orientation of an object: a placement and a yaw of k * 90 deg about the table's z.
// Its cells are normalised so that the minimum x, y and z are 0.
struct Orientation {
  Placement placement = Placement::kFlat;
  int yaw_quarter_turns = 0;  // 0..3
  std::vector<Cell3> cells;   // sorted
  Cell3 extent;               // max x, y, z + 1
  // Index into the object's orientation list: 0..3 flat yaws, 4..7 upright yaws.
  int index() const { return (placement == Placement::kFlat ? 0 : 4) + yaw_quarter_turns; }
};

// A face-connected set of unit cubes given as a glyph: rows of '#' and '.', first row on top.
class Shape {
 public:
  static constexpr int kMaxGlyphSize = 5;
  static constexpr int kNumOrientations = 8;

  // Throws std::invalid_argument when the glyph is empty, has other characters, rows of
  // different length, is larger than 5 x 5, or is not face-connected.
  Shape(std::string name, std::vector<std::string> glyph);

  const std::string& name() const { return name_; }
  const std::vector<std::string>& glyph() const { return glyph_; }
  int numCubes() const { return static_cast<int>(glyph_cells_.size()); }
  // The glyph's cells as (column, row-from-bottom).
  const std::vector<Cell2>& glyphCells() const { return glyph_cells_; }

  // The orientation with the given index (0..3 flat yaws, 4..7 upright yaws).
  const Orientation& orientation(int index) const { return orientations_[index]; }
  // The orientation indices a placement set admits.
  static std::vector<int> orientationIndices(PlacementSet set);
  // The same without the orientations that occupy the same cubes as an earlier one (a
  // symmetric glyph: an O turned by 180 deg, an upright I turned by 90): one pose per set of
  // voxels. The pose spaces and random scenes use these.
  std::vector<int> distinctOrientations(PlacementSet set) const;
  // The first orientation with the same cubes as `index` (itself when it is the first).
  int canonicalOrientation(int index) const { return canonical_[index]; }

 private:
  std::string name_;
  std::vector<std::string> glyph_;
  std::vector<Cell2> glyph_cells_;
  std::vector<Orientation> orientations_;
  int canonical_[kNumOrientations];
};

// Rotates cells by k quarter turns about z and normalises them to a zero minimum.
std::vector<Cell3> rotateYaw(const std::vector<Cell3>& cells, int quarter_turns);
// True when the cells are face-connected (6-neighbourhood).
bool isFaceConnected(const std::vector<Cell3>& cells);

}  // namespace ape
