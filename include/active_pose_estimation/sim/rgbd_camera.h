// Ray-cast RGB-D camera (pinhole, no distortion) looking into a sim::World.
//
// Frames: the camera pose is the REP 103 optical frame (z forward, x right, y down) in the
// `table` frame. Pixel (u, v) (column u, row v) has the centre ray
// ((u + 0.5 - cx) / fx, (v + 0.5 - cy) / fy, 1) in the optical frame.
// Units: metres; colours in [0, 1] inside, 8-bit in the frame.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "active_pose_estimation/core/camera.h"
#include "active_pose_estimation/core/rng.h"
#include "active_pose_estimation/sim/sensor_profile.h"
#include "active_pose_estimation/sim/world.h"

namespace ape::sim {

/// Pinhole intrinsics: the core's ape::Intrinsics (core/camera.h, pixels; same conventions as
/// above). Its default is the reference 64 x 64 camera whose table footprint at 0.20 m is
/// 0.10 m wide (fx = fy = (64 / 2) / tan(fov / 2) = 32 / 0.25 = 128).
using ape::Intrinsics;

/// Square pixels, principal point in the centre, a footprint `footprint_m` wide (along the
/// image x axis) at depth `range_m`. Throws std::invalid_argument naming the bad argument.
Intrinsics intrinsicsFromFootprint(int width, int height, double footprint_m, double range_m);

struct RgbdFrame {
  Intrinsics K;
  Eigen::Isometry3d camera_pose = Eigen::Isometry3d::Identity();  ///< optical frame in table
  std::vector<uint8_t> rgb;   ///< row-major, 3 bytes per pixel (r, g, b)
  std::vector<float> depth;   ///< metres along optical z; NaN where nothing is hit (REP 118)
  std::vector<Eigen::Vector3f> points;  ///< organised, width * height, optical frame, NaN: no hit
  std::vector<uint32_t> point_rgb;      ///< packed 0x00RRGGBB (PCL's rgb layout), 0 where no hit
  std::vector<int> label;               ///< per pixel the Box label hit, -1 none (evaluation)

  int index(int u, int v) const { return v * K.width + u; }
};

class RgbdCamera {
 public:
  /// Throws std::invalid_argument for bad intrinsics or an invalid profile.
  explicit RgbdCamera(const Intrinsics& intrinsics = Intrinsics(),
                      const SensorProfile& profile = SensorProfile(), uint64_t seed = 1);

  /// Renders one frame; `table_T_optical` is the optical frame in the table frame. Draws
  /// the frame's noise from the camera's generator, which advances: the n-th frame after
  /// construction (or reseed) is a function of the seed, the world and the poses only.
  ///
  /// Colour: the profile's light (drawn per episode: at construction and on reseed), with
  /// its cast shadows, white balance, exposure and per-cube colour variation, then pixel
  /// noise; the colour image is offset from the depth image by the registration offset.
  /// Depth: a stereo profile measures the disparity f b / z with its noise and quantisation
  /// at a laterally jittered point, and returns nothing nearer than its minimum range,
  /// beyond its maximum, at grazing incidence and where the second imager is shadowed; at
  /// depth edges some pixels take a depth between the two sides (flying pixels). The ideal
  /// profile renders exactly what every earlier release did.
  RgbdFrame render(const World& world, const Eigen::Isometry3d& table_T_optical);

  /// The unit-depth ray of pixel (u, v) in the optical frame (z = 1).
  Eigen::Vector3d pixelRay(int u, int v) const;

  /// Restarts the frames' noise and draws the episode's light and colour shifts anew.
  void reseed(uint64_t seed);
  const Intrinsics& intrinsics() const { return intrinsics_; }
  const SensorProfile& profile() const { return profile_; }
  uint64_t seed() const { return seed_; }
  double maxRange() const { return max_range_m_; }

  /// The episode's draws (set by reseed): the direction towards the light (table frame),
  /// the per-channel gain (white balance times exposure).
  const Eigen::Vector3d& towardsLight() const { return towards_light_; }
  const Eigen::Vector3d& channelGain() const { return channel_gain_; }

 private:
  Intrinsics intrinsics_;
  SensorProfile profile_;
  uint64_t seed_ = 1;
  double max_range_m_ = 10.0;
  Rng rng_;  ///< the frames' noise (ape::Rng::normal)
  std::vector<Eigen::Vector3d> rays_;  ///< per pixel, optical frame, z = 1
  Eigen::Vector3d towards_light_{0.0, 0.0, 1.0};
  Eigen::Vector3d channel_gain_{1.0, 1.0, 1.0};
  Eigen::Vector2d colour_offset_{0.0, 0.0};  ///< in rendered pixels
  /// A box's colour in this episode (the cube variation), from its index.
  Eigen::Vector3d boxColour(const World& world, int box_index) const;
};

}  // namespace ape::sim
