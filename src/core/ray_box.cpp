#include "active_pose_estimation/core/ray_box.h"

#include <cmath>
#include <limits>

namespace ape {

std::optional<std::pair<double, Eigen::Vector3d>> rayBoxEntry(
    const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, const Eigen::Vector3d& centre,
    const Eigen::Vector3d& half, double yaw_rad, double t_min, double t_max) {
  // In the box's frame (centre at 0, axes along its edges) the test is a slab test.
  Eigen::Vector3d o = origin - centre, d = direction;
  const double c = yaw_rad == 0.0 ? 1.0 : std::cos(yaw_rad);
  const double s = yaw_rad == 0.0 ? 0.0 : std::sin(yaw_rad);
  if (yaw_rad != 0.0) {
    o = Eigen::Vector3d(c * o.x() + s * o.y(), -s * o.x() + c * o.y(), o.z());
    d = Eigen::Vector3d(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
  }
  double t_near = -std::numeric_limits<double>::infinity();
  double t_far = std::numeric_limits<double>::infinity();
  int axis = -1;
  for (int a = 0; a < 3; ++a) {
    const double lo = -half(a), hi = half(a);
    if (d(a) == 0.0) {
      if (o(a) < lo || o(a) > hi) return std::nullopt;
      continue;
    }
    const double inv = 1.0 / d(a);
    double t1 = (lo - o(a)) * inv;
    double t2 = (hi - o(a)) * inv;
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > t_near) {
      t_near = t1;
      axis = a;
    }
    t_far = std::min(t_far, t2);
    if (t_near > t_far) return std::nullopt;
  }
  if (t_far < t_min || t_near > t_max) return std::nullopt;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  if (t_near < t_min) return std::make_pair(t_min, normal);  // origin inside the box
  normal(axis) = d(axis) > 0.0 ? -1.0 : 1.0;
  if (yaw_rad != 0.0)
    normal = Eigen::Vector3d(c * normal.x() - s * normal.y(), s * normal.x() + c * normal.y(),
                             normal.z());
  return std::make_pair(t_near, normal);
}

}  // namespace ape
