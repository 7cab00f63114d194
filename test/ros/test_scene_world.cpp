// Unit tests (no roscore): core Scene -> simulator world, ground truth, scene paths.
#include <algorithm>

#include <gtest/gtest.h>
#include <tf2_eigen/tf2_eigen.h>

#include <cmath>

#include "active_pose_estimation/nodes/conversions.h"
#include "active_pose_estimation/nodes/sim_node.h"
#include "active_pose_estimation/sim/scene_world.h"

namespace {

const std::string kSource = APE_SOURCE_DIR;

ape::ObjectLibrary library() { return ape::ObjectLibrary::loadFile(kSource + "/config/objects.yaml"); }

TEST(SceneWorld, BoxesPerVoxelAndObstacle) {
  const auto lib = library();
  const ape::Scene scene = ape::loadSceneFile(kSource + "/config/scenes/distractors.yaml", lib);
  const ape::sim::WorldDescription w = ape::sim::worldFromScene(scene, lib);
  std::size_t expected = scene.target.voxels(lib).size() + scene.obstacles.size();
  for (const auto& d : scene.distractors) expected += d.voxels(lib).size();
  ASSERT_EQ(w.boxes.size(), expected);
  const ape::sim::SceneColours colours;
  int targets = 0, distractors = 0, obstacles = 0;
  for (const auto& b : w.boxes) {
    if (b.label == ape::sim::kLabelTarget) {
      ++targets;
      EXPECT_TRUE(b.rgb.isApprox(colours.target));
      EXPECT_NEAR(b.half_extents_m.x(), 0.01, 1e-12);
    } else if (b.label == ape::sim::kLabelDistractor) {
      ++distractors;
      EXPECT_FALSE(b.rgb.isApprox(colours.target));
    } else if (b.label == ape::sim::kLabelObstacle) {
      ++obstacles;
      EXPECT_NEAR(b.half_extents_m.z(), 0.5 * scene.grid.levels * 0.02, 1e-12);
      EXPECT_NEAR(b.center_m.z(), b.half_extents_m.z(), 1e-12);  // rests on the table
    }
  }
  EXPECT_EQ(targets, int(scene.target.voxels(lib).size()));
  EXPECT_GT(distractors, 0);
  EXPECT_EQ(obstacles, int(scene.obstacles.size()));
  // The target cubes are exactly the scene's voxels.
  for (const ape::Cell3& v : scene.target.voxels(lib)) {
    const Eigen::Vector3d c = scene.grid.voxelCentre(v);
    EXPECT_TRUE(std::any_of(w.boxes.begin(), w.boxes.end(), [&](const ape::sim::Box& b) {
      return b.label == ape::sim::kLabelTarget && b.center_m.isApprox(c, 1e-12);
    }));
  }
  EXPECT_NEAR(w.table_size_x_m, 0.8, 1e-12);
  EXPECT_TRUE(w.table_center_xy_m.isApprox(Eigen::Vector2d(0.2, 0.2)));
  EXPECT_NO_THROW(ape::sim::World{w});
}

TEST(SceneWorld, EmptyDistractorColoursRefused) {
  const auto lib = library();
  const ape::Scene scene = ape::loadSceneFile(kSource + "/config/scenes/distractors.yaml", lib);
  ape::sim::SceneColours colours;
  colours.distractors.clear();
  EXPECT_THROW(ape::sim::worldFromScene(scene, lib, colours), std::invalid_argument);
}

TEST(SceneWorld, GroundTruthMatchesScene) {
  const auto lib = library();
  const ape::Scene scene = ape::loadSceneFile(kSource + "/config/scenes/flat_l.yaml", lib);
  std_msgs::Header h;
  h.frame_id = "table";
  const auto gt = ape_nodes::toGroundTruth(scene, lib, h);
  EXPECT_EQ(gt.object, "L");
  EXPECT_EQ(gt.anchor_x, scene.target.anchor.x);
  EXPECT_EQ(gt.anchor_y, scene.target.anchor.y);
  EXPECT_EQ(gt.orientation, scene.target.orientation);
  ASSERT_EQ(gt.voxel_x.size(), scene.target.voxels(lib).size());
  EXPECT_EQ(gt.voxel_y.size(), gt.voxel_x.size());
  EXPECT_EQ(gt.voxel_z.size(), gt.voxel_x.size());
  // The pose is the object frame: every glyph cube's centre, placed through it, lands in a
  // true voxel (flat_l's L is turned by 90 deg, so the frame is not at the anchor corner).
  Eigen::Isometry3d T;
  tf2::fromMsg(gt.pose, T);
  const double c = scene.grid.cell_size_m;
  for (const ape::Cell2& g : lib.get("L").glyphCells()) {
    const Eigen::Vector3d p = T * Eigen::Vector3d((g.x + 0.5) * c, (g.y + 0.5) * c, 0.5 * c);
    bool inside = false;
    for (size_t i = 0; i < gt.voxel_x.size(); ++i)
      inside |= std::floor(p.x() / c) == gt.voxel_x[i] && std::floor(p.y() / c) == gt.voxel_y[i] &&
                std::floor(p.z() / c) == gt.voxel_z[i];
    EXPECT_TRUE(inside) << "glyph cell (" << g.x << ", " << g.y << ")";
  }
}

TEST(SceneWorld, ScenePathsAndSeedOverride) {
  EXPECT_EQ(ape_nodes::resolveScenePath("flat_l", kSource), kSource + "/config/scenes/flat_l.yaml");
  EXPECT_EQ(ape_nodes::resolveScenePath("flat_l.yaml", kSource),
            kSource + "/config/scenes/flat_l.yaml");
  const std::string full = kSource + "/config/scenes/upright_t.yaml";
  EXPECT_EQ(ape_nodes::resolveScenePath(full, kSource), full);
  EXPECT_THROW(ape_nodes::resolveScenePath("no_such_scene", kSource), std::invalid_argument);
  EXPECT_THROW(ape_nodes::resolveScenePath("/no/such/file.yaml", kSource), std::invalid_argument);
  EXPECT_THROW(ape_nodes::resolveScenePath("", kSource), std::invalid_argument);

  const auto lib = library();
  const std::string random = kSource + "/config/scenes/random.yaml";
  const ape::Scene own = ape_nodes::loadScene(random, lib, 0);
  const ape::Scene a = ape_nodes::loadScene(random, lib, 99);
  const ape::Scene b = ape_nodes::loadScene(random, lib, 99);
  EXPECT_EQ(a.seed, 99u);
  EXPECT_EQ(a.target.anchor, b.target.anchor);  // reproducible
  EXPECT_EQ(a.target.orientation, b.target.orientation);
  EXPECT_NE(own.seed, a.seed);
}

}  // namespace
