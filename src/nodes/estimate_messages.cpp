#include "active_pose_estimation/nodes/estimate_messages.h"

#include "active_pose_estimation/nodes/tf_helpers.h"

namespace ape_nodes {

active_pose_estimation::GroundTruth toEstimateCells(const ape::PlacedObject& estimate,
                                                    const std::vector<ape::Cell3>& voxels,
                                                    const Eigen::Isometry3d& pose,
                                                    const std_msgs::Header& header) {
  active_pose_estimation::GroundTruth m;
  m.header = header;
  m.object = estimate.object;
  m.anchor_x = estimate.anchor.x;
  m.anchor_y = estimate.anchor.y;
  m.orientation = static_cast<uint8_t>(estimate.orientation);
  m.pose = toPoseMsg(pose);
  for (const ape::Cell3& v : voxels) {
    m.voxel_x.push_back(v.x);
    m.voxel_y.push_back(v.y);
    m.voxel_z.push_back(v.z);
  }
  return m;
}

active_pose_estimation::ObjectCells toObjectCells(const ape::PlacedObject& pose,
                                                  const std::vector<ape::Cell3>& voxels) {
  active_pose_estimation::ObjectCells m;
  m.object = pose.object;
  m.anchor_x = pose.anchor.x;
  m.anchor_y = pose.anchor.y;
  m.orientation = static_cast<uint8_t>(pose.orientation);
  for (const ape::Cell3& v : voxels) {
    m.voxel_x.push_back(v.x);
    m.voxel_y.push_back(v.y);
    m.voxel_z.push_back(v.z);
  }
  return m;
}

}  // namespace ape_nodes
