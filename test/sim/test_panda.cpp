// Panda kinematics: the URDF against the modified DH table of doc/design.md section 12, and the IK over
// the whole reference grid (doc/design.md section 1).
#include <cmath>
#include <iostream>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "active_pose_estimation/sim/panda.h"

namespace ape::sim {
namespace {

const std::string kUrdf = std::string(APE_SOURCE_DIR) + "/urdf/panda.urdf";

PandaKinematics referencePanda() {
  return PandaKinematics(kUrdf, PandaKinematics::basePose({0.20, -0.35, 0.0}, M_PI / 2));
}

// Modified DH (Craig): T_i = RotX(alpha) TransX(a) RotZ(q) TransZ(d).
Eigen::Isometry3d mdh(double a, double d, double alpha, double q) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()));
  T.translate(Eigen::Vector3d(a, 0, 0));
  T.rotate(Eigen::AngleAxisd(q, Eigen::Vector3d::UnitZ()));
  T.translate(Eigen::Vector3d(0, 0, d));
  return T;
}

// The flange pose in the base frame straight from the doc/design.md section 12 table.
Eigen::Isometry3d flangeFromDh(const Joints& q) {
  const double table[7][3] = {{0, 0.333, 0},           {0, 0, -M_PI / 2},
                              {0, 0.316, M_PI / 2},    {0.0825, 0, M_PI / 2},
                              {-0.0825, 0.384, -M_PI / 2}, {0, 0, M_PI / 2},
                              {0.088, 0, M_PI / 2}};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 7; ++i) T = T * mdh(table[i][0], table[i][1], table[i][2], q(i));
  return T * mdh(0, 0.107, 0, 0);
}

double angleBetween(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

TEST(PandaKinematics, LoadsJointNamesAndLimitsOfSpec) {
  const PandaKinematics panda = referencePanda();
  const double lo[7] = {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
  const double hi[7] = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(panda.jointNames()[i], "panda_joint" + std::to_string(i + 1));
    EXPECT_DOUBLE_EQ(panda.lowerLimits()(i), lo[i]);
    EXPECT_DOUBLE_EQ(panda.upperLimits()(i), hi[i]);
  }
}

TEST(PandaKinematics, UrdfMatchesModifiedDhTable) {
  // Base at the table origin so that FK is in the base frame.
  const PandaKinematics panda(kUrdf, Eigen::Isometry3d::Identity());
  std::mt19937_64 rng(7);
  for (int n = 0; n < 200; ++n) {
    Joints q;
    for (int i = 0; i < 7; ++i)
      q(i) = std::uniform_real_distribution<double>(panda.lowerLimits()(i),
                                                    panda.upperLimits()(i))(rng);
    const Eigen::Isometry3d flange = flangeFromDh(q);
    const Eigen::Isometry3d cam = panda.forwardKinematics(q);
    // Camera 0.10 m beyond the flange on its axis, looking along it.
    const Eigen::Vector3d expected_origin = flange * Eigen::Vector3d(0, 0, 0.10);
    EXPECT_LT((cam.translation() - expected_origin).norm(), 1e-9);
    EXPECT_LT((cam.linear().col(2) - flange.linear().col(2)).norm(), 1e-9);
    // Right-handed optical frame.
    EXPECT_LT((cam.linear().col(0).cross(cam.linear().col(1)) - cam.linear().col(2)).norm(), 1e-9);
  }
}

// Joint-limit margin (rad) every cell's solution keeps: see ReachesEveryCellOfTheReferenceGrid.
constexpr double kMinLimitMargin = 0.31;

TEST(PandaKinematics, ReachesEveryCellOfTheReferenceGrid) {
  const PandaKinematics panda = referencePanda();
  const double c = 0.02, h = 0.20;
  double worst_margin = 1e9;
  double worst_pos = 0.0, worst_ang = 0.0;
  Joints seed = panda.homeJoints();
  for (int j = 0; j < 20; ++j) {
    for (int k = 0; k < 20; ++k) {
      const int i = (j % 2 == 0) ? k : 19 - k;  // serpentine, like a search
      const auto q = panda.solveCameraOver((i + 0.5) * c, (j + 0.5) * c, h, seed);
      ASSERT_TRUE(q.has_value()) << "cell (" << i << ", " << j << ")";
      EXPECT_TRUE(panda.withinLimits(*q));
      for (int a = 0; a < 7; ++a) {
        EXPECT_GE((*q)(a), panda.lowerLimits()(a));
        EXPECT_LE((*q)(a), panda.upperLimits()(a));
      }
      const Eigen::Isometry3d want = PandaKinematics::cameraDownPose((i + 0.5) * c, (j + 0.5) * c, h);
      const Eigen::Isometry3d got = panda.forwardKinematics(*q);
      const double dp = (got.translation() - want.translation()).norm();
      const double da = angleBetween(got.linear(), want.linear());
      EXPECT_LT(dp, 1e-3);
      EXPECT_LT(da, 0.5 * M_PI / 180.0);
      worst_pos = std::max(worst_pos, dp);
      worst_ang = std::max(worst_ang, da);
      worst_margin = std::min(worst_margin, panda.limitMargin(*q));
      seed = *q;
    }
  }
  std::cout << "[ sim     ] 400 cells: worst joint-limit margin " << worst_margin
            << " rad, worst position error " << worst_pos << " m, worst angle error " << worst_ang
            << " rad\n";
  // doc/design.md section 1: the IK follows the self-motion away from the limits. A plain
  // elbow-up seed leaves about 0.25 rad at the near edge; the shipped solver about 0.37 (a
  // deterministic figure: no seed, no noise). The bound lies between the two, so that it fails
  // when the self-motion is lost, not when a change moves the worst cell by a hundredth.
  EXPECT_GE(worst_margin, kMinLimitMargin);
}

TEST(PandaKinematics, MarginDoesNotDependOnAPoorSeed) {
  const PandaKinematics panda = referencePanda();
  Joints poor;
  poor << 2.5, 1.5, -2.5, -0.2, 2.5, 0.0, -2.5;
  for (const auto& ij : {std::pair{0, 0}, std::pair{10, 0}, std::pair{19, 19}, std::pair{10, 10}}) {
    const double x = (ij.first + 0.5) * 0.02, y = (ij.second + 0.5) * 0.02;
    const auto q = panda.solveCameraOver(x, y, 0.20, poor);
    ASSERT_TRUE(q.has_value());
    EXPECT_GE(panda.limitMargin(*q), kMinLimitMargin);
  }
}

TEST(PandaKinematics, UnreachableTargetsReturnNulloptWithoutThrowing) {
  const PandaKinematics panda = referencePanda();
  const Joints seed = panda.homeJoints();
  EXPECT_FALSE(panda.solveCameraOver(2.0, 2.0, 0.20, seed).has_value());      // too far
  EXPECT_FALSE(panda.solveCameraOver(0.20, 0.20, 1.50, seed).has_value());    // too high
  EXPECT_FALSE(panda.solveCameraOver(std::nan(""), 0.1, 0.2, seed).has_value());
  Joints bad_seed = seed;
  bad_seed(2) = std::nan("");
  EXPECT_FALSE(panda.solveCameraOver(0.1, 0.1, 0.2, bad_seed).has_value());
}

TEST(PandaKinematics, MissingUrdfThrowsInvalidArgument) {
  EXPECT_THROW(PandaKinematics("/nonexistent/panda.urdf", Eigen::Isometry3d::Identity()),
               std::invalid_argument);
  EXPECT_THROW(PandaKinematics("", Eigen::Isometry3d::Identity()), std::invalid_argument);
}

}  // namespace
}  // namespace ape::sim
