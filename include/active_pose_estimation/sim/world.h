// The simulated table scene as a Bullet collision world (btCollisionWorld, double-precision
// Bullet), with an exact ray cast for the camera.
//
// Frame: `table` (origin at the outer corner of grid cell (0, 0), x and y along the grid,
// z up, table top at z = 0). Units: metres.
//
// Input is a plain description of boxes, each turned about the vertical by its yaw (0: along
// the table's axes), independent of the core's scene classes: a cube of cell (i, j), level k,
// with edge c is the box centred at ((i + 0.5) c, (j + 0.5) c, (k + 0.5) c) with half
// extents c / 2; a cube of an object off the grid has its own centre and yaw.
//
// Ray casts: Bullet's broadphase (btDbvtBroadphase, AABBs without margins) proposes the
// candidate boxes; an exact slab test on each gives the hit. `castRayBullet` runs Bullet's
// own narrowphase (btCollisionWorld::rayTest) instead, for cross-checks.
// Not thread-safe (Debian's Bullet is built without BT_THREADSAFE): one World per thread.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "active_pose_estimation/core/grid.h"

namespace ape::sim {

enum BoxLabel : int { kLabelNone = -1, kLabelTable = 0, kLabelTarget = 1, kLabelDistractor = 2,
                      kLabelObstacle = 3 };

/// A box in the table frame, its edges along the table's axes turned by yaw_rad about the
/// vertical through its centre.
struct Box {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Constant(0.01);
  double yaw_rad = 0.0;
  Eigen::Vector3f rgb = Eigen::Vector3f::Ones();  ///< linear colour, each channel in [0, 1]
  int label = kLabelObstacle;                     ///< 0 table, 1 target, 2 distractor, 3 obstacle
};

/// The cube of `voxel` on `grid` (level z = 0 rests on the table).
Box cellCube(const GridSpec& grid, Cell3 voxel, const Eigen::Vector3f& rgb, int label);

struct WorldDescription {
  std::vector<Box> boxes;  ///< everything on the table (not the table itself)
  double table_size_x_m = 0.8;
  double table_size_y_m = 0.8;
  /// Centre of the table top in the table frame (default: the middle of the 20 x 20 grid).
  Eigen::Vector2d table_center_xy_m{0.20, 0.20};
  double table_thickness_m = 0.05;  ///< the table is a box below z = 0
  Eigen::Vector3f table_rgb{0.8f, 0.8f, 0.8f};
};

struct RayHit {
  double t = 0.0;               ///< ray parameter: hit point = origin + t * direction
  int box_index = -1;           ///< index into World::boxes()
  int label = kLabelNone;
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();   ///< table frame
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();    ///< outward face normal, table frame
};

class World {
 public:
  /// Throws std::invalid_argument naming the field for a non-positive size or a non-finite
  /// box.
  explicit World(const WorldDescription& description = WorldDescription());
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// All boxes, the table first (index 0), then description.boxes in order.
  const std::vector<Box>& boxes() const { return boxes_; }
  const WorldDescription& description() const { return description_; }

  /// Nearest hit of origin + t * direction, 0 <= t <= max_t (direction need not be unit).
  /// Exact to floating-point rounding. nullopt if nothing is hit.
  std::optional<RayHit> castRay(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction,
                                double max_t) const;

  /// Same query through Bullet's own btCollisionWorld::rayTest (double precision).
  std::optional<RayHit> castRayBullet(const Eigen::Vector3d& origin_m,
                                      const Eigen::Vector3d& direction, double max_t) const;

  struct Impl;  ///< implementation detail (the Bullet world)

 private:
  WorldDescription description_;
  std::vector<Box> boxes_;
  std::unique_ptr<Impl> impl_;
};

/// Exact ray / box intersection (ape::rayBoxEntry, a slab test in the box's frame). Returns
/// the entry parameter t in [t_min, t_max] and the entry face's outward normal, or nullopt.
/// A ray starting inside the box hits at t_min with a zero normal.
std::optional<std::pair<double, Eigen::Vector3d>> intersectRayBox(
    const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, const Box& box,
    double t_min, double t_max);

}  // namespace ape::sim
