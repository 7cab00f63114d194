// What the camera sees, predicted without rendering (core/view_raster.h, the search model, the
// grid world), against what perception reports on frames the Bullet simulator renders: the
// independent reference is the ray-cast image and its colour classification.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "active_pose_estimation/config/configuration.h"
#include "active_pose_estimation/perception/perception.h"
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
