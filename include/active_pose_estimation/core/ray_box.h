// Where a ray enters a box that may be turned about the vertical: the one ray test of the
// grid world's and the Bullet world's cameras.
#pragma once

#include <optional>
#include <utility>

#include <Eigen/Core>

namespace ape {

// The ray origin + t direction, t in [t_min, t_max], against the box centred at `centre` with
// half extents `half`, turned by yaw_rad about its vertical axis: (t, the outward normal of
// the face it enters), (t_min, zero normal) when the ray starts inside, nullopt when it misses.
std::optional<std::pair<double, Eigen::Vector3d>> rayBoxEntry(
    const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, const Eigen::Vector3d& centre,
    const Eigen::Vector3d& half, double yaw_rad, double t_min, double t_max);

}  // namespace ape
