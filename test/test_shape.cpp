// Glyph parsing and orientations (doc/design.md section 2).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "active_pose_estimation/core/object_library.h"

namespace ape {
namespace {

std::set<std::vector<Cell3>> cellSets(const Shape& s, PlacementSet p) {
  std::set<std::vector<Cell3>> out;
  for (int o : Shape::orientationIndices(p)) out.insert(s.orientation(o).cells);
  return out;
}

TEST(Shape, ParsesGlyphFirstRowOnTop) {
  const Shape l("L", {"#.", "#.", "##"});
  EXPECT_EQ(l.numCubes(), 4);
  // Row-from-bottom coordinates: the foot "##" is row 0.
  const auto& g = l.glyphCells();
  EXPECT_NE(std::find(g.begin(), g.end(), Cell2{1, 0}), g.end());
  EXPECT_NE(std::find(g.begin(), g.end(), Cell2{0, 2}), g.end());
  EXPECT_EQ(std::find(g.begin(), g.end(), Cell2{1, 2}), g.end());
}

TEST(Shape, EightOrientationsFaceConnectedAndNormalised) {
  const Shape t("T", {"###", ".#.", ".#."});
  for (int o = 0; o < Shape::kNumOrientations; ++o) {
    const Orientation& ori = t.orientation(o);
    EXPECT_EQ(ori.index(), o);
    EXPECT_EQ(static_cast<int>(ori.cells.size()), 5);
    EXPECT_TRUE(isFaceConnected(ori.cells));
    int mx = 99, my = 99, mz = 99;
    for (const auto& c : ori.cells) mx = std::min(mx, c.x), my = std::min(my, c.y), mz = std::min(mz, c.z);
    EXPECT_EQ(mx, 0);
    EXPECT_EQ(my, 0);
    EXPECT_EQ(mz, 0);
    if (ori.placement == Placement::kFlat) EXPECT_EQ(ori.extent.z, 1);
    else EXPECT_EQ(ori.extent.z, 3);  // upright T stands three cubes tall
  }
}

TEST(Shape, DistinctOrientationCounts) {
  // Flat yaws: L and T have 4 distinct ones, I and Z 2, O 1.
  EXPECT_EQ(cellSets(Shape("L", {"#.", "#.", "##"}), PlacementSet::kFlat).size(), 4u);
  EXPECT_EQ(cellSets(Shape("T", {"###", ".#.", ".#."}), PlacementSet::kFlat).size(), 4u);
  EXPECT_EQ(cellSets(Shape("I", {"#", "#", "#"}), PlacementSet::kFlat).size(), 2u);
  EXPECT_EQ(cellSets(Shape("Z", {"##.", ".#.", ".##"}), PlacementSet::kFlat).size(), 2u);
  EXPECT_EQ(cellSets(Shape("O", {"##", "##"}), PlacementSet::kFlat).size(), 1u);
  // Upright: an upright O is 2 wide and 2 tall, in two vertical planes.
  EXPECT_EQ(cellSets(Shape("O", {"##", "##"}), PlacementSet::kUpright).size(), 2u);
}

TEST(Shape, MirroredLettersDiffer) {
  const Shape z("Z", {"##.", ".#.", ".##"});
  const Shape s("S", {".##", ".#.", "##."});
  const auto zs = cellSets(z, PlacementSet::kFlat), ss = cellSets(s, PlacementSet::kFlat);
  for (const auto& c : zs) EXPECT_EQ(ss.count(c), 0u) << "a flat Z must never look like an S";
  const Shape l("L", {"#.", "#.", "##"});
  const Shape j("J", {".#", ".#", "##"});
  for (const auto& c : cellSets(l, PlacementSet::kFlat))
    EXPECT_EQ(cellSets(j, PlacementSet::kFlat).count(c), 0u);
}

TEST(Shape, RejectsMalformedGlyphs) {
  EXPECT_THROW(Shape("X", {}), std::invalid_argument);
  EXPECT_THROW(Shape("X", {"#.", "#"}), std::invalid_argument);         // ragged
  EXPECT_THROW(Shape("X", {"#x"}), std::invalid_argument);              // bad character
  EXPECT_THROW(Shape("X", {"#.", ".#"}), std::invalid_argument);        // diagonal only
  EXPECT_THROW(Shape("X", {"...."}), std::invalid_argument);            // no cube
  EXPECT_THROW(Shape("X", {"######"}), std::invalid_argument);          // wider than 5
  EXPECT_NO_THROW(Shape("X", {"#####", "#...#", "#...#", "#...#", "#####"}));
}

TEST(ObjectLibrary, LoadsUserLettersAndNamesBadFields) {
  const auto lib = ObjectLibrary::loadString(
      "objects:\n  - {name: F, glyph: ['###', '#..', '##.', '#..']}\n");
  EXPECT_EQ(lib.get("F").numCubes(), 7);
  EXPECT_THROW(lib.get("Q"), std::invalid_argument);
  try {
    ObjectLibrary::loadString("objects:\n  - {name: A, glyph: ['#']}\n  - {name: B, glyph: ['#.', '.#']}\n");
    FAIL() << "a disconnected glyph must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("objects[1]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ObjectLibrary::loadString("objects: [{name: A, glyph: ['#'], colour: red}]"),
               std::runtime_error);
  EXPECT_THROW(ObjectLibrary::loadString("objects: [{name: A, glyph: ['#']"), std::runtime_error);
}

}  // namespace
}  // namespace ape
