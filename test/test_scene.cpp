// Scenes: loading, validation naming the bad field, random scenes from seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "active_pose_estimation/core/scene.h"

namespace ape {
namespace {

ObjectLibrary lib() {
  return ObjectLibrary::loadString(
      "objects:\n"
      "  - {name: L, glyph: ['#.', '#.', '##']}\n"
      "  - {name: T, glyph: ['###', '.#.', '.#.']}\n");
}

std::string errorOf(const std::string& yaml) {
  try {
    loadSceneString(yaml, lib());
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, LoadsAndBuildsGroundTruth) {
  const Scene s = loadSceneString(
      "target: {object: L, placement: flat, x: 3, y: 4, yaw_deg: 0}\n"
      "distractors: [{object: T, placement: upright, x: 10, y: 10, yaw_deg: 90}]\n"
      "obstacles: [[0, 19]]\nagent_start: [5, 5]\nseed: 3\n",
      lib());
  EXPECT_EQ(s.agent_start, (Cell2{5, 5}));
  const auto t = s.target.footprint(lib());
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0], (Cell2{3, 4}));
  EXPECT_EQ(t[1], (Cell2{4, 4}));
  const Grid3D g3 = s.groundTruth3D(lib());
  EXPECT_EQ(g3.count(CellValue::kObject), 4);
  EXPECT_EQ(g3.count(CellValue::kOtherObject), 5);
  EXPECT_EQ(g3.count(CellValue::kBlocked), 5);  // an obstacle column over 5 levels
  const Grid2D g2 = s.groundTruth2D(lib());
  EXPECT_EQ(g2.count(CellValue::kObject), 4);
  EXPECT_EQ(g2.count(CellValue::kOtherObject), 3);  // an upright T seen from above: its bar
}

TEST(Scene, RefusesBadScenesNamingTheField) {
  EXPECT_NE(errorOf("target: {object: Q, x: 1, y: 1}\n").find("target.object"), std::string::npos);
  EXPECT_NE(errorOf("target: {object: L, x: 19, y: 1}\n").find("leaves the grid"), std::string::npos);
  EXPECT_NE(errorOf("target: {object: L, x: 1, y: 1}\ndistractors: [{object: T, x: 1, y: 1}]\n")
                .find("distractors[0]"),
            std::string::npos);
  EXPECT_NE(errorOf("target: {object: L, x: 1, y: 1, yaw_deg: 45}\n").find("target.yaw_deg"),
            std::string::npos);
  EXPECT_NE(errorOf("target: {object: L, x: 1, y: 1}\nagent_start: [30, 0]\n").find("agent_start"),
            std::string::npos);
  EXPECT_NE(errorOf("target: {object: L, x: 1, y: 1}\nobstacles: [[1, 1]]\n").find("obstacles[0]"),
            std::string::npos);
  EXPECT_NE(errorOf("target: {object: L, x: 1, y: 1}\ncolour: red\n").find("colour"), std::string::npos);
  EXPECT_NE(errorOf("target: {object: L, x: 1").find("invalid YAML"), std::string::npos);
  EXPECT_NE(errorOf("seed: 1\n").find("target"), std::string::npos);
  EXPECT_NE(errorOf("grid: {width: 0}\ntarget: {object: L, x: 1, y: 1}\n").find("grid"),
            std::string::npos);
}

TEST(Scene, RandomScenesAreValidAndRepeatable) {
  RandomSceneSpec spec;
  spec.object = "L";
  spec.placement = PlacementSet::kAny;
  spec.distractor_objects = {"T", "T"};
  spec.num_obstacles = 3;
  bool saw_upright = false, saw_flat = false;
  for (uint64_t seed = 0; seed < 50; ++seed) {
    const Scene a = randomScene(spec, lib(), seed);
    const Scene b = randomScene(spec, lib(), seed);
    EXPECT_NO_THROW(a.validate(lib()));
    EXPECT_EQ(a.target.anchor, b.target.anchor);
    EXPECT_EQ(a.target.orientation, b.target.orientation);
    (a.target.orientation < 4 ? saw_flat : saw_upright) = true;
  }
  EXPECT_TRUE(saw_flat && saw_upright);
  const Scene r = loadSceneString("seed: 9\ntarget: {object: T, random: true, placement: upright}\n", lib());
  EXPECT_GE(r.target.orientation, 4);
}

// Off the grid: a pose on the grid written as a centre and a quarter turn is that pose.
TEST(OffGrid, AGridPoseGivenAsCentreAndQuarterTurnIsTheSamePose) {
  const ObjectLibrary l = lib();
  for (int o = 0; o < Shape::kNumOrientations; ++o) {
    const PlacedObject grid{"L", o, Cell2{6, 3}, std::nullopt};
    const Orientation& ori = l.get("L").orientation(o);
    const PlacedObject off = placeOffGrid(
        "L", ori.placement,
        OffGridPose{6 + 0.5 * ori.extent.x, 3 + 0.5 * ori.extent.y,
                    ori.yaw_quarter_turns * M_PI / 2},
        l);
    EXPECT_EQ(off.orientation, o);
    EXPECT_EQ(off.anchor, grid.anchor);
    EXPECT_EQ(off.voxels(l), grid.voxels(l)) << "orientation " << o;
    EXPECT_EQ(off.touchedCells(l), grid.footprint(l));
    EXPECT_TRUE(off.frame(l).isApprox(grid.frame(l), 1e-12)) << "orientation " << o;
  }
}

// Half a cell off and turned 30 deg: the cells are those its cubes cover at least half of,
// every cube lies at the pose's distance from the centre, and the touched cells hold them all.
TEST(OffGrid, TheCellsOfATurnedObjectAreThoseItCoversAtLeastHalfOf) {
  const ObjectLibrary l = lib();
  const OffGridPose pose{8.5, 7.0, 30.0 * M_PI / 180.0};
  const PlacedObject p = placeOffGrid("T", Placement::kFlat, pose, l);
  EXPECT_EQ(p.orientation, 0);  // the nearest quarter turn
  const std::vector<Eigen::Vector3d> cubes = p.cubeCentres(l);
  ASSERT_EQ(cubes.size(), 5u);
  // T's glyph box is 3 x 3 with its centre at (1.5, 1.5); the top bar's middle cube (1.5, 2.5)
  // lies one cell from it along the glyph's y, turned by 30 deg.
  bool found_top = false;
  for (const Eigen::Vector3d& c : cubes)
    found_top = found_top || (c - Eigen::Vector3d(8.5 - std::sin(pose.yaw_rad),
                                                  7.0 + std::cos(pose.yaw_rad), 0.5))
                                     .norm() < 1e-12;
  EXPECT_TRUE(found_top);
  const std::vector<Cell3> voxels = p.voxels(l);
  EXPECT_GE(voxels.size(), 3u);
  EXPECT_LE(voxels.size(), 7u);
  for (const Cell3& v : voxels) EXPECT_EQ(v.z, 0);
  const std::vector<Cell2> touched = p.touchedCells(l);
  for (const Cell2& c : p.footprint(l))
    EXPECT_NE(std::find(touched.begin(), touched.end(), c), touched.end());
  for (const Eigen::Vector3d& c : cubes) {
    const Cell2 cell{static_cast<int>(std::floor(c.x())), static_cast<int>(std::floor(c.y()))};
    EXPECT_NE(std::find(touched.begin(), touched.end(), cell), touched.end());
  }
  EXPECT_GT(touched.size(), voxels.size());
  // The centre cube (8.5, 6.0) turned by 30 deg still covers most of its cell (8, 6).
  EXPECT_NE(std::find(voxels.begin(), voxels.end(), Cell3{8, 6, 0}), voxels.end());
}

TEST(OffGrid, ScenesPlaceObjectsAnywhereAndRefuseWhatLeavesTheGrid) {
  const ObjectLibrary l = lib();
  const Scene s = loadSceneString(
      "target: {object: L, cx: 5.3, cy: 6.8, yaw_deg: 27.5}\n"
      "distractors: [{object: T, placement: upright, cx: 14.2, cy: 12.6, yaw_deg: -100}]\n",
      l);
  ASSERT_TRUE(s.target.off_grid.has_value());
  EXPECT_DOUBLE_EQ(s.target.off_grid->cx, 5.3);
  EXPECT_NEAR(s.target.off_grid->yaw_rad, 27.5 * M_PI / 180.0, 1e-12);
  EXPECT_EQ(s.distractors[0].orientation, 4 + 3);  // -100 deg: nearest -90 = 270
  EXPECT_EQ(s.groundTruth3D(l).count(CellValue::kObject),
            static_cast<int>(s.target.voxels(l).size()));
  EXPECT_NE(errorOf("target: {object: L, cx: 0.9, cy: 5, yaw_deg: 10}\n").find("leaves the grid"),
            std::string::npos);
  EXPECT_NE(errorOf("target: {object: L, x: 1, y: 1, cx: 2, cy: 2}\n").find("not both"),
            std::string::npos);
  EXPECT_NE(errorOf("target: {object: L, cx: 5}\n").find("cx and cy"), std::string::npos);
  EXPECT_NE(errorOf("target: {object: L, cx: .nan, cy: 5}\n").find("finite"), std::string::npos);
  EXPECT_NE(errorOf("target: {object: L, cx: 1e300, cy: 5}\n").find("target"), std::string::npos);
  EXPECT_NE(errorOf("target: {object: L, cx: 3e4, cy: -2e4, yaw_deg: 10}\n")
                .find("leaves the grid"),
            std::string::npos);
  EXPECT_NE(errorOf("target: {object: L, cx: 5, cy: 5, yaw_deg: .inf}\n").find("yaw_deg"),
            std::string::npos);
  EXPECT_NE(errorOf("target: {object: L, cx: 5, cy: 5, continuous: true}\n").find("continuous"),
            std::string::npos);
  // Two objects 4 mm apart whose cubes reach into one cell overlap: a cell is one object's.
  EXPECT_NE(errorOf("target: {object: L, cx: 5.5, cy: 5, yaw_deg: 0}\n"
                    "distractors: [{object: L, cx: 7.7, cy: 5, yaw_deg: 0}]\n")
                .find("overlaps"),
            std::string::npos);
}

TEST(OffGrid, RandomContinuousScenesLieWithinTheGridAndNeverTouch) {
  const ObjectLibrary l = lib();
  RandomSceneSpec spec;
  spec.object = "L";
  spec.placement = PlacementSet::kAny;
  spec.distractor_objects = {"T", "T"};
  spec.num_obstacles = 3;
  spec.num_occluders = 2;
  spec.continuous = true;
  int turned = 0, upright = 0;
  for (uint64_t seed = 0; seed < 40; ++seed) {
    const Scene a = randomScene(spec, l, seed);
    EXPECT_NO_THROW(a.validate(l));
    ASSERT_TRUE(a.target.off_grid.has_value());
    EXPECT_TRUE(a.target.withinGrid(l, a.grid));
    const double quarter = a.target.off_grid->yaw_rad / (M_PI / 2);
    turned += std::abs(quarter - std::round(quarter)) > 0.05;
    upright += a.target.orientation >= 4;
    const Scene b = randomScene(spec, l, seed);
    EXPECT_EQ(a.target.off_grid->cx, b.target.off_grid->cx);
    EXPECT_EQ(a.target.off_grid->yaw_rad, b.target.off_grid->yaw_rad);
    for (const PlacedObject& d : a.distractors) EXPECT_TRUE(d.off_grid.has_value());
  }
  EXPECT_GT(turned, 30);
  EXPECT_GT(upright, 5);
  EXPECT_LT(upright, 35);
}

// Same-coloured distractors: colour names, the target's colour, the rules that keep them a
// distinct object of another shape.
TEST(SameColour, ADistractorNamesItsColourAndShowsAsTheTargetsClass) {
  const Scene s = loadSceneString(
      "target: {object: L, placement: flat, x: 3, y: 4, yaw_deg: 0}\n"
      "distractors:\n"
      "  - {object: T, placement: flat, x: 10, y: 10, yaw_deg: 0, colour: target}\n"
      "  - {object: T, placement: flat, x: 14, y: 2, yaw_deg: 0, colour: green}\n",
      lib());
  ASSERT_EQ(s.distractors.size(), 2u);
  EXPECT_TRUE(s.distractors[0].targetColoured());
  EXPECT_FALSE(s.distractors[1].targetColoured());
  EXPECT_EQ(s.distractors[1].colour, "green");
  // As a camera's colours show them: the target's 4 cubes and the same-coloured T's 5 are the
  // target's class, the green T's the other objects'.
  const Grid3D g3 = s.groundTruth3D(lib());
  EXPECT_EQ(g3.count(CellValue::kObject), 4 + 5);
  EXPECT_EQ(g3.count(CellValue::kOtherObject), 5);
  EXPECT_EQ(g3.at(Cell3{11, 11, 0}), CellValue::kObject);
  EXPECT_EQ(g3.at(Cell3{15, 3, 0}), CellValue::kOtherObject);
}

TEST(SameColour, ScenesRefuseATwinATouchAndAnUnknownColourNamingTheField) {
  const ObjectLibrary twins = ObjectLibrary::loadString(
      "objects:\n"
      "  - {name: L, glyph: ['#.', '#.', '##']}\n"
      "  - {name: J, glyph: ['.#', '.#', '##']}\n"   // the L's mirror: another shape
      "  - {name: L2, glyph: ['###', '#..']}\n");   // the L turned: the same shape
  auto error = [&](const std::string& d) {
    try {
      loadSceneString("target: {object: L, placement: flat, x: 3, y: 4, yaw_deg: 0}\n"
                      "distractors: [" + d + "]\n",
                      twins);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("{object: J, placement: flat, x: 10, y: 10, yaw_deg: 0, colour: target}"), "");
  EXPECT_NE(error("{object: L2, placement: flat, x: 10, y: 10, yaw_deg: 0, colour: target}")
                .find("distractors[0].colour: a distractor of the target's colour needs another "
                      "shape"),
            std::string::npos);
  // The L holds (3, 4), (4, 4), (3, 5), (3, 6). A J at x 6 leaves column 5 free; one at x 5
  // touches the L's (4, 4) with its (5, 4); one at (4, 7) meets the L's (3, 6) at a corner.
  EXPECT_EQ(error("{object: J, placement: flat, x: 6, y: 4, yaw_deg: 0, colour: target}"), "");
  for (const char* at : {"x: 5, y: 4", "x: 4, y: 7"})
    EXPECT_NE(error(std::string("{object: J, placement: flat, ") + at +
                    ", yaw_deg: 0, colour: target}")
                  .find("distractors[0]: touches another object of the target's colour"),
              std::string::npos)
        << at;
  // Of another colour, touching is fine (cubes of two colours are two objects).
  EXPECT_EQ(error("{object: J, placement: flat, x: 4, y: 7, yaw_deg: 0}"), "");
  EXPECT_NE(error("{object: J, placement: flat, x: 10, y: 10, yaw_deg: 0, colour: pink}")
                .find("distractors[0].colour: unknown colour 'pink'"),
            std::string::npos);
  EXPECT_NE(error("{object: J, placement: flat, x: 10, y: 10, yaw_deg: 0, colour: 7}")
                .find("unknown colour"),
            std::string::npos);
  EXPECT_NE(errorOf("target: {object: L, x: 3, y: 4, yaw_deg: 0, colour: target}\n")
                .find("target.colour"),
            std::string::npos);
}

TEST(SameColour, RandomDistractorsOfTheTargetsColourAreDrawnApart) {
  const ObjectLibrary l = lib();
  RandomSceneSpec spec;
  spec.object = "L";
  spec.placement = PlacementSet::kAny;
  spec.distractor_objects = {"T", "T", "T"};
  spec.distractor_colours = {PlacedObject::kTargetColour, PlacedObject::kTargetColour, ""};
  for (uint64_t seed = 0; seed < 40; ++seed) {
    const Scene a = randomScene(spec, l, seed);
    ASSERT_EQ(a.distractors.size(), 3u);
    EXPECT_TRUE(a.distractors[0].targetColoured());
    EXPECT_TRUE(a.distractors[1].targetColoured());
    EXPECT_FALSE(a.distractors[2].targetColoured());
    EXPECT_TRUE(cellsApart(a.target.touchedCells(l), a.distractors[0].touchedCells(l)));
    EXPECT_TRUE(cellsApart(a.target.touchedCells(l), a.distractors[1].touchedCells(l)));
    EXPECT_TRUE(cellsApart(a.distractors[0].touchedCells(l), a.distractors[1].touchedCells(l)));
  }
  spec.continuous = true;  // off the grid too
  for (uint64_t seed = 0; seed < 10; ++seed) EXPECT_NO_THROW(randomScene(spec, l, seed));
  spec.distractor_colours = {PlacedObject::kTargetColour};  // one colour for three
  EXPECT_THROW(randomScene(spec, l, 1), std::invalid_argument);
}

}  // namespace
}  // namespace ape
