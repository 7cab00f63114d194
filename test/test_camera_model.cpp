// What the camera sees, predicted without rendering (core/view_raster.h, the search model, the
// grid world), against what perception reports on frames the Bullet simulator renders: the
// independent reference is the ray-cast image and its colour classification.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "active_pose_estimation/config/configuration.h"
#include "active_pose_estimation/perception/perception.h"
#include "active_pose_estimation/pose/pose_episode.h"
#include "active_pose_estimation/search/grid_world.h"
#include "active_pose_estimation/search/search_model.h"
#include "active_pose_estimation/sim/scene_world.h"
#include "active_pose_estimation/sim/simulator.h"

namespace ape {
namespace {

const std::string kSource = APE_SOURCE_DIR;

// The shipped letters and the tall test letters (test/data/tall_letters.yaml).
ObjectLibrary letters() {
  ObjectLibrary lib = ObjectLibrary::loadFile(kSource + "/config/objects.yaml");
  const ObjectLibrary tall = ObjectLibrary::loadFile(kSource + "/test/data/tall_letters.yaml");
  for (const Shape& s : tall.shapes()) lib.add(s);
  return lib;
}

CellMask objectCellsOf(const SearchObservation& o) {
  CellMask m;
  for (size_t i = 0; i < o.cells.size(); ++i)
    if (o.values[i] == CellValue::kObject) m.set(o.cells[i]);
  return m;
}

CellMask cellsOf(const SearchObservation& o, CellValue v) {
  CellMask m;
  for (size_t i = 0; i < o.cells.size(); ++i)
    if (o.values[i] == v) m.set(o.cells[i]);
  return m;
}

int find(const PoseSpace& poses, const PlacedObject& p, const Shape& shape) {
  for (int i = 0; i < poses.size(); ++i)
    if (poses[i].pose.anchor == p.anchor &&
        poses[i].pose.orientation == shape.canonicalOrientation(p.orientation))
      return i;
  return -1;
}

TEST(CameraModel, ApparentCellsOfTallLettersEqualWhatPerceptionReportsOnTheRenderedImage) {
  // An upright letter four or five cubes tall, seen from every view around it: the cells its
  // pixels land in reach beyond its footprint, away from the optical axis. The model's
  // prediction must be perception's report on the rendered, noisy image.
  const ObjectLibrary lib = letters();
  const Configuration cfg;
  int views = 0, equal = 0, beyond_footprint = 0;
  for (const std::string name : {"T5", "F", "J", "Y", "T"}) {
    for (int o : {4, 5}) {
      Scene scene;
      scene.target = PlacedObject{name, o, Cell2{8, 8}};
      scene.validate(lib);
      const PoseSpace poses(lib.get(name), PlacementSet::kUpright, scene.grid, {});
      const SearchModel model(cfg.shared, cfg.search, &poses, Cell2{0, 0});
      const int h = find(poses, scene.target, lib.get(name));
      ASSERT_GE(h, 0);
      sim::SimOptions so;
      so.start = Cell2{8, 8};
      sim::Simulator sim(kSource + "/urdf/panda.urdf", so);
      sim.setWorld(sim::worldFromScene(scene, lib));
      for (int x = 6; x <= 11; ++x)
        for (int y = 6; y <= 11; ++y) {
          ASSERT_TRUE(sim.moveToCell(Cell2{x, y}).success);
          const sim::RgbdFrame f = sim.render();
          const SearchObservation seen =
              perception::gridObservation({f.K.width, f.K.height, f.rgb.data()}, f.camera_pose, f.K,
                                          cfg.shared, cfg.perception, ObservationKind::kGrid);
          const CellMask predicted = model.apparentCells(scene.grid.index(Cell2{x, y}), h);
          ++views;
          equal += predicted == objectCellsOf(seen);
          beyond_footprint += andNot(predicted, poses[h].footprint).any();
        }
    }
  }
  // A cell on the share threshold may go either way under colour noise: allow 2 %.
  EXPECT_GE(equal, 0.98 * views) << equal << " of " << views << " views";
  EXPECT_GE(beyond_footprint, 0.3 * views) << "tall letters look larger than their footprint";
}

TEST(CameraModel, AnOverhangIsSeenOnlyFromWhereItCoversTheCellUnderIt) {
  // T5 upright along x: its top bar overhangs four empty cells by four cubes' height. Seen
  // from straight above the bar's end, the cell under it is the target's; from two cells to
  // the side the camera looks under the bar and sees the table there.
  const ObjectLibrary lib = letters();
  const Configuration cfg;
  Scene scene;
  scene.target = PlacedObject{"T5", 4, Cell2{8, 8}};  // bar over x = 8..12 at y = 8
  const PoseSpace poses(lib.get("T5"), PlacementSet::kUpright, scene.grid, {});
  const SearchModel model(cfg.shared, cfg.search, &poses, Cell2{0, 0});
  const int h = find(poses, scene.target, lib.get("T5"));
  const int under_bar = scene.grid.index(Cell2{8, 8});
  EXPECT_TRUE(model.apparentCells(scene.grid.index(Cell2{8, 8}), h).test(under_bar));
  EXPECT_FALSE(model.apparentCells(scene.grid.index(Cell2{8, 6}), h).test(under_bar));
  SharedOptions exact = cfg.shared;
  exact.error.cell_flip_probability = 0.0;
  const GridWorld world(scene, lib, exact, ObservationKind::kGrid, 1);
  EXPECT_TRUE(cellsOf(world.exact(Cell2{8, 6}), CellValue::kEmpty).test(under_bar));
  EXPECT_TRUE(objectCellsOf(world.exact(Cell2{8, 8})).test(under_bar));
}

TEST(CameraModel, ATallObjectHidesTheCellsBehindItInBothWorlds) {
  // A flat L at (11..12, 9..11) behind two obstacle columns 0.10 m tall at (11..12, 8), seen
  // from (11, 7): the columns' images cover the L's near corner, which is reported as
  // other_object (the grey columns), never as the target's, in the grid world and in the
  // rendered world alike.
  const ObjectLibrary lib = letters();
  const Configuration cfg;
  Scene scene;
  scene.target = PlacedObject{"L", 0, Cell2{11, 9}};  // (11,9) (12,9) (11,10) (11,11)
  scene.obstacles = {Cell2{11, 8}, Cell2{12, 8}};     // 0.10 m columns just south of it
  scene.validate(lib);
  SharedOptions exact = cfg.shared;
  exact.error.cell_flip_probability = 0.0;
  const GridWorld world(scene, lib, exact, ObservationKind::kGrid, 1);
  sim::SimOptions so;
  so.start = Cell2{11, 7};
  sim::Simulator sim(kSource + "/urdf/panda.urdf", so);
  sim.setWorld(sim::worldFromScene(scene, lib));
  const Cell2 view{11, 7};  // south of the columns: they stand between the camera and the L
  const sim::RgbdFrame f = sim.render();
  const SearchObservation rendered =
      perception::gridObservation({f.K.width, f.K.height, f.rgb.data()}, f.camera_pose, f.K,
                                  cfg.shared, cfg.perception, ObservationKind::kGrid);
  const SearchObservation grid = world.exact(view);
  const int hidden = scene.grid.index(Cell2{11, 9});  // the L's corner behind the columns
  for (const SearchObservation* o : {&rendered, &grid}) {
    EXPECT_FALSE(objectCellsOf(*o).test(hidden)) << (o == &grid ? "grid" : "rendered");
    EXPECT_TRUE(cellsOf(*o, CellValue::kOtherObject).test(hidden))
        << (o == &grid ? "grid" : "rendered");
  }
  EXPECT_EQ(objectCellsOf(rendered), objectCellsOf(grid));
  EXPECT_EQ(cellsOf(rendered, CellValue::kOtherObject), cellsOf(grid, CellValue::kOtherObject));
  // Without the columns, the corner is the target's.
  Scene open = scene;
  open.obstacles.clear();
  const GridWorld open_world(open, lib, exact, ObservationKind::kGrid, 1);
  EXPECT_TRUE(objectCellsOf(open_world.exact(view)).test(hidden));
}

// What a camera at `tilt_deg` and `yaw_deg` sees of `target` from the cells around it:
// the search model's apparent cells and the pose grid world's voxels (both predicted) against
// perception on the rendered frame. Counts the views, and those where the object cells
// (voxels) are equal.
struct Agreement {
  int views = 0, cells_equal = 0, voxels_equal = 0, voxel_views = 0, empty_wrong = 0;
  int margin_views = 0;  // views from beyond the table's edge
};
Agreement agreementAt(double tilt_deg, double yaw_deg, const PlacedObject& target) {
  const ObjectLibrary lib = letters();
  Configuration cfg;
  cfg.shared.camera.tilt_deg = tilt_deg;
  cfg.shared.camera.yaw_deg = yaw_deg;
  Scene scene;
  scene.target = target;
  scene.validate(lib);
  const Shape& shape = lib.get(target.object);
  const PlacementSet set = target.orientation < 4 ? PlacementSet::kFlat : PlacementSet::kUpright;
  const PoseSpace poses(shape, set, scene.grid, {});
  const SearchModel model(cfg.shared, cfg.search, &poses, Cell2{0, 0});
  const int h = find(poses, target, shape);
  EXPECT_GE(h, 0);
  SharedOptions exact = cfg.shared;
  exact.error.cell_flip_probability = 0.0;
  const Grid3D truth = scene.groundTruth3D(lib);
  sim::SimOptions so;
  so.camera = cfg.shared.camera;
  so.start = target.anchor;
  sim::Simulator sim(kSource + "/urdf/panda.urdf", so);
  sim.setWorld(sim::worldFromScene(scene, lib));
  Agreement a;
  EXPECT_EQ(sim.cameraCells(), model.cameras());
  for (int i = 0; i < model.cameras().size(); ++i) {  // the margin's cells too
      const Cell2 at = model.cameras().cell(i);
      const CellMask predicted = model.apparentCells(i, h);
      if (!predicted.any()) continue;  // the object is not in this view
      const sim::MoveResult moved = sim.moveToCell(at);
      EXPECT_TRUE(moved.success) << moved.message;
      const sim::RgbdFrame f = sim.render();
      const SearchObservation seen =
          perception::gridObservation({f.K.width, f.K.height, f.rgb.data()}, f.camera_pose, f.K,
                                      cfg.shared, cfg.perception, ObservationKind::kGrid);
      ++a.views;
      a.margin_views += !model.cameras().onTable(i);
      a.cells_equal += predicted == objectCellsOf(seen);
      PoseGridWorld world(scene, lib, exact, at, 1);
      const PoseObservation want = world.observe();
      const PoseObservation got = perception::voxelObservation(
          {f.points.data(), f.point_rgb.data(), f.points.size()}, f.camera_pose, f.K, cfg.shared,
          cfg.perception);
      std::vector<int> want_object, got_object;
      for (size_t i = 0; i < want.voxels.size(); ++i)
        if (want.values[i] == CellValue::kObject) want_object.push_back(want.voxels[i]);
      for (size_t i = 0; i < got.voxels.size(); ++i) {
        if (got.values[i] == CellValue::kObject) got_object.push_back(got.voxels[i]);
        if (got.values[i] == CellValue::kEmpty && truth[got.voxels[i]] != CellValue::kEmpty)
          ++a.empty_wrong;
      }
      if (want_object.empty() && got_object.empty()) continue;
      ++a.voxel_views;
      a.voxels_equal += want_object == got_object;
  }
  return a;
}

TEST(CameraModel, TiltedAndTurnedCamerasPredictWhatPerceptionReportsOnTheRenderedImage) {
  // Straight down (the reference), and tilted and turned as a wrist camera mounted at an
  // angle: the search model's cells and the pose model's voxels are perception's report on
  // the rendered frame, from every view that sees the letter, a flat one and a tall upright
  // one, and a flat one on the table's edge, which a tilted camera sees only from beyond the
  // edge. Straight down sets the bar the tilted cameras must meet.
  struct Case {
    double tilt, yaw;
  };
  for (const PlacedObject& target : {PlacedObject{"L", 1, Cell2{9, 9}}, PlacedObject{"F", 5, Cell2{9, 9}},
                                     PlacedObject{"L", 0, Cell2{9, 0}}}) {
    const Agreement ref = agreementAt(0.0, 0.0, target);
    for (const Case c : {Case{20.0, 30.0}, Case{30.0, -60.0}, Case{12.0, 160.0}}) {
      const Agreement a = agreementAt(c.tilt, c.yaw, target);
      std::printf("[ measured ] %s at (%d, %d) tilt %.0f yaw %.0f: cells equal in %d of %d views "
                  "(%d from beyond the edge; straight down %d of %d), object voxels in %d of %d "
                  "(%d of %d)\n",
                  target.object.c_str(), target.anchor.x, target.anchor.y, c.tilt, c.yaw,
                  a.cells_equal, a.views, a.margin_views, ref.cells_equal, ref.views,
                  a.voxels_equal, a.voxel_views, ref.voxels_equal, ref.voxel_views);
      EXPECT_GE(a.views, 10);
      EXPECT_GE(a.cells_equal, 0.97 * a.views) << "tilt " << c.tilt << " yaw " << c.yaw;
      EXPECT_GE(a.voxels_equal, 0.9 * a.voxel_views) << "tilt " << c.tilt << " yaw " << c.yaw;
      EXPECT_EQ(a.empty_wrong, 0) << "a voxel of the letter reported empty";
      if (target.anchor.y == 0 && c.tilt > 14.1)
        EXPECT_GT(a.margin_views, 0) << "the edge's letter is seen from beyond the edge";
    }
  }
}

TEST(CameraModel, AnyCameraGivesACoherentRasterAndAnUnusableOneIsRefused) {
  const GridSpec grid;
  for (const auto& [w, h, fov] : {std::tuple<int, int, double>{64, 64, 28.07},
                                  {640, 480, 28.07},
                                  {64, 64, 36.0},
                                  {320, 240, 36.0}}) {
    CameraSpec camera;
    camera.intrinsics = Intrinsics::fromFieldOfView(w, h, fov * M_PI / 180.0);
    const ViewRaster raster(camera, grid.cell_size_m, grid.levels, GridDecisionRules{});
    EXPECT_GE(raster.numCells(), 9) << w << "x" << h;
    EXPECT_LE(raster.samplesInCell(0), ViewRaster::kMaxSamplesPerCell);
    // A cube on the table under the camera is reported in the camera's own cell.
    std::vector<int> cells;
    raster.objectCells({Cell3{0, 0, 0}}, &cells);
    ASSERT_EQ(cells.size(), 1u) << w << "x" << h << " " << fov;
    EXPECT_EQ(raster.reportedCells()[cells[0]], (Cell2{0, 0}));
  }
  CameraSpec low;
  low.height_m = 0.09;  // below the top voxel level (0.10 m)
  EXPECT_THROW(ViewRaster(low, grid.cell_size_m, grid.levels, GridDecisionRules{}),
               std::invalid_argument);
  CameraSpec narrow;
  narrow.intrinsics = Intrinsics::fromFieldOfView(64, 64, 0.5 * M_PI / 180.0);
  EXPECT_THROW(ViewRaster(narrow, grid.cell_size_m, grid.levels, GridDecisionRules{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace ape
