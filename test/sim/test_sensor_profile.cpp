// Sensor profiles: the shipped files, their refusals, and what each part of a profile does to
// a rendered frame, against hand-built geometry.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "active_pose_estimation/core/yaml_util.h"
#include "active_pose_estimation/sim/panda.h"
#include "active_pose_estimation/sim/rgbd_camera.h"
#include "active_pose_estimation/sim/sensor_profile.h"
#include "active_pose_estimation/sim/world.h"

namespace ape::sim {
namespace {

const std::string kSource = APE_SOURCE_DIR;
const GridSpec kGrid;

SensorProfile shipped(const std::string& name) {
  return loadSensorProfileFile(sensorProfilePath(name, kSource));
}

// The camera straight down over (x, y) at height h.
Eigen::Isometry3d down(double x, double y, double h) {
  return PandaKinematics::cameraDownPose(x, y, h);
}

// The (finite) depths of a frame and their RMS about `truth`.
double rmsAbout(const RgbdFrame& f, double truth, int* finite = nullptr) {
  double sum2 = 0.0;
  int n = 0;
  for (float z : f.depth)
    if (std::isfinite(z)) {
      sum2 += (z - truth) * (z - truth);
      ++n;
    }
  if (finite) *finite = n;
  return n ? std::sqrt(sum2 / n) : 0.0;
}

TEST(SensorProfile, TheShippedProfilesLoadAndIdealIsTheCompiledInDefault) {
  const SensorProfile ideal = shipped("ideal"), fallback;
  EXPECT_EQ(ideal.name, fallback.name);
  EXPECT_EQ(ideal.depth.constant_sigma_m, fallback.depth.constant_sigma_m);
  EXPECT_FALSE(ideal.depth.stereo());
  EXPECT_EQ(ideal.depth.min_range_m, fallback.depth.min_range_m);
  EXPECT_EQ(ideal.depth.max_range_m, fallback.depth.max_range_m);
  EXPECT_EQ(ideal.depth.flying_pixel_probability, 0.0);
  EXPECT_EQ(ideal.colour.noise_sigma, fallback.colour.noise_sigma);
  EXPECT_EQ(ideal.colour.ambient, fallback.colour.ambient);
  EXPECT_EQ(ideal.colour.diffuse, fallback.colour.diffuse);
  EXPECT_EQ(ideal.colour.light_elevation_min_deg, 90.0);
  EXPECT_FALSE(ideal.colour.cast_shadows);
  for (const char* name : {"d405", "d435"}) {
    const SensorProfile p = shipped(name);
    EXPECT_EQ(p.name, name);
    EXPECT_TRUE(p.depth.stereo()) << name;
    EXPECT_GT(p.depth.min_range_m, 0.0) << name;
    EXPECT_TRUE(p.colour.cast_shadows) << name;
  }
  // The D435's depth mode (424 px across 87 deg) has a focal length of about 224 px.
  EXPECT_NEAR(shipped("d435").depth.focal_px, 223.7, 0.5);
  EXPECT_EQ(shipped("d435").depth_mode, "424x240");
}

TEST(SensorProfile, EveryShippedProfileLoadsUnderItsOwnName) {
  int profiles = 0;
  for (const auto& e : std::filesystem::directory_iterator(kSource + "/config/sensors")) {
    if (e.path().extension() != ".yaml") continue;
    const SensorProfile p = loadSensorProfileFile(e.path().string());
    EXPECT_EQ(p.name, e.path().stem().string()) << e.path();
    ++profiles;
  }
  EXPECT_GE(profiles, 3);
}

TEST(SensorProfile, BadProfilesAreRefusedByField) {
  auto refused = [](const std::string& text, const std::string& field) {
    try {
      loadSensorProfileString(text, "test");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  refused("name: x\ndepth: {baseline_m: 0.05}\n", "depth.mode");
  refused("name: x\ndepth: {mode: {width_px: 424, height_px: 240, hfov_deg: 87}, baseline_m: "
          "0.05}\n",
          "depth.subpixel_px");
  refused("name: x\ndepth: {stereo_shadow: true}\n", "depth.stereo_shadow");
  refused("name: x\ndepth: {min_range_m: 0.5, max_range_m: 0.2}\n", "depth.max_range_m");
  refused("name: x\ndepth: {constant_sigma_m: .nan}\n", "depth.constant_sigma_m");
  refused("name: x\ndepth: {constant_sigma_m: -1}\n", "depth.constant_sigma_m");
  refused("name: x\ndepth: {flying_pixel_probability: 1.5}\n", "depth.flying_pixel_probability");
  refused("name: x\ndepth: {max_incidence_deg: 0}\n", "depth.max_incidence_deg");
  refused("name: x\ndepth: {mode: {width_px: 0, height_px: 240, hfov_deg: 87}}\n", "depth.mode");
  refused("name: x\ndepth: {mode: {width_px: 424, height_px: 240, hfov_deg: 180}}\n", "hfov_deg");
  refused("name: x\ndepth: {lateral_sigma_px: 0.3}\n", "depth.lateral_sigma_px");
  refused("name: x\ncolour: {light_elevation_deg: [80, 40]}\n", "colour.light_elevation_deg");
  refused("name: x\ncolour: {light_elevation_deg: [0, 40]}\n", "colour.light_elevation_deg");
  refused("name: x\ncolour: {light_elevation_deg: [1, 2, 3]}\n", "colour.light_elevation_deg");
  refused("name: x\ncolour: {registration_offset_px: [1, 0]}\n", "colour.registration_offset_px");
  refused("name: x\ncolour: {ambient: 0, diffuse: 0}\n", "colour.ambient");
  refused("name: x\ncolour: {shadows: true}\n", "colour.shadows");
  refused("name: x\narm: {hand_eye_sigma_m: 0.1}\n", "arm");
  refused("name: x\narm: {repeatability_sigma_deg: -1}\n", "arm.repeatability_sigma_deg");
  refused("name: x\narm: {offset: 1}\n", "arm.offset");
  refused("name: ''\n", "name");
  refused("name: x\nlens: {}\n", "lens");
  refused("[1, 2]\n", "<root>");
  EXPECT_THROW(sensorProfilePath("no_such_sensor", kSource), std::invalid_argument);
  EXPECT_THROW(sensorProfilePath("/no/such/file.yaml", kSource), std::invalid_argument);
  EXPECT_THROW(sensorProfilePath("", kSource), std::invalid_argument);
  EXPECT_EQ(sensorProfilePath("d405", kSource), kSource + "/config/sensors/d405.yaml");
}

TEST(SensorProfile, StereoDepthNoiseFollowsItsFormulaAtThreeRanges) {
  // A bare table seen square-on: every pixel's true depth is the height. Without the depth
  // unit (which would add its own quantisation) the RMS about the truth is the formula's
  // z^2 s / (f b), for the stereo profiles' own focal length and baseline.
  const World table;
  for (const char* name : {"d405", "d435"}) {
    SensorProfile p = shipped(name);
    p.depth.depth_unit_m = 0.0;
    RgbdCamera camera(Intrinsics(), p, 7);
    for (double h : {0.15, 0.25, 0.40}) {
      int finite = 0;
      const double rms = rmsAbout(camera.render(table, down(0.2, 0.2, h)), h, &finite);
      const double want = p.depth.sigmaAt(h);
      std::printf("[ measured ] %s at %.2f m: depth RMS %.3f mm, formula %.3f mm\n", name, h,
                  1e3 * rms, 1e3 * want);
      EXPECT_EQ(finite, 64 * 64) << name << " at " << h;
      EXPECT_NEAR(rms, want, 0.1 * want) << name << " at " << h;
    }
  }
}

TEST(SensorProfile, DepthUnitQuantisesAndTheRangeLimitsDropReturns) {
  WorldDescription w;
  Box tall;  // 2 cm wide, its top 0.06 m below a camera at 0.20 m (no side face in view)
  tall.center_m = Eigen::Vector3d(0.20, 0.20, 0.07);
  tall.half_extents_m = Eigen::Vector3d(0.01, 0.01, 0.07);
  w.boxes.push_back(tall);
  const World world(w);
  SensorProfile p = shipped("d405");
  p.depth.min_range_m = 0.08;
  p.depth.flying_pixel_probability = 0.0;
  RgbdCamera camera(Intrinsics(), p, 3);
  const RgbdFrame f = camera.render(world, down(0.20, 0.20, 0.20));
  int top = 0, top_returned = 0, table_returned = 0;
  for (int px = 0; px < 64 * 64; ++px) {
    if (f.label[px] == kLabelObstacle) {  // the top face
      ++top;
      top_returned += std::isfinite(f.depth[px]);
    }
    if (f.label[px] == kLabelTable && std::isfinite(f.depth[px])) {
      ++table_returned;
      const double units = f.depth[px] / p.depth.depth_unit_m;
      EXPECT_NEAR(units, std::round(units), 1e-3) << px;
    }
  }
  EXPECT_GT(top, 100);
  EXPECT_EQ(top_returned, 0) << "the box top is nearer than the minimum range";
  EXPECT_GT(table_returned, 500);
  // Beyond the maximum range nothing returns.
  int finite = 0;
  rmsAbout(camera.render(World(), down(0.2, 0.2, 0.6)), 0.6, &finite);
  EXPECT_EQ(finite, 0);
}

// A box 6 cm tall in the middle of the view: depth edges on all four sides.
World boxWorld() {
  WorldDescription w;
  Box b;
  b.center_m = Eigen::Vector3d(0.20, 0.20, 0.03);
  b.half_extents_m = Eigen::Vector3d(0.02, 0.02, 0.03);
  b.rgb = Eigen::Vector3f(0.85f, 0.1f, 0.1f);
  b.label = kLabelTarget;
  w.boxes.push_back(b);
  return World(w);
}

SensorProfile stereoOnly(bool shadow) {
  SensorProfile p = shipped("d405");
  p.depth.stereo_shadow = shadow;
  p.depth.flying_pixel_probability = 0.0;
  p.depth.lateral_sigma_px = 0.0;
  p.depth.max_incidence_deg = 90.0;
  return p;
}

TEST(SensorProfile, TheStereoShadowFallsOnTheSideAwayFromTheSecondImager) {
  const World world = boxWorld();
  const Eigen::Isometry3d pose = down(0.20, 0.20, 0.20);
  RgbdCamera with(Intrinsics(), stereoOnly(true), 5), without(Intrinsics(), stereoOnly(false), 5);
  const RgbdFrame a = with.render(world, pose), b = without.render(world, pose);
  int shadowed = 0, box_left = 64, box_right = -1;
  for (int px = 0; px < 64 * 64; ++px)
    if (b.label[px] == kLabelTarget) {
      box_left = std::min(box_left, px % 64);
      box_right = std::max(box_right, px % 64);
    }
  for (int px = 0; px < 64 * 64; ++px) {
    if (std::isfinite(a.depth[px]) || !std::isfinite(b.depth[px])) continue;
    ++shadowed;
    EXPECT_EQ(b.label[px], kLabelTable) << px;
    // The second imager is at +x (image right): it cannot see the table just left of the box,
    // in a band b (0.20 - 0.14) / 0.14 = 7.7 mm wide on the table, 4.9 px at 0.20 m.
    EXPECT_LT(px % 64, box_left) << px;
    EXPECT_GE(px % 64, box_left - 6) << px;
  }
  EXPECT_GT(shadowed, 20);
  EXPECT_LT(box_left, box_right);
}

TEST(SensorProfile, FlyingPixelsTakeDepthsBetweenTheTwoSidesOfAnEdge) {
  const World world = boxWorld();
  const Eigen::Isometry3d pose = down(0.20, 0.20, 0.20);
  SensorProfile p = stereoOnly(false);
  p.depth.flying_pixel_probability = 1.0;
  RgbdCamera flying(Intrinsics(), p, 5), clean(Intrinsics(), stereoOnly(false), 5);
  const RgbdFrame a = flying.render(world, pose), b = clean.render(world, pose);
  int mixed = 0;
  for (int px = 0; px < 64 * 64; ++px) {
    if (std::abs(a.depth[px] - b.depth[px]) < 1e-4) continue;
    ++mixed;
    // Between the box top (0.14 m away) and the table (0.20 m).
    EXPECT_GT(a.depth[px], 0.14 - 0.002) << px;
    EXPECT_LT(a.depth[px], 0.20 + 0.002) << px;
    EXPECT_TRUE(std::isfinite(a.points[px].z()));
  }
  // Every pixel on either side of the box's outline, and no other: the box is 37 px across
  // at 0.14 m, so its outline has about 2 x 4 x 37 pixels.
  EXPECT_GT(mixed, 2 * 4 * 33);
  EXPECT_LT(mixed, 2 * 4 * 40);
}

TEST(SensorProfile, GrazingSurfacesReturnNothing) {
  // Off to one side the box's side face is seen at about 80 deg from its normal.
  const World world = boxWorld();
  const Eigen::Isometry3d pose = down(0.245, 0.20, 0.20);
  SensorProfile p = stereoOnly(false);
  RgbdCamera all(Intrinsics(), p, 5);
  p.depth.max_incidence_deg = 60.0;
  RgbdCamera limited(Intrinsics(), p, 5);
  const RgbdFrame a = all.render(world, pose), b = limited.render(world, pose);
  int side = 0, side_returned = 0;
  for (int px = 0; px < 64 * 64; ++px) {
    if (a.label[px] != kLabelTarget || !std::isfinite(a.depth[px])) continue;
    // A side face pixel: deeper than the top face.
    if (a.depth[px] < 0.145) continue;
    ++side;
    side_returned += std::isfinite(b.depth[px]);
  }
  EXPECT_GT(side, 10);
  EXPECT_EQ(side_returned, 0);
}

TEST(SensorProfile, CastShadowsDarkenTheTableAndTheEpisodeDrawsTheLight) {
  const World world = boxWorld();
  const Eigen::Isometry3d pose = down(0.20, 0.20, 0.20);
  SensorProfile p;
  p.colour.noise_sigma = 0.0;
  p.colour.light_elevation_min_deg = p.colour.light_elevation_max_deg = 45.0;
  p.colour.cast_shadows = true;
  RgbdCamera shadows(Intrinsics(), p, 11);
  p.colour.cast_shadows = false;
  RgbdCamera none(Intrinsics(), p, 11);
  EXPECT_EQ(shadows.towardsLight(), none.towardsLight());  // the same seed, the same light
  EXPECT_NEAR(shadows.towardsLight().z(), std::sqrt(0.5), 1e-12);
  const RgbdFrame a = shadows.render(world, pose), b = none.render(world, pose);
  int darker = 0;
  for (int px = 0; px < 64 * 64; ++px) {
    if (a.label[px] != kLabelTable) continue;
    EXPECT_LE(a.rgb[3 * px], b.rgb[3 * px]);
    if (a.rgb[3 * px] + 10 < b.rgb[3 * px]) {
      ++darker;
      // The shadowed table has ambient light only: 0.8 * 0.45 of white.
      EXPECT_NEAR(a.rgb[3 * px], 255.0 * 0.8 * 0.45, 1.0);
    }
  }
  EXPECT_GT(darker, 50);  // the shadow of a 6 cm box at 45 deg: about 4 x 6 cm
  // Another seed draws another azimuth.
  shadows.reseed(12);
  EXPECT_GT((shadows.towardsLight() - none.towardsLight()).norm(), 1e-6);
}

TEST(SensorProfile, ColourShiftsAreDrawnPerEpisodeAndTheFrameNoiseStaysItsOwn) {
  const World world = boxWorld();
  const Eigen::Isometry3d pose = down(0.20, 0.20, 0.20);
  SensorProfile p;
  p.colour.white_balance_sigma = 0.1;
  p.colour.exposure_sigma = 0.2;
  RgbdCamera a(Intrinsics(), p, 21), b(Intrinsics(), p, 21), c(Intrinsics(), p, 22);
  EXPECT_EQ(a.channelGain(), b.channelGain());
  EXPECT_NE(a.channelGain(), c.channelGain());
  EXPECT_EQ(a.render(world, pose).rgb, b.render(world, pose).rgb);
  // The depth noise is the same stream as the ideal profile's: colour shifts draw elsewhere.
  RgbdCamera ideal(Intrinsics(), SensorProfile(), 21);
  RgbdCamera again(Intrinsics(), p, 21);
  EXPECT_EQ(ideal.render(world, pose).depth, again.render(world, pose).depth);
}

}  // namespace
}  // namespace ape::sim
