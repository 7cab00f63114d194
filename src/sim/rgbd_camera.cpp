#include "active_pose_estimation/sim/rgbd_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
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

void CameraNoise::validate() const {
  if (!(depth_sigma_m >= 0.0) || !std::isfinite(depth_sigma_m))
    throw std::invalid_argument("noise.depth_sigma_m: must be >= 0");
  if (!(colour_sigma >= 0.0) || !std::isfinite(colour_sigma))
    throw std::invalid_argument("noise.colour_sigma: must be >= 0");
}

void Shading::validate() const {
  if (!towards_light.allFinite() || towards_light.norm() == 0.0)
    throw std::invalid_argument("shading.towards_light: must be a finite non-zero vector");
  if (!(ambient >= 0.0) || !(diffuse >= 0.0))
    throw std::invalid_argument("shading.ambient/diffuse: must be >= 0");
}

RgbdCamera::RgbdCamera(const Intrinsics& intrinsics, const CameraNoise& noise,
                       const Shading& shading)
    : intrinsics_(intrinsics), noise_(noise), shading_(shading), rng_(noise.seed) {
  intrinsics_.validate();
  noise_.validate();
  shading_.validate();
  shading_.towards_light.normalize();
  rays_.reserve(static_cast<std::size_t>(intrinsics_.width) * intrinsics_.height);
  for (int v = 0; v < intrinsics_.height; ++v)
    for (int u = 0; u < intrinsics_.width; ++u) rays_.push_back(pixelRay(u, v));
}

Eigen::Vector3d RgbdCamera::pixelRay(int u, int v) const {
  return Eigen::Vector3d((u + 0.5 - intrinsics_.cx) / intrinsics_.fx,
                         (v + 0.5 - intrinsics_.cy) / intrinsics_.fy, 1.0);
}

void RgbdCamera::reseed(uint64_t seed) {
  noise_.seed = seed;
  rng_.reseed(seed);
}

RgbdFrame RgbdCamera::render(const World& world, const Eigen::Isometry3d& table_T_optical) {
  const int n = intrinsics_.width * intrinsics_.height;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  RgbdFrame frame;
  frame.K = intrinsics_;
  frame.camera_pose = table_T_optical;
  frame.rgb.assign(3 * n, 0);
  frame.depth.assign(n, nan);
  frame.points.assign(n, Eigen::Vector3f::Constant(nan));
  frame.point_rgb.assign(n, 0);
  frame.label.assign(n, kLabelNone);

  const Eigen::Matrix3d R = table_T_optical.linear();
  const Eigen::Vector3d origin = table_T_optical.translation();
  const bool depth_noise = noise_.depth_sigma_m > 0.0;
  const bool colour_noise = noise_.colour_sigma > 0.0;

  for (int p = 0; p < n; ++p) {
    const Eigen::Vector3d& ray = rays_[p];  // optical frame, z = 1: t is the depth
    const auto hit = world.castRay(origin, R * ray, max_range_m_);
    if (!hit) continue;
    const Box& box = world.boxes()[hit->box_index];
    const double lambert = std::max(0.0, hit->normal.dot(shading_.towards_light));
    const double shade = shading_.ambient + shading_.diffuse * lambert;
    double depth = hit->t;
    if (depth_noise) depth += noise_.depth_sigma_m * rng_.normal();
    uint8_t c8[3];
    for (int ch = 0; ch < 3; ++ch) {
      double c = shade * box.rgb(ch);
      if (colour_noise) c += noise_.colour_sigma * rng_.normal();
      c = std::clamp(c, 0.0, 1.0);
      c8[ch] = static_cast<uint8_t>(std::lround(255.0 * c));
      frame.rgb[3 * p + ch] = c8[ch];
    }
    frame.depth[p] = static_cast<float>(depth);
    frame.points[p] = (ray * depth).cast<float>();
    frame.point_rgb[p] = (uint32_t(c8[0]) << 16) | (uint32_t(c8[1]) << 8) | uint32_t(c8[2]);
    frame.label[p] = hit->label;
  }
  return frame;
}

}  // namespace ape::sim
