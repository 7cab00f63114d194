#include "active_pose_estimation/sim/rgbd_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace ape::sim {

Intrinsics intrinsicsFromFootprint(int width, int height, double footprint_m, double range_m) {
  if (width <= 0) throw std::invalid_argument("intrinsics.width: must be > 0");
  if (height <= 0) throw std::invalid_argument("intrinsics.height: must be > 0");
  if (!(footprint_m > 0.0) || !std::isfinite(footprint_m))
    throw std::invalid_argument("footprint_m: must be > 0");
  if (!(range_m > 0.0) || !std::isfinite(range_m))
    throw std::invalid_argument("range_m: must be > 0");
  Intrinsics K;
  K.width = width;
  K.height = height;
  K.fx = K.fy = 0.5 * width / (0.5 * footprint_m / range_m);
  K.cx = 0.5 * width;
  K.cy = 0.5 * height;
  return K;
}

RgbdCamera::RgbdCamera(const Intrinsics& intrinsics, const SensorProfile& profile,
                       uint64_t seed)
    : intrinsics_(intrinsics), profile_(profile), rng_(seed) {
  intrinsics_.validate();
  profile_.validate();
  rays_.reserve(static_cast<std::size_t>(intrinsics_.width) * intrinsics_.height);
  for (int v = 0; v < intrinsics_.height; ++v)
    for (int u = 0; u < intrinsics_.width; ++u) rays_.push_back(pixelRay(u, v));
  reseed(seed);
}

Eigen::Vector3d RgbdCamera::pixelRay(int u, int v) const {
  return Eigen::Vector3d((u + 0.5 - intrinsics_.cx) / intrinsics_.fx,
                         (v + 0.5 - intrinsics_.cy) / intrinsics_.fy, 1.0);
}

namespace {
// The stream of an episode's light and colour shifts, apart from the frames' noise: a profile
// with more of them draws the same frame noise.
constexpr uint64_t kEpisodeStream = 1;
constexpr uint64_t kCubeStream = 2;
}  // namespace

void RgbdCamera::reseed(uint64_t seed) {
  seed_ = seed;
  rng_.reseed(seed);
  const ColourProfile& c = profile_.colour;
  Rng episode(Rng::derive(seed, kEpisodeStream));
  const double elevation =
      (c.light_elevation_min_deg +
       (c.light_elevation_max_deg - c.light_elevation_min_deg) * episode.uniform01()) *
      M_PI / 180.0;
  const double azimuth = 2.0 * M_PI * episode.uniform01();
  towards_light_ = elevation >= 0.5 * M_PI
                       ? Eigen::Vector3d(0.0, 0.0, 1.0)
                       : Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                         std::cos(elevation) * std::sin(azimuth),
                                         std::sin(elevation));
  const double exposure = std::exp(c.exposure_sigma * episode.normal());
  for (int ch = 0; ch < 3; ++ch)
    channel_gain_(ch) =
        std::clamp(exposure * (1.0 + c.white_balance_sigma * episode.normal()), 0.25, 4.0);
  if (c.colour_focal_px > 0.0)
    colour_offset_ = Eigen::Vector2d(c.registration_offset_px[0] * intrinsics_.fx,
                                     c.registration_offset_px[1] * intrinsics_.fy) /
                     c.colour_focal_px;
  else
    colour_offset_.setZero();
}

Eigen::Vector3d RgbdCamera::boxColour(const World& world, int box_index) const {
  const Box& box = world.boxes()[box_index];
  const Eigen::Vector3d base = box.rgb.cast<double>();
  const ColourProfile& c = profile_.colour;
  if (box.label == kLabelTable || (c.cube_value_sigma == 0.0 && c.cube_saturation_sigma == 0.0))
    return base;
  Rng r(Rng::derive(Rng::derive(seed_, kCubeStream), static_cast<uint64_t>(box_index)));
  const double value = std::max(0.0, 1.0 + c.cube_value_sigma * r.normal());
  const double saturation = std::max(0.0, 1.0 + c.cube_saturation_sigma * r.normal());
  const double grey = base.mean();
  const Eigen::Vector3d varied =
      value * (Eigen::Vector3d::Constant(grey) + saturation * (base.array() - grey).matrix());
  return varied.cwiseMax(0.0).cwiseMin(1.0);
}

RgbdFrame RgbdCamera::render(const World& world, const Eigen::Isometry3d& table_T_optical) {
  const Intrinsics& K = intrinsics_;
  const int n = K.width * K.height;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  RgbdFrame frame;
  frame.K = K;
  frame.camera_pose = table_T_optical;
  frame.rgb.assign(3 * n, 0);
  frame.depth.assign(n, nan);
  frame.points.assign(n, Eigen::Vector3f::Constant(nan));
  frame.point_rgb.assign(n, 0);
  frame.label.assign(n, kLabelNone);

  const DepthProfile& dp = profile_.depth;
  const ColourProfile& cp = profile_.colour;
  const Eigen::Matrix3d R = table_T_optical.linear();
  const Eigen::Vector3d origin = table_T_optical.translation();
  const Eigen::Vector3d second_imager = origin + R * Eigen::Vector3d(dp.baseline_m, 0.0, 0.0);
  const double lateral = dp.lateral_sigma_px > 0.0 ? dp.lateral_sigma_px / dp.focal_px : 0.0;
  const double fb = dp.focal_px * dp.baseline_m;
  const bool incidence_limit = dp.max_incidence_deg < 90.0;
  const double min_cos_incidence = std::cos(dp.max_incidence_deg * M_PI / 180.0);
  const bool colour_offset = colour_offset_.x() != 0.0 || colour_offset_.y() != 0.0;
  const bool colour_noise = cp.noise_sigma > 0.0;
  // The measured depths in double precision (the points are computed from them).
  std::vector<double> depth(n, std::numeric_limits<double>::quiet_NaN());
  std::vector<Eigen::Vector3d> box_rgb(world.boxes().size());
  for (size_t b = 0; b < box_rgb.size(); ++b) box_rgb[b] = boxColour(world, static_cast<int>(b));

  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const int p = v * K.width + u;
      const Eigen::Vector3d& ray = rays_[p];  // optical frame, z = 1: t is the depth
      // ---- depth: where the sensor measures this pixel (laterally jittered)
      Eigen::Vector3d depth_ray = ray;
      if (lateral > 0.0) {
        depth_ray.x() += lateral * rng_.normal();
        depth_ray.y() += lateral * rng_.normal();
      }
      const Eigen::Vector3d depth_dir = R * depth_ray;
      const auto hit = world.castRay(origin, depth_dir, max_range_m_);
      if (hit) {
        bool returned = hit->t >= dp.min_range_m && hit->t <= dp.max_range_m;
        if (returned && incidence_limit)
          returned = std::abs(hit->normal.dot(depth_dir.normalized())) >= min_cos_incidence;
        if (returned && dp.stereo_shadow) {
          // The second imager must see the point too: nothing on the way there.
          const Eigen::Vector3d to_point = hit->point_m - second_imager;
          const double short_of_it = 1.0 - 2e-4 / to_point.norm();
          returned = !world.castRay(second_imager, to_point, short_of_it);
        }
        double z = hit->t;
        if (returned && dp.stereo()) {
          double disparity = fb / z + dp.subpixel_px * rng_.normal();
          if (dp.disparity_step_px > 0.0)
            disparity = std::round(disparity / dp.disparity_step_px) * dp.disparity_step_px;
          returned = disparity > 0.0;
          if (returned) z = fb / disparity;
        } else if (returned && dp.constant_sigma_m > 0.0) {
          z += dp.constant_sigma_m * rng_.normal();
        }
        if (returned && dp.depth_unit_m > 0.0) z = std::round(z / dp.depth_unit_m) * dp.depth_unit_m;
        if (returned) depth[p] = z;
      }
      // ---- colour: the same ray unless the colour image is offset or the depth jittered
      std::optional<RayHit> colour_hit;
      if (colour_offset) {
        const Eigen::Vector3d colour_ray((u + 0.5 + colour_offset_.x() - K.cx) / K.fx,
                                         (v + 0.5 + colour_offset_.y() - K.cy) / K.fy, 1.0);
        colour_hit = world.castRay(origin, R * colour_ray, max_range_m_);
      } else if (lateral > 0.0) {
        colour_hit = world.castRay(origin, R * ray, max_range_m_);
      } else {
        colour_hit = hit;
      }
      if (!colour_hit) continue;
      double lambert = std::max(0.0, colour_hit->normal.dot(towards_light_));
      if (lambert > 0.0 && cp.cast_shadows &&
          world.castRay(colour_hit->point_m + 1e-6 * colour_hit->normal, towards_light_,
                        max_range_m_))
        lambert = 0.0;  // the light does not reach the point
      const double shade = cp.ambient + cp.diffuse * lambert;
      const Eigen::Vector3d& rgb = box_rgb[colour_hit->box_index];
      for (int ch = 0; ch < 3; ++ch) {
        double c = channel_gain_(ch) * shade * rgb(ch);
        if (colour_noise) c += cp.noise_sigma * rng_.normal();
        c = std::clamp(c, 0.0, 1.0);
        frame.rgb[3 * p + ch] = static_cast<uint8_t>(std::lround(255.0 * c));
      }
      frame.label[p] = colour_hit->label;
    }
  }

  if (dp.flying_pixel_probability > 0.0) {
    // Flying pixels: at a depth edge the matcher mixes both sides' depths.
    const std::vector<double> measured = depth;
    for (int v = 0; v < K.height; ++v)
      for (int u = 0; u < K.width; ++u) {
        const int p = v * K.width + u;
        if (!std::isfinite(measured[p])) continue;
        double other = measured[p];
        const int nb[4][2] = {{u - 1, v}, {u + 1, v}, {u, v - 1}, {u, v + 1}};
        for (const auto& q : nb) {
          if (q[0] < 0 || q[1] < 0 || q[0] >= K.width || q[1] >= K.height) continue;
          const double z = measured[q[1] * K.width + q[0]];
          if (std::isfinite(z) && std::abs(z - measured[p]) > std::abs(other - measured[p]))
            other = z;
        }
        if (std::abs(other - measured[p]) > dp.edge_jump_m &&
            rng_.bernoulli(dp.flying_pixel_probability))
          depth[p] = measured[p] + rng_.uniform01() * (other - measured[p]);
      }
  }

  for (int p = 0; p < n; ++p) {
    const double z = depth[p];
    if (!std::isfinite(z)) continue;
    frame.depth[p] = static_cast<float>(z);
    frame.points[p] = (rays_[p] * z).cast<float>();
    frame.point_rgb[p] = (uint32_t(frame.rgb[3 * p]) << 16) | (uint32_t(frame.rgb[3 * p + 1]) << 8) |
                         uint32_t(frame.rgb[3 * p + 2]);
  }
  return frame;
}

}  // namespace ape::sim
