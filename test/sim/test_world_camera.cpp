// World ray casts and the RGB-D camera against exact, hand-written geometry.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "active_pose_estimation/sim/panda.h"
#include "active_pose_estimation/sim/rgbd_camera.h"
#include "active_pose_estimation/sim/world.h"

namespace ape::sim {
namespace {

constexpr double kCell = 0.02;
const GridSpec kGrid;  // the reference grid, cells of kCell
const Eigen::Vector3f kRed(0.9f, 0.1f, 0.1f);
const Eigen::Vector3f kBlue(0.1f, 0.2f, 0.9f);

// Independent reference: the nearest entry of the ray into any box, by brute force.
double exactDepth(const std::vector<Box>& boxes, const Eigen::Vector3d& o,
                  const Eigen::Vector3d& d, int* label) {
  double best = std::numeric_limits<double>::infinity();
  *label = -1;
  for (const Box& b : boxes) {
    double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
    bool miss = false;
    for (int a = 0; a < 3 && !miss; ++a) {
      const double lo = b.center_m(a) - b.half_extents_m(a), hi = b.center_m(a) + b.half_extents_m(a);
      if (std::abs(d(a)) < 1e-300) {
        miss = o(a) < lo || o(a) > hi;
        continue;
      }
      double ta = (lo - o(a)) / d(a), tb = (hi - o(a)) / d(a);
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      miss = t0 > t1;
    }
    if (!miss && t0 < best) {
      best = t0;
      *label = b.label;
    }
  }
  return best;
}

WorldDescription testScene() {
  WorldDescription w;
  // An "L" of target cubes, a two-high distractor, an obstacle, and a taller box.
  w.boxes.push_back(cellCube(kGrid, Cell3{5, 5, 0}, kRed, kLabelTarget));
  w.boxes.push_back(cellCube(kGrid, Cell3{5, 6, 0}, kRed, kLabelTarget));
  w.boxes.push_back(cellCube(kGrid, Cell3{6, 5, 0}, kRed, kLabelTarget));
  w.boxes.push_back(cellCube(kGrid, Cell3{7, 7, 0}, kBlue, kLabelDistractor));
  w.boxes.push_back(cellCube(kGrid, Cell3{7, 7, 1}, kBlue, kLabelDistractor));
  w.boxes.push_back(cellCube(kGrid, Cell3{3, 6, 0}, Eigen::Vector3f(0.4f, 0.4f, 0.4f), kLabelObstacle));
  Box tall;
  tall.center_m = Eigen::Vector3d(0.09, 0.15, 0.04);
  tall.half_extents_m = Eigen::Vector3d(0.01, 0.03, 0.04);
  tall.label = kLabelObstacle;
  w.boxes.push_back(tall);
  return w;
}

SensorProfile noNoise() {
  SensorProfile n;
  n.depth.constant_sigma_m = 0.0;
  n.colour.noise_sigma = 0.0;
  return n;
}

TEST(World, RayBoxSlabTest) {
  Box b;
  b.center_m = Eigen::Vector3d(0, 0, 0.01);
  b.half_extents_m = Eigen::Vector3d::Constant(0.01);
  auto hit = intersectRayBox(Eigen::Vector3d(0.005, 0, 0.2), Eigen::Vector3d(0, 0, -1), b, 0, 10);
  ASSERT_TRUE(hit);
  EXPECT_DOUBLE_EQ(hit->first, 0.18);
  EXPECT_EQ(hit->second, Eigen::Vector3d(0, 0, 1));
  EXPECT_FALSE(intersectRayBox(Eigen::Vector3d(0.02, 0, 0.2), Eigen::Vector3d(0, 0, -1), b, 0, 10));
  EXPECT_FALSE(intersectRayBox(Eigen::Vector3d(0.0, 0, 0.2), Eigen::Vector3d(0, 0, 1), b, 0, 10));
  EXPECT_FALSE(intersectRayBox(Eigen::Vector3d(0.005, 0, 0.2), Eigen::Vector3d(0, 0, -1), b, 0, 0.1));
  hit = intersectRayBox(Eigen::Vector3d(-0.1, 0, 0.01), Eigen::Vector3d(1, 0, 0), b, 0, 10);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->first, 0.09, 1e-15);
  EXPECT_EQ(hit->second, Eigen::Vector3d(-1, 0, 0));
}

TEST(World, RejectsInvalidDescriptionsNamingTheField) {
  WorldDescription w;
  w.table_size_x_m = 0.0;
  try {
    World world(w);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("table_size_x_m"), std::string::npos);
  }
  WorldDescription w2;
  Box b;
  b.half_extents_m = Eigen::Vector3d(0.01, -0.01, 0.01);
  w2.boxes.push_back(b);
  try {
    World world(w2);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("boxes[0].half_extents_m"), std::string::npos);
  }
}

TEST(World, BroadphaseCastAgreesWithBulletAndBruteForce) {
  const World world(testScene());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(-0.05, 0.45), uz(0.10, 0.5), ud(-1.0, 1.0);
  int hits = 0;
  double worst_bullet = 0.0;
  for (int n = 0; n < 5000; ++n) {
    const Eigen::Vector3d o(ux(rng), ux(rng), uz(rng));
    const Eigen::Vector3d d(ud(rng), ud(rng), -std::abs(ud(rng)) - 0.3);  // origins above every box
    int label = -1;
    const double exact = exactDepth(world.boxes(), o, d, &label);
    const auto mine = world.castRay(o, d, 100.0);
    const auto bullet = world.castRayBullet(o, d, 100.0);
    ASSERT_EQ(mine.has_value(), std::isfinite(exact));
    if (!mine) continue;
    ++hits;
    EXPECT_NEAR(mine->t * d.norm(), exact * d.norm(), 1e-9);
    EXPECT_EQ(mine->label, label);
    ASSERT_TRUE(bullet.has_value());
    EXPECT_NEAR(bullet->t * d.norm(), exact * d.norm(), 1e-3);  // Bullet's own narrowphase
    EXPECT_EQ(bullet->label, label);
    worst_bullet = std::max(worst_bullet, std::abs(bullet->t - exact) * d.norm());
  }
  EXPECT_GT(hits, 3000);  // most rays hit the table or a box
  std::cout << "[ sim     ] " << hits << " hits; Bullet rayTest (double) worst depth error " << worst_bullet << " m\n";
}

TEST(RgbdCamera, DepthMatchesExactGeometryForEveryPixel) {
  const World world(testScene());
  RgbdCamera camera(Intrinsics(), noNoise());
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uxy(0.0, 0.40), utilt(-0.3, 0.3);
  for (int view = 0; view < 12; ++view) {
    Eigen::Isometry3d pose = PandaKinematics::cameraDownPose(uxy(rng), uxy(rng), 0.20);
    if (view >= 6) {  // tilted views see the sides of the cubes
      pose.linear() = (Eigen::AngleAxisd(utilt(rng), Eigen::Vector3d::UnitX()) *
                       Eigen::AngleAxisd(utilt(rng), Eigen::Vector3d::UnitY()))
                          .toRotationMatrix() *
                      pose.linear();
    }
    const RgbdFrame f = camera.render(world, pose);
    ASSERT_EQ(f.depth.size(), 64u * 64u);
    for (int v = 0; v < 64; ++v) {
      for (int u = 0; u < 64; ++u) {
        const int p = f.index(u, v);
        const Eigen::Vector3d ray((u + 0.5 - 32.0) / 128.0, (v + 0.5 - 32.0) / 128.0, 1.0);
        int label = -1;
        const double z = exactDepth(world.boxes(), pose.translation(), pose.linear() * ray, &label);
        ASSERT_TRUE(std::isfinite(z));
        EXPECT_NEAR(f.depth[p], z, 1e-3) << "pixel " << u << "," << v << " view " << view;
        EXPECT_EQ(f.label[p], label);
        const Eigen::Vector3d point = f.points[p].cast<double>();
        EXPECT_LT((point - z * ray).norm(), 1e-5);
      }
    }
  }
}

TEST(RgbdCamera, TargetCubeFillsTheCentreSeenFromAbove) {
  WorldDescription w;
  const int ci = 8, cj = 13;
  w.boxes.push_back(cellCube(kGrid, Cell3{ci, cj, 0}, kRed, kLabelTarget));
  const World world(w);
  RgbdCamera camera(Intrinsics(), noNoise());
  const Eigen::Isometry3d pose =
      PandaKinematics::cameraDownPose((ci + 0.5) * kCell, (cj + 0.5) * kCell, 0.20);
  const RgbdFrame f = camera.render(world, pose);
  // The cube top (0.18 m away, 0.02 m wide) spans 0.02 / 0.18 * 128 = 14.2 px around the
  // centre: pixels 25..38 in each direction.
  int target_pixels = 0;
  for (int v = 0; v < 64; ++v) {
    for (int u = 0; u < 64; ++u) {
      const int p = f.index(u, v);
      const bool central = u >= 26 && u <= 37 && v >= 26 && v <= 37;
      const bool outside = u < 24 || u > 39 || v < 24 || v > 39;
      if (central) {
        EXPECT_EQ(f.label[p], kLabelTarget) << u << "," << v;
      }
      if (outside) {
        EXPECT_EQ(f.label[p], kLabelTable) << u << "," << v;
      }
      if (f.label[p] != kLabelTarget) continue;
      ++target_pixels;
      const Eigen::Vector3d in_table = pose * f.points[p].cast<double>();
      EXPECT_GE(in_table.x(), ci * kCell - 1e-6);
      EXPECT_LE(in_table.x(), (ci + 1) * kCell + 1e-6);
      EXPECT_GE(in_table.y(), cj * kCell - 1e-6);
      EXPECT_LE(in_table.y(), (cj + 1) * kCell + 1e-6);
      EXPECT_NEAR(in_table.z(), kCell, 1e-6);
      EXPECT_NEAR(f.depth[p], 0.18, 1e-6);
      // Lit from straight above: the top face shows its full colour.
      EXPECT_NEAR(f.rgb[3 * p + 0], std::lround(255 * 0.9), 1);
      EXPECT_NEAR(f.rgb[3 * p + 2], std::lround(255 * 0.1), 1);
      EXPECT_EQ(f.point_rgb[p] >> 16, f.rgb[3 * p]);
    }
  }
  EXPECT_NEAR(target_pixels, 14 * 14, 2 * 14 + 1);
  // Image orientation: optical x = table +x, so a cube east of the cell appears to the right.
  WorldDescription w2;
  w2.boxes.push_back(cellCube(kGrid, Cell3{ci + 1, cj, 0}, kRed, kLabelTarget));
  const RgbdFrame f2 = camera.render(World(w2), pose);
  EXPECT_EQ(f2.label[f2.index(32 + 20, 32)], kLabelTarget);
  // ... and optical y = table -y: a cube north of the cell appears at the top.
  WorldDescription w3;
  w3.boxes.push_back(cellCube(kGrid, Cell3{ci, cj + 1, 0}, kRed, kLabelTarget));
  const RgbdFrame f3 = camera.render(World(w3), pose);
  EXPECT_EQ(f3.label[f3.index(32, 32 - 20)], kLabelTarget);
  EXPECT_EQ(f3.label[f3.index(32, 32 + 20)], kLabelTable);
}

TEST(RgbdCamera, NanWhereNothingIsHit) {
  const World world(testScene());
  RgbdCamera camera(Intrinsics(), noNoise());
  Eigen::Isometry3d up = Eigen::Isometry3d::Identity();  // optical z = table +z: sky
  up.translation() = Eigen::Vector3d(0.2, 0.2, 0.2);
  const RgbdFrame f = camera.render(world, up);
  for (std::size_t p = 0; p < f.depth.size(); ++p) {
    EXPECT_TRUE(std::isnan(f.depth[p]));
    EXPECT_TRUE(std::isnan(f.points[p].x()));
    EXPECT_EQ(f.label[p], kLabelNone);
  }
}

TEST(RgbdCamera, SameSeedSameNoisyFrame) {
  const World world(testScene());
  const Eigen::Isometry3d pose = PandaKinematics::cameraDownPose(0.11, 0.12, 0.20);
  const SensorProfile ideal;  // defaults: 1 mm depth, 0.02 colour
  RgbdCamera a(Intrinsics(), ideal, 42), b(Intrinsics(), ideal, 42);
  RgbdCamera c(Intrinsics(), ideal, 43);
  const RgbdFrame fa = a.render(world, pose), fb = b.render(world, pose), fc = c.render(world, pose);
  EXPECT_EQ(fa.rgb, fb.rgb);
  EXPECT_EQ(fa.depth, fb.depth);
  EXPECT_NE(fa.depth, fc.depth);
  EXPECT_NE(fa.rgb, fc.rgb);
  // The noise has the configured spread.
  RgbdCamera exact(Intrinsics(), noNoise());
  const RgbdFrame f0 = exact.render(world, pose);
  double sum2 = 0.0;
  for (std::size_t p = 0; p < fa.depth.size(); ++p) sum2 += std::pow(fa.depth[p] - f0.depth[p], 2);
  EXPECT_NEAR(std::sqrt(sum2 / fa.depth.size()), 0.001, 0.0001);
  // Reseeding replays.
  a.reseed(42);
  EXPECT_EQ(a.render(world, pose).depth, fa.depth);
}

TEST(RgbdCamera, ReferenceIntrinsicsAndValidation) {
  const Intrinsics K = intrinsicsFromFootprint(64, 64, 0.10, 0.20);
  EXPECT_DOUBLE_EQ(K.fx, 128.0);
  EXPECT_DOUBLE_EQ(K.cx, 32.0);
  Intrinsics bad;
  bad.fx = 0.0;
  EXPECT_THROW(RgbdCamera(bad, SensorProfile()), std::invalid_argument);
  SensorProfile bad_noise;
  bad_noise.depth.constant_sigma_m = -1.0;
  EXPECT_THROW(RgbdCamera(Intrinsics(), bad_noise), std::invalid_argument);
}

}  // namespace
}  // namespace ape::sim
