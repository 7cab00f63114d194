#include "active_pose_estimation/nodes/estimate_check.h"

#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

namespace ape_nodes {
namespace {

template <class Msg>
std::vector<ape::Cell3> voxelsOf(const Msg& m) {
  if (m.voxel_x.size() != m.voxel_y.size() || m.voxel_x.size() != m.voxel_z.size())
    throw std::invalid_argument("voxel_x, voxel_y, voxel_z differ in length");
  std::vector<ape::Cell3> v;
  for (size_t i = 0; i < m.voxel_x.size(); ++i)
    v.push_back({m.voxel_x[i], m.voxel_y[i], m.voxel_z[i]});
  return v;
}

template <class Msg>
ape::PlacedObject placementOf(const Msg& m) {
  ape::PlacedObject p;
  p.object = m.object;
  p.orientation = m.orientation;
  p.anchor = {m.anchor_x, m.anchor_y};
  return p;
}

Eigen::Isometry3d fromPoseMsg(const geometry_msgs::Pose& pose) {
  Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
  const auto& q = pose.orientation;
  e.linear() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
  e.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return e;
}

template <class Msg>
ape::EstimateCheck check(const Msg& cells, const geometry_msgs::PoseStamped& estimate,
                         const active_pose_estimation::GroundTruth& truth,
                         const ape::ObjectLibrary& library, double cell_size_m) {
  return ape::checkEstimate(placementOf(cells), voxelsOf(cells), fromPoseMsg(estimate.pose),
                            placementOf(truth), library, cell_size_m);
}

}  // namespace

ape::EstimateCheck checkEstimate(const active_pose_estimation::GroundTruth& estimate_cells,
                                 const geometry_msgs::PoseStamped& estimate,
                                 const active_pose_estimation::GroundTruth& truth,
                                 const ape::ObjectLibrary& library, double cell_size_m) {
  return check(estimate_cells, estimate, truth, library, cell_size_m);
}

ape::EstimateCheck checkEstimate(const active_pose_estimation::ObjectCells& estimate_cells,
                                 const geometry_msgs::PoseStamped& estimate,
                                 const active_pose_estimation::GroundTruth& truth,
                                 const ape::ObjectLibrary& library, double cell_size_m) {
  return check(estimate_cells, estimate, truth, library, cell_size_m);
}

bool endToEndSucceeded(const active_pose_estimation::FindObjectResult& result,
                       const ape::EstimateCheck& check, const ape::SuccessRule& rule) {
  return ape::endToEndSucceeded(ape::pomcp::concluded(result.search_stop),
                                ape::pomcp::concluded(result.pose_stop),
                                check, rule);
}

}  // namespace ape_nodes
