// The camera model against hand-computed footprints.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "active_pose_estimation/core/camera.h"
#include "active_pose_estimation/core/rng.h"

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
  const auto pose = cameraPoseOverCell(g, Cell2{10, 10}, cam);
  EXPECT_EQ(visibleCells(g, pose, cam.intrinsics), window(g, 8, 12, 8, 12));
  // At the corner the footprint is clipped to the grid.
  const auto corner = cameraPoseOverCell(g, Cell2{0, 0}, cam);
  EXPECT_EQ(visibleCells(g, corner, cam.intrinsics), window(g, 0, 2, 0, 2));
}

TEST(Camera, OtherCamerasGiveOtherFootprints) {
  GridSpec g;
  CameraSpec cam = referenceCamera(g);
  cam.height_m = 0.30;  // higher: centres at k * 0.02 map to 32 + 128 k 0.02 / 0.3 -> |k| <= 3
  const auto pose = cameraPoseOverCell(g, Cell2{10, 10}, cam);
  EXPECT_EQ(visibleCells(g, pose, cam.intrinsics), window(g, 7, 13, 7, 13));
  // A non-square image 64 x 32: y half as wide -> 5 x 3 (|k| <= 1 since 16/25.6 < 1).
  CameraSpec wide = referenceCamera(g);
  wide.intrinsics.height = 32;
  wide.intrinsics.cy = 16;
  const auto p2 = cameraPoseOverCell(g, Cell2{10, 10}, wide);
  EXPECT_EQ(visibleCells(g, p2, wide.intrinsics), window(g, 8, 12, 9, 11));
}

TEST(Camera, ProjectsWithTheOpticalConvention) {
  GridSpec g;
  const CameraSpec cam = referenceCamera(g);
  const auto pose = cameraPoseOverCell(g, Cell2{10, 10}, cam);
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
  const auto pose = cameraPoseOverCell(g, Cell2{10, 10}, cam);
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

TEST(Camera, TheDepthSensorsRangeAndItsSecondImagerLimitWhatIsSeen) {
  // A 256 x 256 camera of the reference field of view over (10, 10) at 0.30 m (its sliver
  // of a side face is wide enough there): its optical centre at x = 0.21 m, its optical x
  // along the table's x. A tower of five cubes at (12, 10): its top face 0.20 m from the
  // camera, its -x side (x = 0.24 m) turned to the camera, each level's side quadrant centres
  // 0.005 m and 0.015 m below the level's top (level 4: 0.205 and 0.215 m away, level 0:
  // 0.285 and 0.295 m).
  GridSpec g;
  CameraSpec cam = referenceCamera(g);
  cam.height_m = 0.30;
  cam.intrinsics.width = cam.intrinsics.height = 256;
  cam.intrinsics.fx = cam.intrinsics.fy = 4 * cam.intrinsics.fx;
  cam.intrinsics.cx = cam.intrinsics.cy = 128;
  const auto pose = cameraPoseOverCell(g, Cell2{10, 10}, cam);
  std::vector<int> tower;
  for (int z = 0; z < 5; ++z) tower.push_back(g.index(Cell3{12, 10, z}));
  auto visible = [&](Cell3 c, const std::vector<int>& occ, const VisibilityOptions& o) {
    return !visibleVoxels(g, pose, cam.intrinsics, {g.index(c)}, occ, o).empty();
  };
  const VisibilityOptions ideal;
  for (int z = 0; z < 5; ++z) EXPECT_TRUE(visible(Cell3{12, 10, z}, tower, ideal)) << z;
  // Nothing nearer than 0.21 m: the top cube (its top at 0.20 m, its side's upper quadrants
  // at 0.205 m) returns nothing. Nothing farther than 0.25 m: the lower three levels (level
  // 2's lower quadrants at 0.255 m) return nothing. Level 3 (0.225, 0.235 m) is seen.
  VisibilityOptions range = ideal;
  range.min_depth_m = 0.21;
  range.max_depth_m = 0.25;
  EXPECT_FALSE(visible(Cell3{12, 10, 4}, tower, range));
  EXPECT_TRUE(visible(Cell3{12, 10, 3}, tower, range));
  for (int z = 0; z < 3; ++z) EXPECT_FALSE(visible(Cell3{12, 10, z}, tower, range)) << z;
  // A second imager 0.05 m along +x, at x = 0.26 m: the tower's -x side is turned away from
  // it, so only the top cube (by its top face) is seen; a tower west of the camera, at
  // (8, 10), shows its +x side to both imagers.
  VisibilityOptions stereo = ideal;
  stereo.stereo_baseline_m = 0.05;
  EXPECT_TRUE(visible(Cell3{12, 10, 4}, tower, stereo));
  for (int z = 0; z < 4; ++z) EXPECT_FALSE(visible(Cell3{12, 10, z}, tower, stereo)) << z;
  std::vector<int> west;
  for (int z = 0; z < 5; ++z) west.push_back(g.index(Cell3{8, 10, z}));
  for (int z = 0; z < 5; ++z) EXPECT_TRUE(visible(Cell3{8, 10, z}, west, stereo)) << z;
  // The table beside the tower on the camera's side, at (11, 10): the camera sees it, the
  // second imager looks at its east half past the tower's top, which hides it.
  EXPECT_TRUE(visible(Cell3{11, 10, 0}, tower, ideal));
  EXPECT_FALSE(visible(Cell3{11, 10, 0}, tower, stereo));
  // Bad values are refused by name.
  for (auto bad : {&VisibilityOptions::min_depth_m, &VisibilityOptions::max_depth_m,
                   &VisibilityOptions::stereo_baseline_m}) {
    for (double v : {-0.01, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
      VisibilityOptions o;
      o.*bad = v;
      EXPECT_THROW(o.validate(), std::invalid_argument) << v;
    }
  }
  VisibilityOptions inverted;
  inverted.min_depth_m = 0.3;
  inverted.max_depth_m = 0.2;
  EXPECT_THROW(inverted.validate(), std::invalid_argument);
}

TEST(Camera, TiltMovesTheFootprintTowardsTheImageTopAndYawTurnsIt) {
  GridSpec g;
  CameraSpec cam = referenceCamera(g);
  const Eigen::Matrix3d down = cameraPoseOverCell(g, Cell2{10, 10}, cam).linear();
  EXPECT_EQ(down, (Eigen::Matrix3d() << 1, 0, 0, 0, -1, 0, 0, 0, -1).finished());
  // Where the optical axis meets the table, from the camera over (x, y) at height h.
  auto axisOnTable = [&](const CameraSpec& c) {
    const Eigen::Isometry3d T = cameraPoseOverCell(g, Cell2{10, 10}, c);
    const Eigen::Vector3d d = T.linear().col(2);
    return Eigen::Vector2d(T.translation().head<2>() + (-T.translation().z() / d.z()) * d.head<2>());
  };
  const Eigen::Vector2d centre = g.cellCentre(Cell2{10, 10}).head<2>();
  cam.tilt_deg = 20.0;  // towards the image's top: table +y at yaw 0, by h tan(tilt)
  EXPECT_TRUE(axisOnTable(cam).isApprox(centre + Eigen::Vector2d(0, 0.2 * std::tan(20 * M_PI / 180)),
                                        1e-12));
  cam.yaw_deg = 90.0;  // turned counter-clockwise: the top of the image is table -x
  EXPECT_TRUE(axisOnTable(cam).isApprox(centre + Eigen::Vector2d(-0.2 * std::tan(20 * M_PI / 180), 0),
                                        1e-12));
  cam.tilt_deg = 0.0;  // straight down, turned: optical x along table +y
  EXPECT_TRUE(cam.orientation().col(0).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
  // The footprint of a tilted camera: every cell whose centre lands in the image, computed by
  // hand from the pixel rays, is what visibleCells() gives; and it no longer holds the cell
  // under the camera once the tilt is past the half field of view (14 deg).
  cam.yaw_deg = 0.0;
  cam.tilt_deg = 25.0;
  const auto pose = cameraPoseOverCell(g, Cell2{10, 10}, cam);
  const auto cells = visibleCells(g, pose, cam.intrinsics);
  EXPECT_FALSE(std::count(cells.begin(), cells.end(), g.index(Cell2{10, 10})));
  for (int i = 0; i < g.numCells(); ++i) {
    const Eigen::Vector3d p = pose.inverse() * g.cellCentre(g.cell2(i));
    const double u = cam.intrinsics.cx + cam.intrinsics.fx * p.x() / p.z();
    const double v = cam.intrinsics.cy + cam.intrinsics.fy * p.y() / p.z();
    const bool in = p.z() > 0 && u >= 0 && v >= 0 && u < 64 && v < 64;
    EXPECT_EQ(in, static_cast<bool>(std::count(cells.begin(), cells.end(), i))) << i;
  }
  // Tilted forwards along +y: rows farther away are wider (perspective).
  int near_row = 0, far_row = 0;
  const int y_near = g.cell2(cells.front()).y, y_far = g.cell2(cells.back()).y;
  for (int i : cells) {
    near_row += g.cell2(i).y == y_near;
    far_row += g.cell2(i).y == y_far;
  }
  EXPECT_GT(y_near, 10);
  EXPECT_GT(far_row, near_row);
}

TEST(Camera, AnglesOfAnOrientationComeBackAndARollIsTheResidual) {
  Rng rng(7);
  for (int k = 0; k < 200; ++k) {
    CameraSpec cam;
    cam.tilt_deg = k % 5 == 0 ? 0.0 : rng.uniform01() * CameraSpec::kMaxTiltDeg;
    cam.yaw_deg = -180.0 + 360.0 * rng.uniform01();
    const CameraAngles a = cameraAngles(cam.orientation());
    EXPECT_NEAR(a.tilt_deg, cam.tilt_deg, 1e-6);
    EXPECT_NEAR(std::remainder(a.yaw_deg - cam.yaw_deg, 360.0), 0.0, 1e-6) << cam.tilt_deg;
    EXPECT_LT(a.residual_deg, 1e-6);
    // A roll about the optical axis of a tilted camera is what is left over.
    if (cam.tilt_deg > 5.0) {
      const Eigen::Matrix3d rolled =
          cam.orientation() * Eigen::AngleAxisd(3.0 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      EXPECT_NEAR(cameraAngles(rolled).residual_deg, 3.0, 0.2) << cam.tilt_deg;
    }
  }
  CameraSpec bad;
  bad.tilt_deg = 50.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad.tilt_deg = std::nan("");
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad.tilt_deg = 10.0;
  bad.yaw_deg = std::numeric_limits<double>::infinity();
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(Camera, CandidatesHoldEveryVoxelAnyTiltedCameraSees) {
  // The candidates of voxelCandidates() against all voxels of the grid: the voxels the camera
  // sees among them are all the voxels it sees, for cameras tilted up to the limit, turned
  // any way, at any height and cell, near the table's edges too.
  GridSpec g;
  std::vector<int> all(g.numVoxels());
  for (int i = 0; i < g.numVoxels(); ++i) all[i] = i;
  Rng rng(11);
  size_t seen_total = 0, candidates_total = 0;
  for (int k = 0; k < 40; ++k) {
    CameraSpec cam = referenceCamera(g);
    cam.tilt_deg = (k % 4) * 15.0;
    cam.yaw_deg = -180.0 + 360.0 * rng.uniform01();
    cam.height_m = 0.12 + 0.2 * rng.uniform01();
    const Cell2 cell{static_cast<int>(rng.uniform01() * g.width), static_cast<int>(rng.uniform01() * g.height)};
    const auto pose = cameraPoseOverCell(g, cell, cam);
    const auto candidates = voxelCandidates(g, pose, cam.intrinsics);
    ASSERT_TRUE(std::is_sorted(candidates.begin(), candidates.end()));
    const auto seen = visibleVoxels(g, pose, cam.intrinsics, candidates, {});
    EXPECT_EQ(seen, visibleVoxels(g, pose, cam.intrinsics, all, {}))
        << "tilt " << cam.tilt_deg << " yaw " << cam.yaw_deg << " h " << cam.height_m;
    seen_total += seen.size();
    candidates_total += candidates.size();
  }
  EXPECT_GT(seen_total, 1000u);                         // the cameras do see something
  EXPECT_LT(candidates_total, 40u * g.numVoxels() / 4);  // and the candidates are a few
}

TEST(Camera, ATiltedCameraMayGoBeyondTheTableJustFarEnoughToSeeEveryCell) {
  GridSpec g;
  CameraSpec cam = referenceCamera(g);
  const CameraCells down = cameraCells(g, cam);
  EXPECT_FALSE(down.hasMargin());  // straight down: the table's own cells, indexed as the grid
  EXPECT_EQ(down.size(), g.numCells());
  EXPECT_EQ(down.index(Cell2{7, 3}), g.index(Cell2{7, 3}));
  EXPECT_EQ(down.viewCentre(), (Cell2{0, 0}));
  struct Case {
    double tilt, yaw;
  };
  for (const Case c : {Case{20, 0}, Case{20, 30}, Case{30, -60}, Case{12, 160}, Case{45, 90}}) {
    cam.tilt_deg = c.tilt;
    cam.yaw_deg = c.yaw;
    const CameraCells cells = cameraCells(g, cam);
    const std::string what = "tilt " + std::to_string(c.tilt) + " yaw " + std::to_string(c.yaw);
    // Every table cell's centre is in the view of some camera cell ...
    auto seenFrom = [&](const CameraCells& cc) {
      std::vector<bool> seen(g.numCells(), false);
      for (int i = 0; i < cc.size(); ++i)
        for (int t : visibleCells(g, cameraPoseOverCell(g, cc.cell(i), cam), cam.intrinsics))
          seen[t] = true;
      return static_cast<int>(std::count(seen.begin(), seen.end(), true));
    };
    EXPECT_EQ(seenFrom(cells), g.numCells()) << what;
    // ... and with one cell less on any side that has a margin, some is not. Tilted less than
    // the half field of view (14 deg), the cell under the camera is in its view: no margin.
    EXPECT_EQ(cells.hasMargin(), c.tilt > 14.1) << what;
    const int margin[4] = {-cells.lowest().x, cells.highest().x - (g.width - 1), -cells.lowest().y,
                           cells.highest().y - (g.height - 1)};
    for (int side = 0; side < 4; ++side) {
      if (margin[side] == 0) continue;
      int m[4] = {margin[0], margin[1], margin[2], margin[3]};
      --m[side];
      EXPECT_LT(seenFrom(CameraCells(g, m[0], m[1], m[2], m[3])), g.numCells())
          << what << " side " << side;
    }
    // The view's middle lies the way the camera leans: at yaw 0 towards +y.
    if (c.yaw == 0) EXPECT_GT(cells.viewCentre().y, 1) << what;
    // Moves stay on the cells; toSee() goes where the cell is in the middle of the view.
    Cell2 to;
    std::string error;
    EXPECT_FALSE(cells.move(cells.lowest(), kSouth, &to, &error));
    if (cells.hasMargin()) EXPECT_NE(error.find("margin"), std::string::npos) << error;
    const Cell2 corner = cells.cell(cells.toSee(Cell2{0, 0}));
    const auto view = visibleCells(g, cameraPoseOverCell(g, corner, cam), cam.intrinsics);
    EXPECT_TRUE(std::count(view.begin(), view.end(), g.index(Cell2{0, 0})) ||
                corner == cells.lowest() || corner.x == cells.lowest().x ||
                corner.y == cells.lowest().y)
        << what;
  }
  // A view that reaches the horizon has no bounded footprint: refused.
  CameraSpec wide = referenceCamera(g);
  wide.intrinsics = Intrinsics::fromFieldOfView(64, 64, 120.0 * M_PI / 180.0);
  wide.tilt_deg = 45.0;
  EXPECT_THROW(cameraCells(g, wide), std::invalid_argument);
}

}  // namespace
}  // namespace ape
