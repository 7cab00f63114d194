// The camera model against hand-computed footprints.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "active_pose_estimation/core/camera.h"

namespace ape {
namespace {

std::vector<int> window(const GridSpec& g, int x0, int x1, int y0, int y1) {
  std::vector<int> out;
  for (int y = std::max(0, y0); y <= std::min(g.height - 1, y1); ++y)
    for (int x = std::max(0, x0); x <= std::min(g.width - 1, x1); ++x) out.push_back(g.index(Cell2{x, y}));
  return out;
}

TEST(Camera, ReferenceFootprintIsFiveByFive) {
  GridSpec g;
  const CameraSpec cam = referenceCamera(g);
  EXPECT_NEAR(cam.intrinsics.fx, 128.0, 1e-9);  // 32 px / tan(14.04 deg)
  // Over cell (10, 10): cells 8..12 in x and y. Centres at +-0.04 m map to u = 32 +- 25.6.
  const auto pose = cameraPoseOverCell(g, Cell2{10, 10}, cam.height_m);
  EXPECT_EQ(visibleCells(g, pose, cam.intrinsics), window(g, 8, 12, 8, 12));
  // At the corner the footprint is clipped to the grid.
  const auto corner = cameraPoseOverCell(g, Cell2{0, 0}, cam.height_m);
  EXPECT_EQ(visibleCells(g, corner, cam.intrinsics), window(g, 0, 2, 0, 2));
}

TEST(Camera, OtherCamerasGiveOtherFootprints) {
  GridSpec g;
  CameraSpec cam = referenceCamera(g);
  cam.height_m = 0.30;  // higher: centres at k * 0.02 map to 32 + 128 k 0.02 / 0.3 -> |k| <= 3
  const auto pose = cameraPoseOverCell(g, Cell2{10, 10}, cam.height_m);
  EXPECT_EQ(visibleCells(g, pose, cam.intrinsics), window(g, 7, 13, 7, 13));
  // A non-square image 64 x 32: y half as wide -> 5 x 3 (|k| <= 1 since 16/25.6 < 1).
  CameraSpec wide = referenceCamera(g);
  wide.intrinsics.height = 32;
  wide.intrinsics.cy = 16;
  const auto p2 = cameraPoseOverCell(g, Cell2{10, 10}, wide.height_m);
  EXPECT_EQ(visibleCells(g, p2, wide.intrinsics), window(g, 8, 12, 9, 11));
}

TEST(Camera, ProjectsWithTheOpticalConvention) {
  GridSpec g;
  const CameraSpec cam = referenceCamera(g);
  const auto pose = cameraPoseOverCell(g, Cell2{10, 10}, cam.height_m);
  Eigen::Vector2d uv;
  // One cell to +x lands right of the centre, one cell to +y lands above (smaller v).
  ASSERT_TRUE(projectToImage(pose, cam.intrinsics, g.cellCentre(Cell2{11, 10}), &uv));
  EXPECT_NEAR(uv.x(), 32 + 12.8, 1e-9);
  EXPECT_NEAR(uv.y(), 32, 1e-9);
  ASSERT_TRUE(projectToImage(pose, cam.intrinsics, g.cellCentre(Cell2{10, 11}), &uv));
  EXPECT_NEAR(uv.y(), 32 - 12.8, 1e-9);
  // Behind the camera: not visible.
  EXPECT_FALSE(projectToImage(pose, cam.intrinsics, Eigen::Vector3d(0.21, 0.21, 0.5)));
}

TEST(Camera, VoxelFootprintShrinksWithHeightAndOcclusionHidesBelow) {
  GridSpec g;
  const CameraSpec cam = referenceCamera(g);
  const auto pose = cameraPoseOverCell(g, Cell2{10, 10}, cam.height_m);
  const auto in_view = voxelsInView(g, pose, cam.intrinsics);
  int level0 = 0, level3 = 0;
  for (int i : in_view) {
    const Cell3 c = g.cell3(i);
    level0 += c.z == 0;
    level3 += c.z == 3;
  }
  // Top face of level 0 at 0.02 m: distance 0.18 -> |k| <= 2 (25 voxels);
  // level 3 top at 0.08 m: distance 0.12, 128 * 0.02 k / 0.12 < 32 -> |k| <= 1 (9 voxels).
  EXPECT_EQ(level0, 25);
  EXPECT_EQ(level3, 9);
  // Occlusion, from the camera over (10, 10): a stack of two cubes at (12, 10).
  std::vector<int> occ{g.index(Cell3{12, 10, 0}), g.index(Cell3{12, 10, 1})};
  auto visible = [&](Cell3 c) {
    const auto vis = visibleVoxels(g, pose, cam.intrinsics, {g.index(c)}, occ);
    return !vis.empty();
  };
  EXPECT_TRUE(visible(Cell3{12, 10, 1}));   // the top cube: its top face
  // The lower cube's top face is covered; its -x side faces the camera and is seen.
  EXPECT_TRUE(visible(Cell3{12, 10, 0}));
  // The empty voxels behind the stack, on the table: hidden by it.
  EXPECT_FALSE(visible(Cell3{13, 10, 0}));
  // On the other side nothing is in the way.
  EXPECT_TRUE(visible(Cell3{8, 10, 0}));
  // Straight under the camera, the side faces of a cube are seen edge-on: only its top face
  // counts, and a cube on top of it hides it completely.
  std::vector<int> under{g.index(Cell3{10, 10, 0}), g.index(Cell3{10, 10, 1})};
  EXPECT_TRUE(visibleVoxels(g, pose, cam.intrinsics, {g.index(Cell3{10, 10, 0})}, under).empty());
  EXPECT_FALSE(visibleVoxels(g, pose, cam.intrinsics, {g.index(Cell3{10, 10, 1})}, under).empty());
}

}  // namespace
}  // namespace ape
