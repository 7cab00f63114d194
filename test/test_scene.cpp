// Scenes: loading, validation naming the bad field, random scenes from seeds.
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace ape
