// The Simulator facade: moves, refusals, and what the camera sees after a move.
#include <cmath>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "active_pose_estimation/sim/simulator.h"

namespace ape::sim {
namespace {

const std::string kUrdf = std::string(APE_SOURCE_DIR) + "/urdf/panda.urdf";
const GridSpec kGrid;  // the reference grid: 20 x 20 cells of 0.02 m
constexpr double kCell = 0.02;

// The unit cube of cell (x, y) at level z of the reference grid.
Box cube(int x, int y, int z, const Eigen::Vector3f& rgb, int label) {
  return cellCube(kGrid, Cell3{x, y, z}, rgb, label);
}

void expectPoseOverCell(const Simulator& sim, Cell2 cell) {
  const Eigen::Vector3d c = sim.grid().cellCentre(cell);
  const Eigen::Isometry3d want =
      PandaKinematics::cameraDownPose(c.x(), c.y(), sim.options().camera.height_m);
  const Eigen::Isometry3d got = sim.cameraPose();
  EXPECT_LT((got.translation() - want.translation()).norm(), 1e-3);
  EXPECT_LT(Eigen::AngleAxisd(got.linear().transpose() * want.linear()).angle(),
            0.5 * M_PI / 180.0);
  // cameraPose() is the forward kinematics of the joints reached.
  EXPECT_TRUE(got.isApprox(sim.kinematics().forwardKinematics(sim.joints()), 1e-12));
}

TEST(Simulator, StartsOverCellZeroAndTheStartIsSettable) {
  Simulator sim(kUrdf);
  EXPECT_EQ(sim.cell(), (Cell2{0, 0}));
  expectPoseOverCell(sim, Cell2{0, 0});
  SimOptions options;
  options.start = Cell2{12, 17};
  Simulator sim2(kUrdf, options);
  EXPECT_EQ(sim2.cell(), (Cell2{12, 17}));
  expectPoseOverCell(sim2, Cell2{12, 17});
}

TEST(Simulator, WalksTheWholeGrid) {
  Simulator sim(kUrdf);
  for (int y = 0; y < 20; ++y) {
    for (int k = 0; k < 20; ++k) {
      const Cell2 c{(y % 2 == 0) ? k : 19 - k, y};
      const MoveResult r = sim.moveToCell(c);
      ASSERT_TRUE(r.success) << r.message;
      EXPECT_EQ(sim.cell(), c);
      expectPoseOverCell(sim, c);
      EXPECT_TRUE(sim.kinematics().withinLimits(sim.joints()));
    }
  }
}

TEST(Simulator, RefusesMovesOffTheGridAndChangesNothing) {
  SimOptions options;
  options.start = Cell2{19, 0};
  Simulator sim(kUrdf, options);
  const Joints q = sim.joints();
  const Eigen::Isometry3d pose = sim.cameraPose();
  for (const Cell2 c : {Cell2{20, 0}, Cell2{19, -1}, Cell2{-1, 5}, Cell2{3, 20}}) {
    const MoveResult r = sim.moveToCell(c);
    EXPECT_FALSE(r.success);
    EXPECT_NE(r.message.find("off the 20 x 20 grid"), std::string::npos) << r.message;
    EXPECT_EQ(sim.cell(), (Cell2{19, 0}));
    EXPECT_EQ(sim.joints(), q);
    EXPECT_TRUE(sim.cameraPose().isApprox(pose, 0.0));
  }
}

TEST(Simulator, RefusesUnreachableCellsAndChangesNothing) {
  SimOptions options;
  options.grid.width = 60;  // cells out to 1.2 m: beyond the arm's reach
  Simulator sim(kUrdf, options);
  const Joints q = sim.joints();
  const MoveResult r = sim.moveToCell(Cell2{59, 0});
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("out of the arm's reach"), std::string::npos) << r.message;
  EXPECT_EQ(sim.cell(), (Cell2{0, 0}));
  EXPECT_EQ(sim.joints(), q);
}

TEST(Simulator, TargetSeenFromAboveLandsInItsCell) {
  SimOptions options;
  options.sensor.depth.constant_sigma_m = 0.0;
  options.sensor.colour.noise_sigma = 0.0;
  Simulator sim(kUrdf, options);
  WorldDescription w;
  const int ti = 14, tj = 3;
  w.boxes.push_back(cube(ti, tj, 0, Eigen::Vector3f(0.9f, 0.1f, 0.1f), kLabelTarget));
  w.boxes.push_back(cube(2, 2, 0, Eigen::Vector3f(0.1f, 0.1f, 0.9f), kLabelDistractor));
  sim.setWorld(w);
  ASSERT_TRUE(sim.moveToCell(Cell2{ti, tj}).success);
  const RgbdFrame f = sim.render();
  EXPECT_TRUE(f.camera_pose.isApprox(sim.cameraPose(), 1e-12));
  int n = 0;
  for (int v = 27; v <= 36; ++v) {
    for (int u = 27; u <= 36; ++u) {
      const int p = f.index(u, v);
      EXPECT_EQ(f.label[p], kLabelTarget);
      const Eigen::Vector3d x = f.camera_pose * f.points[p].cast<double>();
      EXPECT_GT(x.x(), ti * kCell);
      EXPECT_LT(x.x(), (ti + 1) * kCell);
      EXPECT_GT(x.y(), tj * kCell);
      EXPECT_LT(x.y(), (tj + 1) * kCell);
      EXPECT_NEAR(x.z(), kCell, 1e-4);
      ++n;
    }
  }
  EXPECT_EQ(n, 100);
  // Every target point is in the target's cell; everything else is table.
  for (std::size_t p = 0; p < f.label.size(); ++p) {
    ASSERT_TRUE(f.label[p] == kLabelTarget || f.label[p] == kLabelTable);
    if (f.label[p] != kLabelTarget) continue;
    const Eigen::Vector3d x = f.camera_pose * f.points[p].cast<double>();
    EXPECT_GT(x.x(), ti * kCell - 1e-4);
    EXPECT_LT(x.x(), (ti + 1) * kCell + 1e-4);
  }
  // The distractor is seen from its own cell.
  ASSERT_TRUE(sim.moveToCell(Cell2{2, 2}).success);
  EXPECT_EQ(sim.render().label[32 * 64 + 32], kLabelDistractor);
}

TEST(Simulator, SameSeedSameFrames) {
  SimOptions options;
  options.noise_seed = 5;
  Simulator a(kUrdf, options), b(kUrdf, options);
  WorldDescription w;
  w.boxes.push_back(cube(1, 1, 0, Eigen::Vector3f(0.9f, 0.1f, 0.1f), kLabelTarget));
  a.setWorld(w);
  b.setWorld(w);
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(a.moveToCell(Cell2{k, 1}).success);
    ASSERT_TRUE(b.moveToCell(Cell2{k, 1}).success);
    EXPECT_EQ(a.joints(), b.joints());
    const RgbdFrame fa = a.render(), fb = b.render();
    EXPECT_EQ(fa.rgb, fb.rgb);
    EXPECT_EQ(fa.depth, fb.depth);
  }
}

// The joints over a cell are a function of the cell: two different walks to (13, 6) end in
// the same posture, so what the camera sees never depends on the path (episodes and shards
// repeat exactly).
TEST(Simulator, TheJointsOverACellDoNotDependOnThePath) {
  Simulator a(kUrdf), b(kUrdf);
  for (int x = 0; x <= 13; ++x) ASSERT_TRUE(a.moveToCell(Cell2{x, 0}).success);
  for (int y = 1; y <= 6; ++y) ASSERT_TRUE(a.moveToCell(Cell2{13, y}).success);
  for (int y = 19; y >= 6; --y) ASSERT_TRUE(b.moveToCell(Cell2{0, y}).success);
  for (int x = 1; x <= 13; ++x) ASSERT_TRUE(b.moveToCell(Cell2{x, 6}).success);
  EXPECT_EQ(a.cell(), b.cell());
  EXPECT_EQ(a.joints(), b.joints());
  EXPECT_TRUE(a.cameraPose().isApprox(b.cameraPose(), 0.0));
  expectPoseOverCell(a, Cell2{13, 6});
}

// reset() leaves a used Simulator in the state of a new one: the same frames follow.
TEST(Simulator, ResetGivesTheFramesOfANewSimulator) {
  WorldDescription w1, w2;
  w1.boxes.push_back(cube(1, 1, 0, Eigen::Vector3f(0.9f, 0.1f, 0.1f), kLabelTarget));
  w2.boxes.push_back(cube(4, 3, 0, Eigen::Vector3f(0.1f, 0.1f, 0.9f), kLabelTarget));
  SimOptions options;
  options.noise_seed = 9;
  options.start = Cell2{3, 2};
  Simulator fresh(kUrdf, options);
  fresh.setWorld(w2);

  SimOptions other;
  other.noise_seed = 4;
  Simulator used(kUrdf, other);
  used.setWorld(w1);
  for (int k = 0; k < 5; ++k) {
    ASSERT_TRUE(used.moveToCell(Cell2{k, 1}).success);
    used.render();
  }
  used.reset(kGrid, w2, 9, Cell2{3, 2});
  EXPECT_EQ(used.cell(), (Cell2{3, 2}));
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(used.joints(), fresh.joints());
    const RgbdFrame fu = used.render(), ff = fresh.render();
    EXPECT_EQ(fu.rgb, ff.rgb);
    EXPECT_EQ(fu.depth, ff.depth);
    ASSERT_TRUE(used.moveToCell(Cell2{3 + k + 1, 2}).success);
    ASSERT_TRUE(fresh.moveToCell(Cell2{3 + k + 1, 2}).success);
  }
  // A start off the grid, or a bad scene, throws and changes nothing: the world is still w2
  // box for box (w1 has as many boxes: a count cannot tell them apart), the arm, the camera and
  // the cell are where they were, and the camera noise goes on as it would have: the next frames
  // are the new simulator's still.
  EXPECT_THROW(used.reset(kGrid, w1, 1, Cell2{20, 0}), std::invalid_argument);
  WorldDescription bad;
  bad.table_size_x_m = 0.0;
  bad.boxes = w1.boxes;
  EXPECT_THROW(used.reset(kGrid, bad, 1, Cell2{0, 0}), std::invalid_argument);
  EXPECT_EQ(used.cell(), fresh.cell());
  EXPECT_EQ(used.joints(), fresh.joints());
  EXPECT_TRUE(used.cameraPose().isApprox(fresh.cameraPose(), 0.0));
  const std::vector<Box>& kept = used.world().boxes();
  const std::vector<Box>& want = fresh.world().boxes();
  ASSERT_EQ(kept.size(), want.size());
  for (size_t b = 0; b < kept.size(); ++b) {
    EXPECT_EQ(kept[b].center_m, want[b].center_m) << "box " << b;
    EXPECT_EQ(kept[b].half_extents_m, want[b].half_extents_m) << "box " << b;
    EXPECT_EQ(kept[b].rgb, want[b].rgb) << "box " << b;
    EXPECT_EQ(kept[b].label, want[b].label) << "box " << b;
  }
  for (int k = 0; k < 2; ++k) {
    const RgbdFrame fu = used.render(), ff = fresh.render();
    EXPECT_EQ(fu.rgb, ff.rgb) << "frame " << k << " after the refused resets";
    EXPECT_EQ(fu.depth, ff.depth) << "frame " << k << " after the refused resets";
  }
}

// reset() onto another grid: the cells' joints are those of a new simulator for that grid,
// and a start out of reach on it throws and leaves the old grid as it was.
TEST(Simulator, ResetOntoAnotherGridGivesTheStateOfANewSimulatorForIt) {
  GridSpec coarse;
  coarse.width = coarse.height = 12;
  coarse.cell_size_m = 0.03;
  SimOptions options;
  options.grid = coarse;
  options.start = Cell2{5, 7};
  Simulator fresh(kUrdf, options);
  Simulator used(kUrdf);
  ASSERT_TRUE(used.moveToCell(Cell2{9, 9}).success);
  used.reset(coarse, WorldDescription(), 1, Cell2{5, 7});
  EXPECT_EQ(used.grid(), coarse);
  for (const Cell2 c : {Cell2{5, 7}, Cell2{6, 7}, Cell2{11, 11}}) {
    ASSERT_TRUE(used.moveToCell(c).success);
    ASSERT_TRUE(fresh.moveToCell(c).success);
    EXPECT_EQ(used.joints(), fresh.joints());
    expectPoseOverCell(used, c);
  }
  // Cells out to 1.2 m: the start (59, 0) is out of reach; nothing changes.
  GridSpec wide;
  wide.width = 60;
  const Joints q = used.joints();
  EXPECT_THROW(used.reset(wide, WorldDescription(), 1, Cell2{59, 0}), std::runtime_error);
  EXPECT_EQ(used.grid(), coarse);
  EXPECT_EQ(used.cell(), (Cell2{11, 11}));
  EXPECT_EQ(used.joints(), q);
  EXPECT_FALSE(used.moveToCell(Cell2{12, 0}).success) << "still the 12 x 12 grid";
}

TEST(Simulator, BadOptionsAndMissingUrdfThrowNamingTheField) {
  auto expectThrowWith = [](const SimOptions& o, const std::string& field) {
    try {
      Simulator sim(kUrdf, o);
      ADD_FAILURE() << "expected std::invalid_argument for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  SimOptions o;
  o.grid.width = 0;
  expectThrowWith(o, "grid.width");
  o = SimOptions();
  o.grid.cell_size_m = -0.02;
  expectThrowWith(o, "grid.cell_size_m");
  o = SimOptions();
  o.start = Cell2{0, 20};
  expectThrowWith(o, "start");
  o = SimOptions();
  o.camera.intrinsics.width = 0;
  expectThrowWith(o, "camera.width_px");
  o = SimOptions();
  o.camera.height_m = std::nan("");
  expectThrowWith(o, "camera.height_m");
  o = SimOptions();
  o.sensor.colour.noise_sigma = -1;
  expectThrowWith(o, "sensor.colour.noise_sigma");
  EXPECT_THROW(Simulator("/no/such/panda.urdf"), std::invalid_argument);
}

}  // namespace
}  // namespace ape::sim

namespace ape::sim {
namespace {

// One Simulator (hence one Bullet world) per thread gives the same frames as one thread.
TEST(Simulator, OneSimulatorPerThreadRendersTheSameFrames) {
  WorldDescription w;
  for (int k = 0; k < 6; ++k)
    w.boxes.push_back(cube(k, k + 1, 0, Eigen::Vector3f(0.9f, 0.1f, 0.1f), kLabelTarget));
  auto run = [&w](std::vector<std::vector<float>>* depths) {
    Simulator sim(kUrdf);
    sim.setWorld(w);
    for (int k = 0; k < 6; ++k) {
      if (!sim.moveToCell(Cell2{k, k}).success) return;
      depths->push_back(sim.render().depth);
    }
  };
  std::vector<std::vector<float>> reference, a, b;
  run(&reference);
  ASSERT_EQ(reference.size(), 6u);
  std::thread ta(run, &a), tb(run, &b);
  ta.join();
  tb.join();
  EXPECT_EQ(a, reference);
  EXPECT_EQ(b, reference);
}


// With the arm's errors on, the camera renders from a true pose off the reported one (what TF
// and a frame's camera_pose say) by the episode's hand-eye error and the move's
// repeatability error; the reported pose is the kinematics' alone. The errors are seeded.
TEST(Simulator, ArmErrorsMoveTheTrueCameraNotTheReportedOne) {
  SimOptions plain;
  plain.start = Cell2{10, 10};
  SimOptions arm = plain;
  arm.sensor.arm.hand_eye_sigma_m = 0.002;
  arm.sensor.arm.hand_eye_sigma_deg = 0.5;
  arm.sensor.arm.repeatability_sigma_m = 0.0002;
  arm.arm_error = true;
  Simulator exact(kUrdf, plain), off(kUrdf, arm), again(kUrdf, arm);
  EXPECT_TRUE(exact.trueCameraPose().isApprox(exact.cameraPose()));
  EXPECT_TRUE(off.cameraPose().isApprox(exact.cameraPose()));
  const double shift = (off.trueCameraPose().translation() - off.cameraPose().translation()).norm();
  EXPECT_GT(shift, 1e-5);
  EXPECT_LT(shift, 0.02);  // about 2 mm per axis
  EXPECT_TRUE(again.trueCameraPose().isApprox(off.trueCameraPose()));  // the same seed
  const RgbdFrame f = off.render();
  EXPECT_TRUE(f.camera_pose.isApprox(off.cameraPose()));
  // A bare table seen from the true pose: its depth is the true height, not the reported one.
  double z = 0.0;
  int n = 0;
  for (float d : f.depth)
    if (std::isfinite(d)) z += d, ++n;
  ASSERT_GT(n, 0);
  const Eigen::Vector3d along = off.trueCameraPose().linear().col(2);
  const double true_height = off.trueCameraPose().translation().z();
  EXPECT_NEAR(z / n, true_height / -along.z(), 0.0005);
  // A move draws a new repeatability error; a reset with another seed a new hand-eye error.
  const Eigen::Isometry3d before = off.cameraPose().inverse() * off.trueCameraPose();
  ASSERT_TRUE(off.moveToCell(Cell2{11, 10}).success);
  ASSERT_TRUE(off.moveToCell(Cell2{10, 10}).success);
  const Eigen::Isometry3d after = off.cameraPose().inverse() * off.trueCameraPose();
  EXPECT_FALSE(after.isApprox(before, 1e-9));
  EXPECT_LT((after.translation() - before.translation()).norm(), 0.003);
  off.reset(off.grid(), WorldDescription(), 77, Cell2{10, 10});
  const Eigen::Isometry3d reseeded = off.cameraPose().inverse() * off.trueCameraPose();
  EXPECT_GT((reseeded.translation() - after.translation()).norm(), 1e-5);
}

}  // namespace
}  // namespace ape::sim
