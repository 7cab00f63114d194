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
constexpr double kCell = 0.02;

void expectPoseOverCell(const Simulator& sim, int i, int j) {
  const Eigen::Isometry3d want =
      PandaKinematics::cameraDownPose((i + 0.5) * kCell, (j + 0.5) * kCell, 0.20);
  const Eigen::Isometry3d got = sim.cameraPose();
  EXPECT_LT((got.translation() - want.translation()).norm(), 1e-3);
  EXPECT_LT(Eigen::AngleAxisd(got.linear().transpose() * want.linear()).angle(),
            0.5 * M_PI / 180.0);
  // cameraPose() is the forward kinematics of the joints reached.
  EXPECT_TRUE(got.isApprox(sim.kinematics().forwardKinematics(sim.joints()), 1e-12));
}

TEST(Simulator, StartsOverCellZeroAndTheStartIsSettable) {
  Simulator sim(kUrdf);
  EXPECT_EQ(sim.cell(), (GridCell{0, 0}));
  expectPoseOverCell(sim, 0, 0);
  SimOptions options;
  options.start_i = 12;
  options.start_j = 17;
  Simulator sim2(kUrdf, options);
  EXPECT_EQ(sim2.cell(), (GridCell{12, 17}));
  expectPoseOverCell(sim2, 12, 17);
}

TEST(Simulator, WalksTheWholeGrid) {
  Simulator sim(kUrdf);
  for (int j = 0; j < 20; ++j) {
    for (int k = 0; k < 20; ++k) {
      const int i = (j % 2 == 0) ? k : 19 - k;
      const MoveResult r = sim.moveToCell(i, j);
      ASSERT_TRUE(r.success) << r.message;
      EXPECT_EQ(sim.cell(), (GridCell{i, j}));
      expectPoseOverCell(sim, i, j);
      EXPECT_TRUE(sim.kinematics().withinLimits(sim.joints()));
    }
  }
}

TEST(Simulator, RefusesMovesOffTheGridAndChangesNothing) {
  SimOptions options;
  options.start_i = 19;
  options.start_j = 0;
  Simulator sim(kUrdf, options);
  const Joints q = sim.joints();
  const Eigen::Isometry3d pose = sim.cameraPose();
  for (const auto& ij : {std::pair{20, 0}, std::pair{19, -1}, std::pair{-1, 5}, std::pair{3, 20}}) {
    const MoveResult r = sim.moveToCell(ij.first, ij.second);
    EXPECT_FALSE(r.success);
    EXPECT_NE(r.message.find("off the 20 x 20 grid"), std::string::npos) << r.message;
    EXPECT_EQ(sim.cell(), (GridCell{19, 0}));
    EXPECT_EQ(sim.joints(), q);
    EXPECT_TRUE(sim.cameraPose().isApprox(pose, 0.0));
  }
}

TEST(Simulator, RefusesUnreachableCellsAndChangesNothing) {
  SimOptions options;
  options.grid_width = 60;  // cells out to 1.2 m: beyond the arm's reach
  Simulator sim(kUrdf, options);
  const Joints q = sim.joints();
  const MoveResult r = sim.moveToCell(59, 0);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("out of the arm's reach"), std::string::npos) << r.message;
  EXPECT_EQ(sim.cell(), (GridCell{0, 0}));
  EXPECT_EQ(sim.joints(), q);
}

TEST(Simulator, TargetSeenFromAboveLandsInItsCell) {
  SimOptions options;
  options.noise.depth_sigma_m = 0.0;
  options.noise.colour_sigma = 0.0;
  Simulator sim(kUrdf, options);
  WorldDescription w;
  const int ti = 14, tj = 3;
  w.boxes.push_back(cellCube(ti, tj, 0, kCell, Eigen::Vector3f(0.9f, 0.1f, 0.1f), kLabelTarget));
  w.boxes.push_back(cellCube(2, 2, 0, kCell, Eigen::Vector3f(0.1f, 0.1f, 0.9f), kLabelDistractor));
  sim.setWorld(w);
  ASSERT_TRUE(sim.moveToCell(ti, tj).success);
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
  ASSERT_TRUE(sim.moveToCell(2, 2).success);
  EXPECT_EQ(sim.render().label[32 * 64 + 32], kLabelDistractor);
}

TEST(Simulator, SameSeedSameFrames) {
  SimOptions options;
  options.noise.seed = 5;
  Simulator a(kUrdf, options), b(kUrdf, options);
  WorldDescription w;
  w.boxes.push_back(cellCube(1, 1, 0, kCell, Eigen::Vector3f(0.9f, 0.1f, 0.1f), kLabelTarget));
  a.setWorld(w);
  b.setWorld(w);
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(a.moveToCell(k, 1).success);
    ASSERT_TRUE(b.moveToCell(k, 1).success);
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
  for (int i = 0; i <= 13; ++i) ASSERT_TRUE(a.moveToCell(i, 0).success);
  for (int j = 1; j <= 6; ++j) ASSERT_TRUE(a.moveToCell(13, j).success);
  for (int j = 19; j >= 6; --j) ASSERT_TRUE(b.moveToCell(0, j).success);
  for (int i = 1; i <= 13; ++i) ASSERT_TRUE(b.moveToCell(i, 6).success);
  EXPECT_EQ(a.cell(), b.cell());
  EXPECT_EQ(a.joints(), b.joints());
  EXPECT_TRUE(a.cameraPose().isApprox(b.cameraPose(), 0.0));
  expectPoseOverCell(a, 13, 6);
}

// reset() leaves a used Simulator in the state of a new one: the same frames follow.
TEST(Simulator, ResetGivesTheFramesOfANewSimulator) {
  WorldDescription w1, w2;
  w1.boxes.push_back(cellCube(1, 1, 0, kCell, Eigen::Vector3f(0.9f, 0.1f, 0.1f), kLabelTarget));
  w2.boxes.push_back(cellCube(4, 3, 0, kCell, Eigen::Vector3f(0.1f, 0.1f, 0.9f), kLabelTarget));
  SimOptions options;
  options.noise.seed = 9;
  options.start_i = 3;
  options.start_j = 2;
  Simulator fresh(kUrdf, options);
  fresh.setWorld(w2);

  SimOptions other;
  other.noise.seed = 4;
  Simulator used(kUrdf, other);
  used.setWorld(w1);
  for (int k = 0; k < 5; ++k) {
    ASSERT_TRUE(used.moveToCell(k, 1).success);
    used.render();
  }
  used.reset(w2, 9, 3, 2);
  EXPECT_EQ(used.cell(), (GridCell{3, 2}));
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(used.joints(), fresh.joints());
    const RgbdFrame fu = used.render(), ff = fresh.render();
    EXPECT_EQ(fu.rgb, ff.rgb);
    EXPECT_EQ(fu.depth, ff.depth);
    ASSERT_TRUE(used.moveToCell(3 + k + 1, 2).success);
    ASSERT_TRUE(fresh.moveToCell(3 + k + 1, 2).success);
  }
  // A start off the grid, or a bad scene, throws and changes nothing.
  const GridCell before = used.cell();
  EXPECT_THROW(used.reset(w1, 1, 20, 0), std::invalid_argument);
  WorldDescription bad;
  bad.table_size_x_m = 0.0;
  EXPECT_THROW(used.reset(bad, 1, 0, 0), std::invalid_argument);
  EXPECT_EQ(used.cell(), before);
  EXPECT_EQ(used.world().boxes().size(), w2.boxes.size() + 1);  // still w2 (and the table)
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
  o.grid_width = 0;
  expectThrowWith(o, "grid_width");
  o = SimOptions();
  o.cell_size_m = -0.02;
  expectThrowWith(o, "cell_size_m");
  o = SimOptions();
  o.start_j = 20;
  expectThrowWith(o, "start_j");
  o = SimOptions();
  o.intrinsics.width = 0;
  expectThrowWith(o, "width_px");  // "intrinsics: camera.width_px: ..."
  o = SimOptions();
  o.noise.colour_sigma = -1;
  expectThrowWith(o, "noise.colour_sigma");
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
    w.boxes.push_back(cellCube(k, k + 1, 0, kCell, Eigen::Vector3f(0.9f, 0.1f, 0.1f), kLabelTarget));
  auto run = [&w](std::vector<std::vector<float>>* depths) {
    Simulator sim(kUrdf);
    sim.setWorld(w);
    for (int k = 0; k < 6; ++k) {
      if (!sim.moveToCell(k, k).success) return;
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

}  // namespace
}  // namespace ape::sim
