#include "active_pose_estimation/sim/world.h"

#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

#include <btBulletCollisionCommon.h>
#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>

#ifndef BT_USE_DOUBLE_PRECISION
#error "ape_sim needs the double-precision Bullet (pkg-config bullet-float64)"
#endif

#include "active_pose_estimation/core/ray_box.h"

namespace ape::sim {

Box cellCube(const GridSpec& grid, Cell3 voxel, const Eigen::Vector3f& rgb, int label) {
  Box b;
  b.center_m = grid.voxelCentre(voxel);
  b.half_extents_m = Eigen::Vector3d::Constant(0.5 * grid.cell_size_m);
  b.rgb = rgb;
  b.label = label;
  return b;
}

std::optional<std::pair<double, Eigen::Vector3d>> intersectRayBox(
    const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, const Box& box,
    double t_min, double t_max) {
  return rayBoxEntry(origin, direction, box.center_m, box.half_extents_m, box.yaw_rad, t_min,
                     t_max);
}

// The world only answers ray casts: no contact pairs, so the dispatcher's pools of persistent
// manifolds and collision algorithms (4096 each by default, several MB zeroed per world, a
// quarter of a short episode) are kept small; Bullet allocates beyond a pool if it ever must.
btDefaultCollisionConstructionInfo rayCastOnly() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 16;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 16;
  return info;
}

struct World::Impl {
  btDefaultCollisionConfiguration configuration{rayCastOnly()};
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &configuration};
  std::vector<std::unique_ptr<btBoxShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> objects;

  ~Impl() {
    for (auto& o : objects) world.removeCollisionObject(o.get());
  }
};

namespace {

btVector3 toBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }

void checkBox(const Box& b, std::size_t index) {
  const std::string field = "boxes[" + std::to_string(index) + "]";
  if (!b.center_m.allFinite()) throw std::invalid_argument(field + ".center_m: not finite");
  if (!b.half_extents_m.allFinite() || (b.half_extents_m.array() <= 0.0).any())
    throw std::invalid_argument(field + ".half_extents_m: must be finite and > 0");
  if (!b.rgb.allFinite()) throw std::invalid_argument(field + ".rgb: not finite");
  if (!std::isfinite(b.yaw_rad)) throw std::invalid_argument(field + ".yaw_rad: not finite");
}

// Broadphase candidates -> exact slab test, nearest hit kept.
struct ExactRayCallback : public btBroadphaseRayCallback {
  ExactRayCallback(const std::vector<Box>& boxes_in, const Eigen::Vector3d& origin_in,
                   const Eigen::Vector3d& direction_in, double max_t)
      : boxes(boxes_in), origin(origin_in), direction(direction_in), best_t(max_t) {}
  bool process(const btBroadphaseProxy* proxy) override {
    const auto* object = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    const int index = object->getUserIndex();
    const auto hit = intersectRayBox(origin, direction, boxes[index], 0.0, best_t);
    if (hit && (best_index < 0 || hit->first < best_t)) {
      best_t = hit->first;
      best_index = index;
      normal = hit->second;
    }
    return true;
  }
  const std::vector<Box>& boxes;
  Eigen::Vector3d origin, direction;
  double best_t;
  int best_index = -1;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

}  // namespace

World::World(const WorldDescription& description) : description_(description) {
  if (!(description.table_size_x_m > 0.0))
    throw std::invalid_argument("table_size_x_m: must be > 0");
  if (!(description.table_size_y_m > 0.0))
    throw std::invalid_argument("table_size_y_m: must be > 0");
  if (!(description.table_thickness_m > 0.0))
    throw std::invalid_argument("table_thickness_m: must be > 0");
  if (!description.table_center_xy_m.allFinite())
    throw std::invalid_argument("table_center_xy_m: not finite");
  Box table;
  table.center_m = Eigen::Vector3d(description.table_center_xy_m.x(),
                                   description.table_center_xy_m.y(),
                                   -0.5 * description.table_thickness_m);
  table.half_extents_m = 0.5 * Eigen::Vector3d(description.table_size_x_m,
                                               description.table_size_y_m,
                                               description.table_thickness_m);
  table.rgb = description.table_rgb;
  table.label = kLabelTable;
  boxes_.push_back(table);
  for (std::size_t k = 0; k < description.boxes.size(); ++k) {
    checkBox(description.boxes[k], k);
    boxes_.push_back(description.boxes[k]);
  }

  // Bullet pads AABBs by these process-wide margins when objects move (updateAabbs); the
  // camera's world is static and wants exact AABBs, so that each ray visits only the boxes
  // it can hit (doc/design.md section 11). Only the double-precision Bullet's copies are set.
  static std::once_flag margins_cleared;  // Worlds may be built in several threads
  std::call_once(margins_cleared, [] {
    gContactBreakingThreshold = 0.0;
    gDbvtMargin = 0.0;
  });

  impl_ = std::make_unique<Impl>();
  for (std::size_t k = 0; k < boxes_.size(); ++k) {
    auto shape = std::make_unique<btBoxShape>(toBt(boxes_[k].half_extents_m));
    shape->setMargin(0.0);  // keeps the outer extents, removes the rounding margin
    auto object = std::make_unique<btCollisionObject>();
    btTransform pose;
    pose.setIdentity();
    pose.setOrigin(toBt(boxes_[k].center_m));
    pose.setRotation(btQuaternion(btVector3(0, 0, 1), boxes_[k].yaw_rad));
    object->setWorldTransform(pose);
    object->setCollisionShape(shape.get());
    object->setCollisionFlags(object->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
    object->setUserIndex(static_cast<int>(k));
    impl_->world.addCollisionObject(object.get());
    impl_->shapes.push_back(std::move(shape));
    impl_->objects.push_back(std::move(object));
  }
  impl_->broadphase.optimize();
}

World::~World() = default;

std::optional<RayHit> World::castRay(const Eigen::Vector3d& origin_m,
                                     const Eigen::Vector3d& direction, double max_t) const {
  const double length = direction.norm() * max_t;
  if (!(length > 0.0) || !std::isfinite(length) || !origin_m.allFinite()) return std::nullopt;
  const Eigen::Vector3d unit = direction / direction.norm();
  ExactRayCallback callback(boxes_, origin_m, direction, max_t);
  for (int a = 0; a < 3; ++a) {
    callback.m_rayDirectionInverse[a] =
        unit(a) == 0.0 ? btScalar(BT_LARGE_FLOAT) : btScalar(1.0) / unit(a);
    callback.m_signs[a] = callback.m_rayDirectionInverse[a] < 0.0;
  }
  callback.m_lambda_max = length;
  const btVector3 from = toBt(origin_m);
  const btVector3 to = toBt(origin_m + max_t * direction);
  impl_->broadphase.rayTest(from, to, callback);
  if (callback.best_index < 0) return std::nullopt;
  RayHit hit;
  hit.t = callback.best_t;
  hit.box_index = callback.best_index;
  hit.label = boxes_[callback.best_index].label;
  hit.point_m = origin_m + hit.t * direction;
  hit.normal = callback.normal;
  return hit;
}

std::optional<RayHit> World::castRayBullet(const Eigen::Vector3d& origin_m,
                                           const Eigen::Vector3d& direction,
                                           double max_t) const {
  if (!origin_m.allFinite() || !direction.allFinite() || !(max_t > 0.0)) return std::nullopt;
  const btVector3 from = toBt(origin_m);
  const btVector3 to = toBt(origin_m + max_t * direction);
  btCollisionWorld::ClosestRayResultCallback callback(from, to);
  impl_->world.rayTest(from, to, callback);
  if (!callback.hasHit() || callback.m_collisionObject == nullptr) return std::nullopt;
  RayHit hit;
  hit.t = callback.m_closestHitFraction * max_t;
  hit.box_index = callback.m_collisionObject->getUserIndex();
  hit.label = boxes_[hit.box_index].label;
  hit.point_m = origin_m + hit.t * direction;
  hit.normal = Eigen::Vector3d(callback.m_hitNormalWorld.x(), callback.m_hitNormalWorld.y(),
                               callback.m_hitNormalWorld.z());
  return hit;
}

}  // namespace ape::sim
